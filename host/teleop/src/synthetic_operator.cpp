#include "skillsynth/host/teleop/synthetic_operator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "skillsynth/host/input_error.hpp"

namespace skillsynth::host::teleop {

calib::FitResult operatorTruth(const OperatorMap& map) {
  calib::FitResult truth;
  truth.model = calib::FitModel::kRigid;
  truth.scale = 1.0 / map.scale;
  truth.m.setZero();
  truth.m.topLeftCorner<3, 3>() = map.r / map.scale;
  truth.m.block<1, 3>(3, 0) = -map.t_mm.transpose() * map.r / map.scale;
  truth.m(3, 3) = 1.0;
  return truth;
}

MarkerOcclusion parseOcclusion(const std::string& text, const std::vector<std::string>& markers) {
  const std::size_t at = text.rfind('@');
  const std::size_t colon = text.rfind(':');
  const auto refuse = [&] {
    return InputError(
        "--occlude: expected FINGER@FIRST:LAST (frames; a finger of --fingers or a base "
        "marker), got '" +
        text + "'");
  };
  if (at == std::string::npos || colon == std::string::npos || colon < at) {
    throw refuse();
  }
  const auto it = std::find(markers.begin(), markers.end(), text.substr(0, at));
  if (it == markers.end()) {
    throw refuse();
  }
  MarkerOcclusion occ;
  occ.marker = static_cast<std::size_t>(it - markers.begin());
  try {
    occ.first = static_cast<std::uint32_t>(std::stoul(text.substr(at + 1, colon - at - 1)));
    occ.last = static_cast<std::uint32_t>(std::stoul(text.substr(colon + 1)));
  } catch (const std::exception&) {  // std::stoul: not a number, or out of range
    throw refuse();
  }
  return occ;
}

void ReactionDelay::push(std::int64_t received_ns, std::vector<double> posture) {
  seen_.emplace_back(received_ns, std::move(posture));
}

std::optional<std::vector<double>> ReactionDelay::due(std::int64_t now_ns) {
  std::optional<std::vector<double>> latest;
  while (!seen_.empty() && seen_.front().first <= now_ns - reaction_ns_) {
    latest = std::move(seen_.front().second);
    seen_.pop_front();
  }
  return latest;
}

const std::vector<Eigen::Vector3d>& operatorBaseMarkersMm() {
  static const std::vector<Eigen::Vector3d> base = {{0, 0, 0}, {80.0, 0, 0}, {20.0, 60.0, 0}};
  return base;
}

SyntheticOperator::SyntheticOperator(const FingertipKinematics& fk, OperatorMap map,
                                     OperatorMotion motion, std::vector<MarkerOcclusion> occlusions,
                                     std::vector<double> posture)
    : fk_(fk),
      map_(std::move(map)),
      motion_(motion),
      occlusions_(std::move(occlusions)),
      q_(std::move(posture)),
      target_(q_),
      rng_(motion.seed),
      noise_(0.0, std::max(motion.noise_mm, 1e-12)) {}  // the distribution needs sigma > 0

MarkerPacket SyntheticOperator::frame(std::uint32_t frame, double t_s, double dt_s,
                                      std::uint64_t capture_us) {
  const double a = 1.0 - std::exp(-dt_s / std::max(motion_.lag_s, 1e-3));
  for (std::size_t j = 0; j < q_.size(); ++j) {
    q_[j] += a * (target_[j] - q_[j]);
  }
  // The operator's hand in the room: drifting slowly, turned and tilted.
  const Eigen::Vector3d origin(400.0 + 15.0 * std::sin(2 * M_PI * 0.05 * t_s),
                               150.0 + 10.0 * std::cos(2 * M_PI * 0.04 * t_s), 900.0);
  const Eigen::Matrix3d hand =
      (Eigen::AngleAxisd(0.6 + 0.1 * std::sin(2 * M_PI * 0.03 * t_s), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  std::vector<Eigen::Vector3d> h = operatorBaseMarkersMm();
  // A circle at constant speed (2 pi 0.7 Hz x wander_mm): two sinusoids of
  // different frequencies would turn back together now and then, and the
  // hand would hold still for a moment it must not have.
  const Eigen::Vector3d wander =
      motion_.wander_mm *
      Eigen::Vector3d(std::sin(2 * M_PI * 0.7 * t_s), std::cos(2 * M_PI * 0.7 * t_s), 0.0);
  for (const Eigen::Vector3d& g : fk_.tipsMm(q_)) {
    h.push_back(map_.scale * map_.r * g + map_.t_mm + wander);
  }
  MarkerPacket packet;
  packet.frame = frame;
  packet.capture_us = capture_us;
  for (std::size_t m = 0; m < h.size(); ++m) {
    Eigen::Vector3d p = origin + hand * h[m];
    for (int k = 0; motion_.noise_mm > 0.0 && k < 3; ++k) {
      p[k] += noise_(rng_);
    }
    for (const MarkerOcclusion& occ : occlusions_) {
      if (occ.marker == m && frame >= occ.first && frame <= occ.last) {
        p.setConstant(std::numeric_limits<double>::quiet_NaN());
      }
    }
    packet.markers.push_back({static_cast<std::uint32_t>(m + 1), static_cast<float>(p.x()),
                              static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  return packet;
}

}  // namespace skillsynth::host::teleop
