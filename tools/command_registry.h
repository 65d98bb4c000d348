#pragma once
/// Subcommand registry of the `shoal` program. Each subcommand lives in its own
/// `tools/cmd_<name>.cc` and registers itself with a file-scope `CommandRegistrar`:
///
///   static shoal::tools::CommandRegistrar reg("orbit", "Iterate a model, write a time series",
///                                             [](CLI::App& sub) { ... return run_fn; });
///
/// The setup function adds options to `sub` and returns the function that runs the command
/// (returning the process exit code). Errors: throw InputError (exit 2) or NumericalError
/// (exit 3); main() prints them.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace shoal::tools {

using CommandRun = std::function<int()>;
using CommandSetup = std::function<CommandRun(CLI::App&)>;

struct CommandEntry {
  std::string name;
  std::string description;
  CommandSetup setup;
};

/// All registered subcommands, in registration order.
std::vector<CommandEntry>& Commands();

/// Registers a subcommand at static-initialisation time.
struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string description, CommandSetup setup) {
    Commands().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace shoal::tools
