#pragma once
// The teleoperation map of the Gifu study, one mocap frame at a time:
// markers -> hand frame (three base markers) -> fingertips in the hand frame
// (mm) -> calibration M ([g 1] = [h 1] M) -> fingertip targets in the robot's
// hand frame -> per-finger IK (FingerTracker: warm start, fault reactions) ->
// the robot's position and velocity limits -> one setpoint vector in the
// controller's actuator order. Joints no finger drives keep their start
// value. Whatever happens, the vector it returns is finite. Non-RT host code.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/teleop/finger_tracker.hpp"
#include "skillsynth/host/teleop/marker_packet.hpp"
#include "skillsynth/host/teleop/teleop_counters.hpp"

namespace skillsynth::host::teleop {

struct FingerBinding {
  std::string finger;    ///< thumb, index, middle, ring, little
  std::uint32_t tip_id;  ///< its fingertip marker
};

/// Limits of one controller joint (from the robot description).
struct JointLimit {
  double min_rad = -3.14159;
  double max_rad = 3.14159;
  double velocity_max_rad_s = 3.0;
};

struct TeleopMapConfig {
  /// Base markers: the origin, one on the x axis, one in the x-y plane
  /// (calib/hand_frame.hpp). All 0: none, the fingertips arrive in the hand
  /// frame already (a CSV of fingertip positions, `--base none`).
  std::array<std::uint32_t, 3> base_ids{};
  std::vector<FingerBinding> fingers;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();  ///< mm, row-vector convention
  FingerFaultPolicy policy;
};

class TeleopMapper {
 public:
  /// `joint_names`/`limits`/`start_rad`: the controller's actuators in its
  /// order. Builds one IK solver per finger (its table: ~0.2 s each). Throws
  /// InputError for a finger the robot lacks or whose joints the controller
  /// does not have.
  TeleopMapper(const kinematics::RobotKinematics& robot, TeleopMapConfig config,
               std::vector<std::string> joint_names, std::vector<JointLimit> limits,
               std::vector<double> start_rad);
  ~TeleopMapper();
  TeleopMapper(const TeleopMapper&) = delete;
  TeleopMapper& operator=(const TeleopMapper&) = delete;

  /// One frame that arrived; `dt_s` the time since the previous step (the
  /// velocity limit's budget). Returns the setpoint vector.
  const std::vector<double>& onFrame(const MarkerPacket& packet, double dt_s);
  /// A frame that did not arrive in time: every finger extrapolates or holds.
  const std::vector<double>& onMissingFrame(double dt_s);

  [[nodiscard]] const std::vector<double>& output() const noexcept { return out_; }
  [[nodiscard]] const TeleopCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] TeleopCounters& counters() noexcept { return counters_; }
  [[nodiscard]] const std::vector<std::string>& jointNames() const noexcept { return names_; }
  /// Seconds the last step spent in IK (every finger).
  [[nodiscard]] double lastIkSeconds() const noexcept { return last_ik_s_; }
  /// The fingertip targets of the last frame in the robot hand frame (mm),
  /// NaN where missing: what the IK was asked for.
  [[nodiscard]] const std::vector<Eigen::Vector3d>& lastTargetsMm() const noexcept {
    return targets_mm_;
  }

 private:
  struct Finger;
  /// `targets` empty: a step without a frame.
  const std::vector<double>& advance(const std::vector<std::optional<Eigen::Vector3d>>& targets,
                                     double dt_s);

  TeleopMapConfig config_;
  std::vector<std::string> names_;
  std::vector<JointLimit> limits_;
  std::vector<double> out_;
  std::vector<std::unique_ptr<Finger>> fingers_;
  std::vector<Eigen::Vector3d> targets_mm_;
  TeleopCounters counters_;
  double last_ik_s_ = 0.0;
};

}  // namespace skillsynth::host::teleop
