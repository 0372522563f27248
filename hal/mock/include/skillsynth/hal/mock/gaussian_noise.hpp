#pragma once
// Seeded, allocation-free Gaussian noise for the bench plant's A/D channels.
// Own generator (xoshiro256**, seeded by splitmix64) and ziggurat transform
// rather than <random>: std::normal_distribution's output is implementation
// defined, and the mock must give the same codes for the same seed on every
// standard library. The ziggurat costs a table look-up and a multiply for
// ~99 % of samples; Box-Muller's log/sqrt/sin/cos cost ~40-90 ns a sample
// here, too much for 16 channels inside a 2 us cycle budget.

#include <array>
#include <cstdint>

namespace skillsynth::hal::mock {

/// Standard normal samples from a fixed seed. Fixed size (a 128-layer table
/// built in the constructor), no allocation; one instance per thread.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) noexcept;

  /// Next sample of N(0, 1). Rejection happens for ~1 % of samples and repeats
  /// with probability ~1 %, so the cost is bounded in practice, not in theory.
  [[nodiscard]] double nextStandard() noexcept;

  /// Next sample of N(0, sigma^2); exactly 0 (and no draw) when sigma <= 0, so a
  /// noiseless channel does not shift the stream of the others.
  [[nodiscard]] double next(double sigma) noexcept;

 private:
  static constexpr std::size_t kLayers = 128;

  [[nodiscard]] std::uint64_t nextBits() noexcept;
  /// Uniform in (0, 1]: never 0, so log() is finite.
  [[nodiscard]] double nextUniformOpen() noexcept;

  std::array<std::uint64_t, 4> state_{};
  // Ziggurat tables (Marsaglia & Tsang 2000): layer i accepts |v| < k_[i]
  // outright; x = v * w_[i]; f_[i] = exp(-x_i^2 / 2) at the layer's edge.
  std::array<std::uint32_t, kLayers> k_{};
  std::array<double, kLayers> w_{};
  std::array<double, kLayers> f_{};
};

}  // namespace skillsynth::hal::mock
