#pragma once
// The starting tape of the swap, made the way the study's subject found the
// skill (issue 16): a looped keyframe trajectory of the four fingers with
// kicks, every part of it a parameter (keyframe angles and timing, kick
// amplitudes and instants), written as a 30 Hz recording like an operator's
// tape. swap_search.hpp searches the parameters with the project's CMA-ES.
//
//   keyframes: K postures of the 12 finger actuators (abduction, proximal,
//     middle of index, middle, ring, little) at t_k = (k + d_k) T / K, with
//     d_0 = 0 and |d_k| <= kMaxTimingShift; between them a periodic
//     Catmull-Rom spline (so the loop wraps smoothly);
//   kicks: one per finger on its proximal joint: at instant u_j T the angle
//     jumps by a_j within one tape sample and returns linearly over
//     kKickReturnS (slower than prepare's kick threshold, so prepare sees
//     the rise as the kick and the return as smooth motion);
//   the thumb holds 0 (the study's thumb was not available for the swap).
// Non-RT host code.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::host::physics {

inline constexpr int kKeyframes = 4;
inline constexpr int kFingerActuators = 12;
inline constexpr int kKicks = 4;
inline constexpr double kMaxTimingShift = 0.35;  ///< of the keyframe spacing
inline constexpr double kMaxKickRad = 0.18;      ///< 10 deg: inside the 6 rad/s limit at 30 Hz
inline constexpr double kKickReturnS = 0.4;
inline constexpr double kTapeRateHz = 30.0;  ///< the study's mocap rate

/// The parameters as one vector (the search's x), in this order:
///   [K-1 timing shifts d_1..d_(K-1)] [K x 12 keyframe angles, rad]
///   [kKicks amplitudes a_j, rad] [kKicks instants u_j in [0, 1)]
struct KeyframeLayout {
  [[nodiscard]] static int dimension() {
    return (kKeyframes - 1) + kKeyframes * kFingerActuators + 2 * kKicks;
  }
  [[nodiscard]] static int timing(int k) { return k - 1; }
  [[nodiscard]] static int angle(int k, int actuator) {
    return (kKeyframes - 1) + k * kFingerActuators + actuator;
  }
  [[nodiscard]] static int kickAmplitude(int j) {
    return (kKeyframes - 1) + kKeyframes * kFingerActuators + j;
  }
  [[nodiscard]] static int kickInstant(int j) { return kickAmplitude(kKicks) + j; }
};

/// Names of the 12 finger actuators in layout order: index_abd, index_prox, ...
[[nodiscard]] std::vector<std::string> fingerActuatorOrder();

/// Box bounds of the parameters (joint ranges of `robot` less a margin).
void keyframeBounds(const hal::RobotConfig& robot, Eigen::VectorXd& lower, Eigen::VectorXd& upper);

/// A starting point: a flexion wave running from the index to the little
/// finger once per period, small kicks spread over the period.
[[nodiscard]] Eigen::VectorXd initialKeyframes();

/// The tape of parameters `x` over one period `period_s`, at kTapeRateHz,
/// every actuator of `robot` a column in deg (the thumb at 0). `comment` is
/// put in the header, and so are the parameters (kParamsComment), so a
/// search can start again from a tape. Throws std::invalid_argument for a
/// wrong dimension.
[[nodiscard]] Recording keyframeTape(const Eigen::VectorXd& x, double period_s,
                                     const hal::RobotConfig& robot, const std::string& comment);

/// The comment line that carries a tape's parameters: this prefix, then the
/// values separated by commas.
inline constexpr const char* kParamsComment = "swap-search params: ";

/// The parameters a keyframe tape carries in its comments. Throws
/// InputError naming `name` when there are none or they do not parse.
[[nodiscard]] Eigen::VectorXd keyframeParams(const Recording& tape, const std::string& name);

}  // namespace skillsynth::host::physics
