#pragma once
// What `play` watches in the controller's status while it streams (issue 9):
// a stream that the controller stops following must stop play with the
// reason, not run on to exit 0. Pure logic on ControllerStatus samples, so it
// is tested without DDS. Non-RT.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "skillsynth/host/dds/endpoints.hpp"

namespace skillsynth::host::dds {

/// Why a stream failed: a sentence for people and a word for scripts.
struct StreamFailure {
  std::string kind;    ///< "fault", "estop", "hold" or "rejected"
  std::string reason;  ///< e.g. "controller FAULT: position_limit on joint 3 (index_prox)"
};

class StreamWatch {
 public:
  /// `before`: the controller's status before the first setpoint; its
  /// rejection counters are the baseline.
  explicit StreamWatch(const Status& before);

  /// Accounts one status taken while streaming. FAULT and ESTOP fail the
  /// stream at once; HOLD once the stream has been followed in ENABLED (a
  /// controller still holding from an earlier stream is not this stream's
  /// failure); any setpoint rejected since the baseline fails it too.
  /// Returns the failure the first time one is seen, and the same afterwards.
  std::optional<StreamFailure> update(const Status& status);

  /// After the last setpoint (play ends with a HOLD setpoint of its own, so
  /// HOLD is expected now): FAULT, ESTOP and rejections still fail the stream.
  std::optional<StreamFailure> updateAfterEnd(const Status& status);

  /// Accounts, in order, each of `statuses` that comes from `robot` (empty:
  /// any robot), as update, or as updateAfterEnd when `ended`: the statuses
  /// a tool took from its reader. Returns the stream's failure once one is seen.
  std::optional<StreamFailure> updateFrom(const std::vector<Status>& statuses,
                                          const std::string& robot, bool ended);

  /// True once a status showed the controller ENABLED during the stream: a
  /// stream into a HOLD or DISABLED controller is sent but never followed.
  [[nodiscard]] bool followed() const noexcept { return enabled_seen_; }
  /// At the end of a stream that was never followed, the failure saying so.
  [[nodiscard]] std::optional<StreamFailure> notFollowed() const;

  /// The newest status seen.
  [[nodiscard]] const Status& latest() const noexcept { return latest_; }
  /// Setpoints rejected since the baseline.
  [[nodiscard]] std::uint64_t rejected() const noexcept;

 private:
  Status latest_;
  std::uint64_t rejected_baseline_ = 0;
  bool enabled_seen_ = false;
  bool ended_ = false;
  std::optional<StreamFailure> failure_;
};

}  // namespace skillsynth::host::dds
