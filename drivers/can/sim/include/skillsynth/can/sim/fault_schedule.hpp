#pragma once
// skillsynth-drive-sim's scripted faults (--drop-tpdo, --emcy, --bus-off
// NAME@SECONDS), resolved against the robot description once, at start-up:
// a misspelt joint is refused before any interface is opened, and the bench
// loop compares times and indices, never names. Non-RT, one thread.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "skillsynth/can/can_config.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::can::sim {

enum class FaultKind {
  kDropTpdo,   ///< that drive stops sending TPDO1
  kEmergency,  ///< that drive sends EMCY 1000h and faults
  kBusOff,     ///< the drives on that bus fall silent
};

/// The command-line option that schedules `kind`, without the dashes.
[[nodiscard]] std::string_view optionName(FaultKind kind) noexcept;

struct ScheduledFault {
  FaultKind kind = FaultKind::kDropTpdo;
  std::string target;     ///< as given: an actuator, or a bus for kBusOff
  std::size_t index = 0;  ///< robot.actuators index, or config.buses index for kBusOff
  double at_s = 0.0;      ///< since the tool started
};

/// Parses "NAME@SECONDS" for `kind` and resolves NAME. Drive faults need a
/// CiA 402 description (a packed-frame hand has no per-drive PDOs); bus-off
/// takes any bus. Throws std::invalid_argument saying "--OPTION TEXT: ..."
/// (expected NAME@SECONDS, or no such CiA 402 actuator / bus).
[[nodiscard]] ScheduledFault parseScheduledFault(FaultKind kind, const std::string& text,
                                                 const hal::RobotConfig& robot,
                                                 const CanConfig& config);

/// The faults of one run in time order, each fired once.
class FaultSchedule {
 public:
  /// Kept in time order; faults at the same instant keep the order added.
  void add(ScheduledFault fault);
  /// Calls fire(fault) for every fault due at `t_s` not fired yet, earliest first.
  template <class Fire>
  void fireDue(double t_s, Fire&& fire) {
    for (; next_ < faults_.size() && faults_[next_].at_s <= t_s; ++next_) {
      fire(faults_[next_]);
    }
  }
  [[nodiscard]] std::size_t pending() const noexcept { return faults_.size() - next_; }

 private:
  std::vector<ScheduledFault> faults_;
  std::size_t next_ = 0;
};

}  // namespace skillsynth::can::sim
