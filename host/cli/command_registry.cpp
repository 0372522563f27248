#include "command_registry.hpp"

#include <utility>
#include <vector>

#include "command_table.hpp"

namespace skillsynth::cli {

std::vector<CommandEntry>& commandTable() {
  static std::vector<CommandEntry> table;
  return table;
}

CommandRegistration::CommandRegistration(std::string name, std::string description,
                                         CommandSetup setup) {
  commandTable().push_back({std::move(name), std::move(description), std::move(setup)});
}

}  // namespace skillsynth::cli
