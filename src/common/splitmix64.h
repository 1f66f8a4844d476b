// SplitMix64 (Steele, Lea & Flood 2014): the one generator core of cocoa's
// seeded randomness. The same seed gives the same numbers on every
// platform and standard library. Good enough for Monte Carlo sampling and
// packings, not cryptographic.
#pragma once

#include <cstdint>

namespace cocoa
{
  /// The golden-ratio increment of the SplitMix64 sequence.
  constexpr std::uint64_t splitmix64_increment = 0x9e3779b97f4a7c15ULL;

  /// The SplitMix64 output for state @p z: a bijective mixing of z plus
  /// the increment (the sequential stream's output of state z, and the
  /// counter-based streams' hash).
  inline std::uint64_t
  mix64(std::uint64_t z)
  {
    z += splitmix64_increment;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  /// The sequential SplitMix64 stream.
  class SplitMix64
  {
  public:
    explicit SplitMix64(std::uint64_t seed)
      : state(seed)
    {}
    std::uint64_t
    next()
    {
      const std::uint64_t out = mix64(state);
      state += splitmix64_increment;
      return out;
    }
    /// Uniform in [0, 1), 53 random bits.
    double
    uniform()
    {
      return static_cast<double>(next() >> 11) * 0x1.0p-53;
    }

  private:
    std::uint64_t state;
  };
} // namespace cocoa
