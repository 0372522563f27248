#pragma once
// The synthetic operator of `skillsynth mocap-operator`, a stand-in for a
// person in the calibration session: it acts on the posture commanded to the
// robot a reaction time after it was commanded, shapes its hand towards it
// with a first-order lag, and its fingertips sit where the known map puts
// them, in its own hand frame,
//   h = s R g + t,   g = the robot's fingertip (forward kinematics, mm),
// i.e. [g 1] = [h 1] M_true (operatorTruth). Around that: the hand drifting
// and turning slowly in the room, marker noise, occluded frames, and on
// request a wander that never holds still. Non-RT host code.

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "skillsynth/host/calib/point_fit.hpp"
#include "skillsynth/host/teleop/calibration_postures.hpp"
#include "skillsynth/host/teleop/marker_packet.hpp"

namespace skillsynth::host::teleop {

/// h = s R g + t.
struct OperatorMap {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();
  double scale = 1.0;
};

/// The calibration M_true the session should find: [g 1] = [h 1] M with
/// M = [R / s, 0; -t' R / s, 1] (rigid with scale 1 / s).
[[nodiscard]] calib::FitResult operatorTruth(const OperatorMap& map);

/// Marker `marker` (an index into the packet's markers) is NaN in frames
/// first..last, both included.
struct MarkerOcclusion {
  std::size_t marker = 0;
  std::uint32_t first = 0;
  std::uint32_t last = 0;
};

/// "NAME@FIRST:LAST", NAME one of `markers`. Throws InputError naming
/// --occlude and the text.
[[nodiscard]] MarkerOcclusion parseOcclusion(const std::string& text,
                                             const std::vector<std::string>& markers);

/// The commanded postures seen, each acted on `reaction_s` after it arrived.
class ReactionDelay {
 public:
  explicit ReactionDelay(double reaction_s)
      : reaction_ns_(static_cast<std::int64_t>(reaction_s * 1e9)) {}
  void push(std::int64_t received_ns, std::vector<double> posture);
  /// The latest posture at least the reaction time old at `now_ns` (the older
  /// ones are passed over), nullopt when none became due.
  [[nodiscard]] std::optional<std::vector<double>> due(std::int64_t now_ns);

 private:
  std::int64_t reaction_ns_;
  std::deque<std::pair<std::int64_t, std::vector<double>>> seen_;
};

struct OperatorMotion {
  double lag_s = 0.15;     ///< first-order lag towards the acted-on posture
  double noise_mm = 0.3;   ///< per marker coordinate, Gaussian
  double wander_mm = 0.0;  ///< radius of a circle at 0.7 Hz, in the hand frame
  unsigned seed = 1;
};

/// Base markers on the back of the operator's hand, hand frame (mm): origin
/// (Hand top), on the x axis (Hand right), in the x-y plane (Hand left).
[[nodiscard]] const std::vector<Eigen::Vector3d>& operatorBaseMarkersMm();

class SyntheticOperator {
 public:
  /// `fk` outlives the operator; `posture` is where the hand starts (rad,
  /// the controller's actuator order).
  SyntheticOperator(const FingertipKinematics& fk, OperatorMap map, OperatorMotion motion,
                    std::vector<MarkerOcclusion> occlusions, std::vector<double> posture);

  void setTarget(std::vector<double> posture) { target_ = std::move(posture); }
  /// One mocap frame at `t_s`, `dt_s` after the last: the hand moved towards
  /// the target, then its markers in the room (base ones first, ids from 1).
  [[nodiscard]] MarkerPacket frame(std::uint32_t frame, double t_s, double dt_s,
                                   std::uint64_t capture_us);
  [[nodiscard]] const std::vector<double>& posture() const noexcept { return q_; }

 private:
  const FingertipKinematics& fk_;
  OperatorMap map_;
  OperatorMotion motion_;
  std::vector<MarkerOcclusion> occlusions_;
  std::vector<double> q_;
  std::vector<double> target_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace skillsynth::host::teleop
