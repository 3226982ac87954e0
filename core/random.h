// The project's one source of reproducible random numbers: integer
// arithmetic fixed by its definition (unlike std::*_distribution, whose
// algorithms differ between standard libraries), so the same seed gives the
// same numbers on every platform. Sweeps draw from it by counter, the
// sensor models as a stream.
#pragma once

#include <cstdint>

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

}  // namespace crane
