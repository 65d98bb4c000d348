#pragma once
/// Runs a `shoal` subcommand inside a test: builds the CLI like tools/main.cc from the
/// self-registered commands compiled into the test, parses `args` (without the program name)
/// and runs the chosen command. Exceptions (InputError, NumericalError) propagate; a CLI11 parse
/// error is rethrown as CLI::ParseError.

#include <string>
#include <vector>

namespace shoal::tools::testing {

/// Exit code of the command (0 on success).
int RunCommand(const std::vector<std::string>& args);

/// Contents of a text file ("" if it does not exist).
std::string ReadFile(const std::string& path);

/// A fresh, empty directory under the system temp dir, private to this process.
std::string TempDir(const std::string& name);

}  // namespace shoal::tools::testing
