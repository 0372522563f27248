#pragma once
// Self-collision of a serial chain as capsules (a segment swept by a sphere)
// fixed to the DH frames, read from the robot description:
//
//   kinematics:
//     collision:
//       source: "NOMINAL: ..."
//       min_frame_gap: 2        # capsules on frames closer than this are not checked
//       capsules:
//         - {name: upper_arm, frame: 2, from_m: [0, 0, 0], to_m: [0.425, 0, 0], radius_m: 0.06}
//
// `frame` 0 is the chain's base frame, i (1..n) the frame after joint i
// (standard DH), so neighbouring links, which always touch at their joint, are
// skipped by the frame gap. Non-RT host code; a const model may be shared.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "skillsynth/host/kinematics/dh_chain.hpp"

namespace skillsynth::host::learn {

struct Capsule {
  std::string name;
  int frame = 0;
  Eigen::Vector3d from_m = Eigen::Vector3d::Zero();  ///< in the capsule's frame
  Eigen::Vector3d to_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

struct CapsuleModel {
  std::vector<Capsule> capsules;
  int min_frame_gap = 2;
  std::string source;
  [[nodiscard]] bool empty() const { return capsules.empty(); }
};

/// Reads `kinematics.collision` of a robot description for a chain of `dof`
/// joints; an absent section gives an empty model. Throws InputError
/// ("file:line: collision: ...") on a malformed entry or a frame outside 0..dof.
[[nodiscard]] CapsuleModel loadCapsuleModel(const std::string& path, int dof);

/// World transforms of frames 0..n of the chain at q (frame 0 = the base).
[[nodiscard]] std::vector<kinematics::Pose> chainFrames(const kinematics::DhChain& chain,
                                                        const kinematics::JointVector& q);

/// Smallest distance between segments [p0, p1] and [q0, q1] (m).
[[nodiscard]] double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                     const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);

/// The first pair of capsules (indices) that overlap at q, if any.
struct CollisionCheck {
  bool colliding = false;
  int first = -1;
  int second = -1;
  double clearance_m = 0.0;  ///< smallest surface distance over the checked pairs (< 0: overlap)
};
[[nodiscard]] CollisionCheck checkSelfCollision(const CapsuleModel& model,
                                                const kinematics::DhChain& chain,
                                                const kinematics::JointVector& q);

}  // namespace skillsynth::host::learn
