#include "tests/tools/command_harness.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tools/command_registry.h"

namespace shoal::tools::testing {

int RunCommand(const std::vector<std::string>& args) {
  CLI::App app{"shoal (test harness)"};
  app.require_subcommand(1);
  std::map<CLI::App*, CommandRun> runs;
  for (auto& e : Commands()) {
    CLI::App* sub = app.add_subcommand(e.name, e.description);
    runs[sub] = e.setup(*sub);
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 wants them reversed
  app.parse(reversed);
  for (auto& [sub, run] : runs) {
    if (sub->parsed()) return run();
  }
  return -1;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string TempDir(const std::string& name) {
  // Per process: ctest runs the tests of one program in parallel processes.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("shoal_tools_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace shoal::tools::testing
