#include "tools/command_registry.h"

namespace shoal::tools {

std::vector<CommandEntry>& Commands() {
  static std::vector<CommandEntry> commands;
  return commands;
}

}  // namespace shoal::tools
