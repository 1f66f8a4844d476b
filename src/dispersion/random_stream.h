// Counter-based random numbers on the common SplitMix64 core
// (common/splitmix64.h): the draws of particle i depend only on the seed and
// i, so a population is the same for any number of ranks or threads and for
// any order of generation.
#pragma once

#include "common/splitmix64.h"

#include <cstdint>

namespace cocoa::dispersion
{
  using cocoa::mix64;

  /// The sequence of uniform numbers of one particle.
  class RandomStream
  {
  public:
    RandomStream(std::uint64_t seed, std::uint64_t particle)
      : key(mix64(mix64(seed) ^ (particle * 0xd1b54a32d192ed03ULL)))
    {}

    /// A uniform number in the open interval (0, 1), 53 random bits.
    double
    uniform()
    {
      const std::uint64_t bits = mix64(key + counter++);
      return (double(bits >> 11) + 0.5) * 0x1.0p-53;
    }

  private:
    std::uint64_t key;
    std::uint64_t counter = 0;
  };
} // namespace cocoa::dispersion
