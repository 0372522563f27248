#include "skillsynth/host/teleop/marker_take.hpp"

#include <algorithm>

#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/mocap_tsv.hpp"

namespace skillsynth::host::teleop {

MarkerPacket MarkerTake::packetOf(std::size_t k) const {
  MarkerPacket p;
  p.frame = frames[k];
  const auto row = static_cast<Eigen::Index>(k);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(3 * i);
    p.markers.push_back({static_cast<std::uint32_t>(i + 1), static_cast<float>(xyz_mm(row, c)),
                         static_cast<float>(xyz_mm(row, c + 1)),
                         static_cast<float>(xyz_mm(row, c + 2))});
  }
  return p;
}

MarkerTake readMarkerTake(const std::string& path) {
  if (path.ends_with(".csv")) {
    return readFingertipCsv(path);
  }
  const host::MocapRecording rec = host::readMocapTsv(path);
  MarkerTake take;
  take.source = path;
  take.frequency_hz = rec.frequency_hz;
  take.names = rec.markers;
  take.t_s = rec.t_s;
  for (const int f : rec.frames) {
    if (f < 0) {
      throw InputError(locate(path, 0, "negative Frame number " + std::to_string(f)));
    }
    take.frames.push_back(static_cast<std::uint32_t>(f));
  }
  take.xyz_mm = rec.xyz_m * 1e3;  // NaN stays NaN: a lost marker is sent as NaN
  if (take.frames.empty()) {
    throw InputError(locate(path, 0, "no frames"));
  }
  return take;
}

std::uint32_t markerIdOf(const std::string& token, const std::vector<std::string>& names,
                         const std::string& field) {
  const bool numeric = !token.empty() && std::all_of(token.begin(), token.end(),
                                                     [](char c) { return c >= '0' && c <= '9'; });
  if (numeric) {
    const unsigned long id = std::stoul(token);
    if (id == 0 || (!names.empty() && id > names.size()) || id > 0xFFFFFFFFUL) {
      throw InputError(field + ": marker id " + token + " out of range (1.." +
                       std::to_string(names.size()) + ")");
    }
    return static_cast<std::uint32_t>(id);
  }
  const auto it = std::find(names.begin(), names.end(), token);
  if (it == names.end()) {
    std::string known;
    for (const auto& n : names) {
      known += (known.empty() ? "" : ", ") + n;
    }
    throw InputError(
        field + ": no marker '" + token + "'" +
        (names.empty() ? " (give --labels TAKE.tsv to use names)" : " (markers: " + known + ")"));
  }
  return static_cast<std::uint32_t>(it - names.begin() + 1);
}

}  // namespace skillsynth::host::teleop
