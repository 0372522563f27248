#include "skillsynth/host/traj/synth_demo.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace skillsynth::host::traj {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kTremorDeg = 0.35;  // physiological tremor under teleoperation
constexpr double kNoiseDeg = 0.04;   // bound of the mocap noise; keeps idle changes < 0.1 deg

// A joint's rest posture, motion amplitudes per harmonic, and its range (deg).
struct JointShape {
  double base_deg;
  std::array<double, 3> amp_deg;
  double min_deg;
  double max_deg;
};

// Flexion joints (thumb, prox, mid) move within 0..90 deg, abduction within
// -15..15 deg: plausible for the Gifu Hand III, which is all a demo needs.
constexpr std::array<JointShape, 16> kShapes = {{
    {45.0, {14.0, 4.0, 1.5}, 0.0, 90.0},   // thumb_j1
    {20.0, {8.0, 3.0, 1.0}, 0.0, 90.0},    // thumb_j2
    {30.0, {12.0, 4.0, 1.5}, 0.0, 90.0},   // thumb_j3
    {25.0, {10.0, 3.0, 1.0}, 0.0, 90.0},   // thumb_j4
    {-4.0, {4.0, 1.5, 0.5}, -15.0, 15.0},  // index_abd
    {30.0, {18.0, 5.0, 2.0}, 0.0, 90.0},   // index_prox
    {28.0, {15.0, 4.0, 1.5}, 0.0, 90.0},   // index_mid
    {0.0, {3.0, 1.0, 0.5}, -15.0, 15.0},   // middle_abd
    {32.0, {20.0, 5.0, 2.0}, 0.0, 90.0},   // middle_prox
    {30.0, {16.0, 4.0, 1.5}, 0.0, 90.0},   // middle_mid
    {3.0, {3.0, 1.0, 0.5}, -15.0, 15.0},   // ring_abd
    {30.0, {18.0, 5.0, 2.0}, 0.0, 90.0},   // ring_prox
    {28.0, {15.0, 4.0, 1.5}, 0.0, 90.0},   // ring_mid
    {7.0, {3.5, 1.0, 0.5}, -15.0, 15.0},   // little_abd
    {26.0, {14.0, 4.0, 1.5}, 0.0, 90.0},   // little_prox
    {24.0, {12.0, 3.0, 1.0}, 0.0, 90.0},   // little_mid
}};

// Planted kicks: (actuator, time in s); flexion joints flicking during the swap.
constexpr std::array<std::pair<Eigen::Index, double>, 3> kKicks = {{
    {5, 2.0},   // index_prox
    {12, 3.9},  // ring_mid
    {2, 5.4},   // thumb_j3
}};

// Samples of the kick's decay back to the smooth motion; slow enough that no
// later sample changes by more than the 4.5 deg threshold.
constexpr double kKickDecaySamples = 15.0;

class Noise {
 public:
  explicit Noise(std::uint64_t seed) : gen_(seed) {}
  /// Uniform in [0, 1): the top 53 bits of one draw.
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  /// Bell-shaped, bounded to [-bound, bound]: the mean of three uniforms.
  double bounded(double bound) { return bound * ((uniform() + uniform() + uniform()) / 1.5 - 1.0); }

 private:
  std::mt19937_64 gen_;
};

std::string fixed(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// What a seed varies: motion amplitudes within +-10 %, tremor frequency and
/// phase, per joint.
struct SeedVariation {
  std::array<std::array<double, 3>, 16> amp{};
  std::array<double, 16> tremor_hz{};
  std::array<double, 16> tremor_phase{};
};

/// The seed's first draws, before any sample's noise.
SeedVariation variationOf(Noise& noise) {
  SeedVariation v;
  for (std::size_t j = 0; j < kShapes.size(); ++j) {
    for (std::size_t h = 0; h < 3; ++h) {
      v.amp[j][h] = kShapes[j].amp_deg[h] * (0.9 + 0.2 * noise.uniform());
    }
    v.tremor_hz[j] = 8.0 + 3.0 * noise.uniform();
    v.tremor_phase[j] = kTwoPi * noise.uniform();
  }
  return v;
}

/// The smooth swap, tremor and noise of every sample: `motion_samples` of
/// the swap, then the idle rest up to `n`.
void writeMotion(Recording& rec, Eigen::Index n, Eigen::Index motion_samples,
                 const SeedVariation& var, Noise& noise) {
  const auto joints = static_cast<Eigen::Index>(kGifuActuators.size());
  rec.t_s.resize(static_cast<std::size_t>(n));
  rec.values.resize(n, joints);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kSynthRateHz;
    rec.t_s[static_cast<std::size_t>(i)] = t;
    const bool moving = i < motion_samples;
    const double phase = kTwoPi * t / kSynthSwapS;
    const double envelope =
        moving ? std::pow(std::sin(std::numbers::pi * t / kSynthSwapS), 2) : 0.0;
    for (Eigen::Index j = 0; j < joints; ++j) {
      const auto& shape = kShapes[static_cast<std::size_t>(j)];
      // The balls travel across the hand: each finger lags the one before.
      const Eigen::Index finger = j < 4 ? 0 : 1 + (j - 4) / 3;  // thumb, index, ..., little
      const double lag = 0.6 * static_cast<double>(finger);
      double v = shape.base_deg;
      for (std::size_t h = 0; h < 3; ++h) {
        v += envelope * var.amp[static_cast<std::size_t>(j)][h] *
             std::sin(static_cast<double>(h + 1) * (phase - lag));
      }
      if (moving) {
        v += kTremorDeg * std::sin(kTwoPi * var.tremor_hz[static_cast<std::size_t>(j)] * t +
                                   var.tremor_phase[static_cast<std::size_t>(j)]);
      }
      v += noise.bounded(kNoiseDeg);
      rec.values(i, j) = v;
    }
  }
}

