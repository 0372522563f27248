#include "skillsynth/hal/mock/gaussian_noise.hpp"

#include <cmath>
#include <numbers>

namespace skillsynth::hal::mock {
namespace {

// splitmix64 spreads one 64-bit seed over xoshiro's 256-bit state, the seeding
// its authors recommend (Blackman & Vigna, "Scrambled linear pseudorandom
// number generators", 2021). Constants from that paper.
std::uint64_t splitMix64(std::uint64_t& x) noexcept {
  x += 0x9E37'79B9'7F4A'7C15ULL;
  std::uint64_t z = x;
  z = (z ^ (z >> 30U)) * 0xBF58'476D'1CE4'E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D0'49BB'1331'11EBULL;
  return z ^ (z >> 31U);
}

constexpr std::uint64_t rotl(std::uint64_t x, unsigned k) noexcept {
  return (x << k) | (x >> (64U - k));
}

}  // namespace

GaussianNoise::GaussianNoise(std::uint64_t seed) noexcept {
  std::uint64_t x = seed;
  for (auto& word : state_) {
    word = splitMix64(x);
  }
}

std::uint64_t GaussianNoise::nextBits() noexcept {
  // xoshiro256** (same reference as above).
  const std::uint64_t result = rotl(state_[1] * 5U, 7U) * 9U;
  const std::uint64_t t = state_[1] << 17U;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45U);
  return result;
}

double GaussianNoise::nextUniformOpen() noexcept {
  // 53 random bits -> (0, 1]: (k + 1) / 2^53 for k in [0, 2^53).
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  return static_cast<double>((nextBits() >> 11U) + 1U) * kScale;
}

double GaussianNoise::nextStandard() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Basic Box-Muller: constant time, unlike the polar method's rejection loop.
  const double radius = std::sqrt(-2.0 * std::log(nextUniformOpen()));
  const double angle = 2.0 * std::numbers::pi * nextUniformOpen();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

double GaussianNoise::next(double sigma) noexcept {
  if (!(sigma > 0.0)) {
    return 0.0;
  }
  return sigma * nextStandard();
}

}  // namespace skillsynth::hal::mock
