#pragma once
// Turns timestamped setpoints arriving at any rate (30 Hz typical) into one
// reference per cycle. Stamps are the source's clock: only differences between
// two stamps are used, never a comparison with the RT clock; the RT side
// times a segment from the RT time (`arrival_ns`) the setpoint was received.
//
// kHold (zero-order hold): the newest setpoint applies as given (position,
//   velocity, feed-forward) from the cycle it arrives, so a prepared
//   trajectory's kicks stay steps.
// kLinear: when setpoint k arrives at RT time t_k, the reference moves
//   linearly from setpoint k-1's values to setpoint k's over the interval
//   stamp_k - stamp_{k-1}, then holds at k. One setpoint of delay, no clock
//   synchronisation. The velocity reference is the segment's slope (0 once it
//   holds); the feed-forward is interpolated the same way. A segment whose
//   stamp interval is not positive or longer than `max_segment_ns` (the
//   stream was interrupted) is a step to setpoint k.

#include <cstdint>
#include <span>

#include "skillsynth/rt/controller.hpp"
#include "skillsynth/rt/controller_channels.hpp"
#include "skillsynth/rt/joint_reference.hpp"

namespace skillsynth::rt {

class SetpointInterpolator {
 public:
  SetpointInterpolator() = default;
  /// `joint_count` <= hal::kMaxJoints (the caller checked it).
  SetpointInterpolator(InterpolationMode mode, std::uint32_t joint_count,
                       std::int64_t max_segment_ns) noexcept
      : mode_(mode), joint_count_(joint_count), max_segment_ns_(max_segment_ns) {}

  /// RT. Takes a validated position setpoint received at RT time `arrival_ns`.
  void push(const Setpoint& setpoint, std::int64_t arrival_ns) noexcept;

  /// Forgets every setpoint (the next one is a first one again).
  void clear() noexcept;

  [[nodiscard]] bool hasSetpoint() const noexcept { return count_ > 0; }
  /// The newest setpoint pushed (valid when hasSetpoint()).
  [[nodiscard]] const Setpoint& newest() const noexcept { return newest_; }

  /// RT. Writes the reference at RT time `now_ns` into the first joint_count
  /// entries of `out`. False (and `out` untouched) before the first setpoint.
  [[nodiscard]] bool sample(std::int64_t now_ns, std::span<JointReference> out) const noexcept;

 private:
  InterpolationMode mode_ = InterpolationMode::kHold;
  std::uint32_t joint_count_ = 0;
  std::int64_t max_segment_ns_ = 0;
  std::uint64_t count_ = 0;
  Setpoint previous_{};
  Setpoint newest_{};
  std::int64_t arrival_ns_ = 0;  // RT time the newest setpoint arrived
  std::int64_t segment_ns_ = 0;  // stamp interval of the current segment; 0 = step
};

}  // namespace skillsynth::rt
