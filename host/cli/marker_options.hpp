#pragma once
// The mocap stream options `teleop` and `calibrate --capture` share: where
// the marker packets arrive, which markers are the hand's base (the hand
// frame) and which fingertip marker belongs to which finger, by name (from a
// take's marker order, --labels) or by id.

#include <CLI/CLI.hpp>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "skillsynth/host/teleop/teleop_mapper.hpp"

namespace skillsynth::cli {

struct MarkerOptions {
  std::string listen = "127.0.0.1:22225";
  std::string labels;
  std::string base = "Hand top,Hand right,Hand left";
  std::vector<std::string> tips;
};

/// The resolved markers: base ids (all 0 for `--base none`) and one binding per --tip.
struct MarkerBindings {
  std::array<std::uint32_t, 3> base_ids{};
  std::vector<host::teleop::FingerBinding> fingers;
};

/// Adds --listen, --labels, --base and --tip (required) to `sub`.
void addMarkerOptions(CLI::App& sub, MarkerOptions& o);

/// Resolves names to ids; throws InputError naming the option.
[[nodiscard]] MarkerBindings resolveMarkers(const MarkerOptions& o);

/// "a,b,c" -> {a, b, c}.
[[nodiscard]] std::vector<std::string> splitComma(const std::string& s);

}  // namespace skillsynth::cli
