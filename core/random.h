// The project's one source of reproducible random numbers: integer
// arithmetic fixed by its definition (unlike std::*_distribution, whose
// algorithms differ between standard libraries), so the same seed gives the
// same numbers on every platform. Sweeps draw from it by counter, the
// sensor models as a stream.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace crane {

inline constexpr std::uint64_t kSplitMixIncrement = 0x9e3779b97f4a7c15ull;

// SplitMix64 of z: z advanced by the golden-ratio increment, then mixed.
inline std::uint64_t SplitMix64(std::uint64_t z) {
  z += kSplitMixIncrement;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// [0, 1) from the word's top 53 bits (exact in a double).
inline double Unit53(std::uint64_t w) { return static_cast<double>(w >> 11) * 0x1.0p-53; }

// Standard normal draws from the SplitMix64 stream that starts at `seed`:
// Box-Muller on 53-bit uniforms, two draws per pair of words (the sensor
// models and the virtual laser tracker).
class NormalStream {
 public:
  explicit NormalStream(std::uint64_t seed) : state_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = Unit53(Next()) + 0x1.0p-53;  // (0, 1]: the log stays finite
    const double u2 = Unit53(Next());
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t Next() {  // the word at the state, then the state advanced
    const std::uint64_t w = SplitMix64(state_);
    state_ += kSplitMixIncrement;
    return w;
  }
  std::uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace crane
