// The `shoal` program: subcommands registered in tools/cmd_*.cc (see command_registry.h).
// Exit codes: 0 success, 1 the command's own failure verdict, 2 bad input, 3 numerical
// failure, 4 internal error.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>

#include "common/error.h"
#include "common/version.h"
#include "tools/command_registry.h"

int main(int argc, char** argv) {
  using namespace shoal::tools;
  CLI::App app{
      "shoal: simulator of underwater robot swarms coupled through the electric field in "
      "water (nonlinear oscillators, quasi-static conduction, rigid bodies)."};
  app.set_version_flag("--version", std::string("shoal ") + shoal::kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);

  auto& entries = Commands();
  std::sort(entries.begin(), entries.end(),
            [](const CommandEntry& a, const CommandEntry& b) { return a.name < b.name; });
  std::map<CLI::App*, CommandRun> runs;
  for (auto& e : entries) {
    CLI::App* sub = app.add_subcommand(e.name, e.description);
    runs[sub] = e.setup(*sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // bad command line is bad input
  }

  try {
    for (auto& [sub, run] : runs) {
      if (sub->parsed()) return run();
    }
  } catch (const shoal::InputError& e) {
    std::fprintf(stderr, "shoal: error: %s\n", e.what());
    return 2;
  } catch (const shoal::NumericalError& e) {
    std::fprintf(stderr, "shoal: numerical failure: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shoal: internal error: %s\n", e.what());
    return 4;
  }
  return 0;
}
