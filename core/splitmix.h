// SplitMix64's output function: scrambles a 64-bit value so that neighbouring inputs give unrelated outputs. Every
// seed derived from another (a trial's, a stream's, a (trial, rate) pair's) goes through it, so that one seed gives
// the same numbers on every platform.
#pragma once

#include <cstdint>

namespace reckon {

/// The SplitMix64 finalizer of z.
inline std::uint64_t SplitMix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// One seed from two values: SplitMix64(a + φ·(b + 1)), φ the 64-bit golden ratio increment.
inline std::uint64_t MixSeeds(std::uint64_t a, std::uint64_t b) { return SplitMix64(a + 0x9e3779b97f4a7c15ULL * (b + 1)); }

}  // namespace reckon
