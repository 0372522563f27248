#pragma once
// The table of registered subcommands; only main.cpp and the registry use it.

#include <string>
#include <vector>

#include "command_registry.hpp"

namespace skillsynth::cli {

struct CommandEntry {
  std::string name;
  std::string description;
  CommandSetup setup;
};

std::vector<CommandEntry>& commandTable();

}  // namespace skillsynth::cli
