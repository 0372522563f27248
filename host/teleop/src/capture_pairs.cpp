#include "skillsynth/host/teleop/capture_pairs.hpp"

#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace skillsynth::host::teleop {

CapturePairs assemblePairs(const std::vector<CapturedPosture>& postures,
                           const std::vector<std::string>& fingers) {
  CapturePairs out;
  const auto n = static_cast<Eigen::Index>(postures.size() * fingers.size());
  out.pairs.h_mm.resize(n, 3);
  out.pairs.g_mm.resize(n, 3);
  Eigen::Index row = 0;
  for (const CapturedPosture& p : postures) {
    if (p.h_mm.size() != fingers.size() || p.g_mm.size() != fingers.size()) {
      throw std::invalid_argument("assemblePairs: posture '" + p.name +
                                  "' has a different finger count");
    }
    for (std::size_t f = 0; f < fingers.size(); ++f, ++row) {
      out.pairs.h_mm.row(row) = p.h_mm[f].transpose();
      out.pairs.g_mm.row(row) = p.g_mm[f].transpose();
      out.pairs.lines.push_back(static_cast<std::size_t>(row + 1));
      out.labels.push_back(p.name + "/" + fingers[f]);
    }
  }
  return out;
}

std::string formatPairsCsv(const std::vector<CapturedPosture>& postures,
                           const std::vector<std::string>& fingers) {
  std::ostringstream out;
  out << "# skillsynth calibrate --capture: h = the operator's fingertip in their hand frame "
         "(mean of a still hold), g = the robot's fingertip by forward kinematics of the "
         "commanded posture; mm\n";
  for (std::size_t p = 0; p < postures.size(); ++p) {
    out << "# posture " << p + 1 << ": " << postures[p].name << "\n";
  }
  for (std::size_t f = 0; f < fingers.size(); ++f) {
    out << "# finger " << f + 1 << ": " << fingers[f] << "\n";
  }
  out << "posture,finger,hx,hy,hz,gx,gy,gz,frames,spread_mm\n" << std::fixed;
  for (std::size_t p = 0; p < postures.size(); ++p) {
    const CapturedPosture& c = postures[p];
    if (c.h_mm.size() != fingers.size() || c.g_mm.size() != fingers.size()) {
      throw std::invalid_argument("formatPairsCsv: posture '" + c.name +
                                  "' has a different finger count");
    }
    for (std::size_t f = 0; f < fingers.size(); ++f) {
      out << std::setprecision(0) << p + 1 << "," << f + 1 << std::setprecision(4);
      for (int k = 0; k < 3; ++k) {
        out << "," << c.h_mm[f][k];
      }
      for (int k = 0; k < 3; ++k) {
        out << "," << c.g_mm[f][k];
      }
      out << std::setprecision(0) << "," << c.frames << std::setprecision(3) << "," << c.spread_mm
          << "\n";
    }
  }
  return out.str();
}

}  // namespace skillsynth::host::teleop
