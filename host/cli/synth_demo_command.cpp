// `skillsynth synth-demo -o demo.csv [--seed S]`: a synthetic ball-swap-like
// Gifu Hand recording (host/traj/synth_demo.hpp) for the demo and the tests.

#include <cstdint>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command_registry.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/synth_demo.hpp"

namespace skillsynth::cli {
namespace {

struct SynthDemoOptions {
  std::string output;
  std::uint64_t seed = 1;
  bool json = false;
};

int run(const SynthDemoOptions& o) {
  const host::traj::SyntheticSwap swap = host::traj::synthesizeBallSwap(o.seed);
  host::writeRecording(o.output, swap.recording);
  const auto& rec = swap.recording;
  if (o.json) {
    nlohmann::json kicks = nlohmann::json::array();
    for (const auto& [joint, sample] : swap.planted_kicks) {
      kicks.push_back({{"joint", rec.columns[static_cast<std::size_t>(joint)]},
                       {"sample", sample},
                       {"t_s", rec.t_s[static_cast<std::size_t>(sample)]}});
    }
    std::cout << nlohmann::json{{"output", o.output},
                                {"seed", o.seed},
                                {"samples", rec.sampleCount()},
                                {"joints", rec.jointCount()},
                                {"rate_hz", host::traj::kSynthRateHz},
                                {"duration_s", rec.t_s.back()},
                                {"idle_start_s",
                                 rec.t_s[static_cast<std::size_t>(swap.idle_start_sample)]},
                                {"planted_kicks", kicks}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "synth-demo: wrote " << o.output << ": " << rec.sampleCount() << " samples of "
              << rec.jointCount() << " joints at " << host::traj::kSynthRateHz << " Hz ("
              << rec.t_s.back() << " s, idle from "
              << rec.t_s[static_cast<std::size_t>(swap.idle_start_sample)] << " s), kicks on";
    for (const auto& [joint, sample] : swap.planted_kicks) {
      std::cout << " " << rec.columns[static_cast<std::size_t>(joint)] << "@"
                << rec.t_s[static_cast<std::size_t>(sample)] << "s";
    }
    std::cout << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "synth-demo", "write a synthetic ball-swap-like Gifu Hand recording (for demos and tests)",
    [](CLI::App& sub) {
      auto o = std::make_shared<SynthDemoOptions>();
      sub.add_option("-o,--output", o->output, "recording CSV to write")->required();
      sub.add_option("--seed", o->seed, "seed of the tremor and noise")->capture_default_str();
      sub.add_flag("--json", o->json, "print a summary as one JSON object");
      return [o]() { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
