#pragma once
// What `skillsynth home` follows of a homing in the controller's status:
// which joints it asked for (as the HOME command's mask), each joint's phase
// as it changes and when it was done, and at the end whether every joint
// asked for is referenced. Pure: no DDS traffic here, so every rule is
// testable on hand-made statuses. Non-RT.

#include <cstdint>
#include <string>
#include <vector>

#include "skillsynth/host/dds/endpoints.hpp"

namespace skillsynth::host::dds {

/// rt::HomingPhase::kDone as ControllerStatus.homing_phase carries it.
inline constexpr std::uint8_t kHomingPhaseDone = 5;

/// The HOME command's mask for the joints `wanted` (bit i: names[i], the
/// controller's actuator order); none wanted: 0, every joint with a homing
/// method. Throws std::invalid_argument "'X' is not a joint of ROBOT (a, b, ...)".
[[nodiscard]] std::uint32_t homingMask(const std::vector<std::string>& names,
                                       const std::vector<std::string>& wanted,
                                       const std::string& robot);

/// Every joint the homing was for is referenced: those of `mask`, or with
/// mask 0 those the controller chose (its homing_mask).
[[nodiscard]] bool everyAskedJointReferenced(const Status& status, std::uint32_t mask) noexcept;

struct JointHoming {
  std::string name;
  std::uint8_t phase = 0;
  double done_after_s = -1.0;  ///< from the command to the status that showed it done; < 0 not yet
};

class HomingWatch {
 public:
  explicit HomingWatch(const std::vector<std::string>& names);

  /// The joints whose phase `status` changed, in actuator order; a joint's
  /// first kHomingPhaseDone stamps done_after_s with `elapsed_s`.
  std::vector<std::uint32_t> update(const Status& status, double elapsed_s);

  [[nodiscard]] const std::vector<JointHoming>& joints() const noexcept { return joints_; }

 private:
  std::vector<JointHoming> joints_;
};

}  // namespace skillsynth::host::dds
