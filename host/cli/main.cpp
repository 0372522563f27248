// `skillsynth SUBCOMMAND ...`: the host-side tools.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <vector>

#include "command_table.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/proto/security_files.hpp"

namespace {

int runMain(int argc, char** argv) {
  using namespace skillsynth::cli;
  CLI::App app{"skillsynth: turn a demonstrated skill into a smooth, fast controller"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "skillsynth 0.1.0");

  auto& table = commandTable();
  std::sort(table.begin(), table.end(),
            [](const CommandEntry& a, const CommandEntry& b) { return a.name < b.name; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> runners;
  runners.reserve(table.size());
  for (auto& entry : table) {
    CLI::App* sub = app.add_subcommand(entry.name, entry.description);
    runners.emplace_back(sub, entry.setup(*sub));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  for (auto& [sub, run] : runners) {
    if (sub->parsed()) {
      try {
        return run();
      } catch (const skillsynth::host::InputError& e) {
        std::cerr << "skillsynth " << sub->get_name() << ": " << e.what() << "\n";
        return kExitBadInput;
      } catch (const skillsynth::proto::SecurityConfigError& e) {
        std::cerr << "skillsynth " << sub->get_name() << ": --security: " << e.what() << "\n";
        return kExitBadInput;
      } catch (const std::exception& e) {
        std::cerr << "skillsynth " << sub->get_name() << ": " << e.what() << "\n";
        return kExitFailed;
      }
    }
  }
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  // Whatever escapes a subcommand's handlers, the command table's and the
  // option parser's own set-up included, is said and is exit 1, never
  // std::terminate's abort.
  try {
    return runMain(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skillsynth: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "skillsynth: unknown exception\n");
  }
  return skillsynth::cli::kExitFailed;
}
