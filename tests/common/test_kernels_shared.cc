// The shared kernels of src/common used by the DEM and the dispersion: the
// SplitMix64 core against the published reference sequence and against the
// two generators it replaced (each stream keeps its exact sequence), and the
// one 3-vector's arithmetic.
#include "common/splitmix64.h"
#include "common/vec3.h"
#include "dem/random.h"
#include "dispersion/random_stream.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace
{
  /// The DEM's generator before it used the common core (state first).
  std::uint64_t
  old_dem_next(std::uint64_t &state)
  {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z               = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z               = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
} // namespace

TEST(SplitMix64, ReferenceSequence)
{
  // Vigna's splitmix64.c, seed 1234567 (the sequence other ports test).
  cocoa::SplitMix64   g(1234567);
  const std::uint64_t expected[] = {6457827717110365317ULL, 3203168211198807973ULL,
                                    9817491932198370423ULL, 4593380528125082431ULL,
                                    16408922859458223821ULL};
  for (const auto e : expected)
    EXPECT_EQ(g.next(), e);
}

TEST(SplitMix64, DemStreamKeepsItsSequence)
{
  for (const std::uint64_t seed : {0ULL, 7ULL, 42ULL * 0x2545F4914F6CDD1DULL + 1})
    {
      cocoa::dem::Random g(seed);
      std::uint64_t      state = seed;
      for (int i = 0; i < 1000; ++i)
        ASSERT_EQ(g.next(), old_dem_next(state)) << "seed " << seed << ", draw " << i;
    }
  cocoa::dem::Random g(3);
  std::uint64_t      state = 3;
  EXPECT_EQ(g.uniform(), double(old_dem_next(state) >> 11) * 0x1.0p-53);
}

TEST(SplitMix64, DispersionStreamIsKeyedBySeedAndParticle)
{
  // The keyed stream's draws: mix64(key + k), key = mix64(mix64(seed) ^
  // particle * constant), in (0, 1).
  const std::uint64_t seed = 11, particle = 123456;
  const std::uint64_t key = cocoa::mix64(cocoa::mix64(seed) ^ (particle * 0xd1b54a32d192ed03ULL));
  cocoa::dispersion::RandomStream s(seed, particle);
  for (std::uint64_t k = 0; k < 100; ++k)
    {
      const double u = s.uniform();
      EXPECT_EQ(u, (double(cocoa::mix64(key + k) >> 11) + 0.5) * 0x1.0p-53);
      EXPECT_GT(u, 0.0);
      EXPECT_LT(u, 1.0);
    }
  // Another particle, another stream.
  cocoa::dispersion::RandomStream a(seed, 1), b(seed, 2);
  EXPECT_NE(a.uniform(), b.uniform());
}

TEST(Vec3, ArithmeticIsComponentWise)
{
  using cocoa::Vec3;
  const Vec3 a{1, 2, 3}, b{-4, 0.5, 2};
  const Vec3 s = a + b, d = a - b, m = 2.0 * a, q = a / 4.0;
  EXPECT_EQ(s.x, -3);
  EXPECT_EQ(s.z, 5);
  EXPECT_EQ(d.y, 1.5);
  EXPECT_EQ(m.z, 6);
  EXPECT_EQ(q.x, 0.25);
  EXPECT_EQ(dot(a, b), -4 + 1 + 6);
  const Vec3 c = cross(a, b); // perpendicular to both
  EXPECT_EQ(dot(c, a), 0);
  EXPECT_EQ(dot(c, b), 0);
  EXPECT_DOUBLE_EQ(norm(Vec3{3, 4, 12}), 13);
  EXPECT_DOUBLE_EQ(norm(unit(b)), 1);
  EXPECT_EQ(max_abs(b), 4);
  EXPECT_NEAR(angle_between(Vec3{1, 0, 0}, Vec3{0, 1e-9, 0}), 1.5707963267948966, 1e-15);
  EXPECT_NEAR(angle_between(Vec3{1, 0, 0}, Vec3{1, 1e-9, 0}), 1e-9, 1e-24);
}
