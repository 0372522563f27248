#pragma once
// The console's tape (issue 17): a recording loaded from a path on the host
// or uploaded from the page, prepared with the project's `prepare` options
// (speed-up, smoothing, kicks, loop; host/traj/prepare_recording.hpp), shown
// as the plot of what will be sent, and played as setpoints in the
// controller's joint order (joints the tape lacks are held where they are
// when it starts). Nothing is played that the controller would refuse: a
// column it does not have, a prepared sample outside a joint's range or
// faster than its velocity limit are refused when the tape is loaded or
// prepared. Non-RT host code.

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/prepare_recording.hpp"

namespace skillsynth::host::console {

struct TapeOptions {
  double speedup = 1.0;  ///< prepare --speedup (alpha)
  bool smooth = true;    ///< false: prepare --no-smooth
  bool kicks = true;     ///< false: prepare --no-kicks
  bool loop = false;     ///< prepare --loop, and play it again and again
};

class TapeSession {
 public:
  /// `joints`: the controller's actuators in setpoint order; `robot`: their
  /// limits (the description), when the console has it.
  TapeSession(std::vector<std::string> joints, std::optional<hal::RobotConfig> robot);

  /// A new tape (forgets the prepared one). Throws InputError when a column
  /// names a joint the controller does not have.
  void load(Recording recording, const std::string& name);
  /// Runs prepare on the loaded tape. Throws InputError: no tape, prepare's
  /// refusals (file and line), a sample outside a joint's limits.
  void prepare(const TapeOptions& options);

  [[nodiscard]] bool loaded() const noexcept { return recording_.has_value(); }
  [[nodiscard]] bool prepared() const noexcept { return prepared_.has_value(); }
  /// Changes with every load and prepare (the page fetches the plot again).
  [[nodiscard]] std::uint64_t version() const noexcept { return version_; }
  /// Output samples, their rate, and whether the tape loops.
  [[nodiscard]] std::size_t samples() const;
  [[nodiscard]] double rateHz() const;
  [[nodiscard]] bool loops() const noexcept { return options_.loop; }
  /// Setpoint positions (rad, controller order) of prepared sample `k`;
  /// joints the tape lacks take `held_rad`.
  [[nodiscard]] std::vector<double> sample(std::size_t k,
                                           const std::vector<double>& held_rad) const;

  /// Name, input and output samples and rates, duration, kicks, options, warnings.
  [[nodiscard]] nlohmann::json summary() const;
  /// What will be sent (or, before prepare, the loaded tape): times and one
  /// series per tape joint in rad, at most `max_points` points each, and the
  /// kicks' times.
  [[nodiscard]] nlohmann::json plot(std::size_t max_points) const;

 private:
  std::vector<std::string> joints_;
  std::optional<hal::RobotConfig> robot_;
  std::optional<Recording> recording_;
  std::string name_;
  std::vector<int> column_of_joint_;  ///< tape column of each controller joint, -1: held
  std::optional<traj::PreparedRecording> prepared_;
  Eigen::MatrixXd prepared_rad_;
  TapeOptions options_;
  std::uint64_t version_ = 0;
};

}  // namespace skillsynth::host::console
