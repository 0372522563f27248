#include "skillsynth/hal/mock/gaussian_noise.hpp"

#include <cmath>
#include <cstdlib>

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

// 128-layer ziggurat constants: the base strip's right edge r and the area v
// of every layer (Marsaglia & Tsang, "The Ziggurat Method for Generating
// Random Variables", J. Stat. Software 5(8), 2000).
constexpr double kR = 3.442619855899;
constexpr double kV = 9.91256303526217e-3;
constexpr double kTwo31 = 2147483648.0;

}  // namespace

GaussianNoise::GaussianNoise(std::uint64_t seed) noexcept {
  std::uint64_t x = seed;
  for (auto& word : state_) {
    word = splitMix64(x);
  }
  // Table set-up as in the paper: layers from the top down, each of area v.
  double dn = kR;
  double tn = dn;
  const double q = kV / std::exp(-0.5 * dn * dn);
  k_[0] = static_cast<std::uint32_t>((dn / q) * kTwo31);
  k_[1] = 0;
  w_[0] = q / kTwo31;
  w_[kLayers - 1] = dn / kTwo31;
  f_[0] = 1.0;
  f_[kLayers - 1] = std::exp(-0.5 * dn * dn);
  for (std::size_t i = kLayers - 2; i >= 1; --i) {
    dn = std::sqrt(-2.0 * std::log(kV / dn + std::exp(-0.5 * dn * dn)));
    k_[i + 1] = static_cast<std::uint32_t>((dn / tn) * kTwo31);
    tn = dn;
    f_[i] = std::exp(-0.5 * dn * dn);
    w_[i] = dn / kTwo31;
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
  for (;;) {
    // Layer from the low bits, signed value from the high 32: independent bits
    // (the original shares them, a known flaw; Doornik 2005).
    const std::uint64_t bits = nextBits();
    const std::size_t layer = bits & (kLayers - 1U);
    const auto value = static_cast<std::int32_t>(static_cast<std::uint32_t>(bits >> 32U));
    const double x = static_cast<double>(value) * w_[layer];
    if (static_cast<std::uint64_t>(std::llabs(value)) < k_[layer]) {
      return x;  // inside the layer's rectangle: ~99 % of samples
    }
    if (layer == 0) {
      // Base strip beyond r: Marsaglia's exact tail method.
      double tail = 0.0;
      double y = 0.0;
      do {
        tail = -std::log(nextUniformOpen()) / kR;
        y = -std::log(nextUniformOpen());
      } while (y + y < tail * tail);
      return value > 0 ? kR + tail : -kR - tail;
    }
    // Wedge between the rectangle and the curve: accept under the density.
    const double u = nextUniformOpen();
    if (f_[layer] + u * (f_[layer - 1] - f_[layer]) < std::exp(-0.5 * x * x)) {
      return x;
    }
  }
}

double GaussianNoise::next(double sigma) noexcept {
  if (!(sigma > 0.0)) {
    return 0.0;
  }
  return sigma * nextStandard();
}

}  // namespace skillsynth::hal::mock
