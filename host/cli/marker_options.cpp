#include "marker_options.hpp"

#include <sstream>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/teleop/marker_take.hpp"

namespace skillsynth::cli {

namespace tp = host::teleop;
using host::InputError;

std::vector<std::string> splitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    out.push_back(item);
  }
  return out;
}

void addMarkerOptions(CLI::App& sub, MarkerOptions& o) {
  sub.add_option("--tip", o.tips,
                 "FINGER=MARKER, repeated: e.g. --tip index=Index (marker name or id)")
      ->required();
  sub.add_option("--base", o.base,
                 "the three base markers: origin, on the x axis, in the x-y plane; none: the "
                 "fingertips are in the hand frame already (a CSV of fingertip positions)")
      ->capture_default_str();
  sub.add_option("--labels", o.labels,
                 "a take (Qualisys TSV, or a CSV of fingertip positions) whose marker order "
                 "gives the ids of marker names");
  sub.add_option("--listen", o.listen, "UDP address to receive marker packets on, ADDR:PORT")
      ->capture_default_str();
}

MarkerBindings resolveMarkers(const MarkerOptions& o) {
  std::vector<std::string> names;
  if (!o.labels.empty()) {
    names = tp::readMarkerTake(o.labels).names;
  }
  MarkerBindings c;
  const auto base = splitComma(o.base);
  if (o.base == "none") {
    // c.base_ids stay 0: the fingertips are in the hand frame already.
  } else if (base.size() != 3) {
    throw InputError("--base: three markers (origin, on the x axis, in the x-y plane), got '" +
                     o.base + "'");
  }
  for (std::size_t i = 0; i < 3 && o.base != "none"; ++i) {
    c.base_ids[i] = tp::markerIdOf(base[i], names, "--base");
  }
  if (o.tips.empty()) {
    throw InputError("--tip: at least one FINGER=MARKER (e.g. --tip index=Index)");
  }
  for (const auto& t : o.tips) {
    const auto eq = t.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == t.size()) {
      throw InputError("--tip: expected FINGER=MARKER, got '" + t + "'");
    }
    c.fingers.push_back({t.substr(0, eq), tp::markerIdOf(t.substr(eq + 1), names, "--tip")});
  }
  return c;
}

}  // namespace skillsynth::cli