/// The kicks added onto the motion, each recorded in `out.planted_kicks`.
void plantKicks(SyntheticSwap& out, Eigen::Index motion_samples) {
  Recording& rec = out.recording;
  for (const auto& [joint, t] : kKicks) {
    const auto i0 = static_cast<Eigen::Index>(std::llround(t * kSynthRateHz));
    const auto& shape = kShapes[static_cast<std::size_t>(joint)];
    // Flick towards the middle of the range so the kick stays inside it.
    const double sign = rec.values(i0, joint) < 0.5 * (shape.min_deg + shape.max_deg) ? 1.0 : -1.0;
    for (Eigen::Index i = i0; i < motion_samples; ++i) {
      rec.values(i, joint) +=
          sign * kSynthKickDeg * std::exp(-static_cast<double>(i - i0) / kKickDecaySamples);
    }
    out.planted_kicks.push_back({joint, i0});
  }
}

/// Self-check of the construction: exactly the planted kicks exceed the
/// study's threshold, the idle part is quiet, and every angle is in range.
/// Throws std::logic_error otherwise (a bug here, not bad input).
void checkConstruction(const Recording& rec, Eigen::Index motion_samples) {
  std::size_t big = 0;
  for (Eigen::Index i = 1; i < rec.values.rows(); ++i) {
    for (Eigen::Index j = 0; j < rec.values.cols(); ++j) {
      const double change = std::abs(rec.values(i, j) - rec.values(i - 1, j));
      big += change > 4.5 ? 1U : 0U;
      if (i > motion_samples && change >= 0.1) {
        throw std::logic_error("synthesizeBallSwap: idle part not quiet");
      }
      const auto& shape = kShapes[static_cast<std::size_t>(j)];
      if (rec.values(i, j) < shape.min_deg || rec.values(i, j) > shape.max_deg) {
        throw std::logic_error("synthesizeBallSwap: angle out of range");
      }
    }
  }
  if (big != kKicks.size()) {
    throw std::logic_error("synthesizeBallSwap: " + std::to_string(big) + " kicks, expected 3");
  }
}

/// The recording's comments: that it is synthetic, and how it was made.
std::vector<std::string> descriptionOf(std::uint64_t seed) {
  return {
      "SYNTHETIC ball-swap-like recording, not a real operator: skillsynth synth-demo --seed " +
          std::to_string(seed),
      "16 Gifu Hand III actuators in deg at " + fixed(kSynthRateHz, 0) + " Hz: one swap of " +
          fixed(kSynthSwapS, 1) + " s, then " + fixed(kSynthIdleS, 1) + " s idle at rest",
      "motion: base posture + sin^2(pi t/" + fixed(kSynthSwapS, 1) +
          ") x 3 harmonics of the swap period, each finger lagging the previous one by 0.6 rad",
      "operator tremor " + fixed(kTremorDeg, 2) +
          " deg at 8-11 Hz while moving; mocap noise bounded to +-" + fixed(kNoiseDeg, 2) +
          " deg throughout",
      "kicks: " + fixed(kSynthKickDeg, 1) + " deg single-sample jumps decaying over " +
          fixed(kKickDecaySamples, 0) + " samples on " +
          std::string(kGifuActuators[static_cast<std::size_t>(kKicks[0].first)]) + " at " +
          fixed(kKicks[0].second, 1) + " s, " +
          std::string(kGifuActuators[static_cast<std::size_t>(kKicks[1].first)]) + " at " +
          fixed(kKicks[1].second, 1) + " s, " +
          std::string(kGifuActuators[static_cast<std::size_t>(kKicks[2].first)]) + " at " +
          fixed(kKicks[2].second, 1) + " s",
  };
}

}  // namespace

SyntheticSwap synthesizeBallSwap(std::uint64_t seed) {
  Noise noise(seed);
  const auto motion_samples = static_cast<Eigen::Index>(std::llround(kSynthSwapS * kSynthRateHz));
  const auto idle_samples = static_cast<Eigen::Index>(std::llround(kSynthIdleS * kSynthRateHz));
  const Eigen::Index n = motion_samples + idle_samples + 1;
  const SeedVariation variation = variationOf(noise);
  SyntheticSwap out;
  writeMotion(out.recording, n, motion_samples, variation, noise);
  plantKicks(out, motion_samples);
  out.idle_start_sample = motion_samples;
  checkConstruction(out.recording, motion_samples);
  for (const auto name : kGifuActuators) {
    out.recording.columns.push_back(columnName(name, AngleUnit::kDeg));
  }
  out.recording.comments = descriptionOf(seed);
  return out;
}

}  // namespace skillsynth::host::traj
