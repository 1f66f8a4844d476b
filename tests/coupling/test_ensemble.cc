// DEM ensembles over packing seeds (doc/dem.md, "Ensembles"): the members'
// combination (each weighted 1/N), the seeds and folders of the members,
// and the spreads and their propagation, by hand.
#include "common/error.h"
#include "coupling/dem_ensemble.h"
#include "coupling/dem_members.h"
#include "coupling/ensemble_spread.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cocoa;
using namespace cocoa::coupling;

namespace
{
  const double rho = 2000;

  double
  sphere_mass(double r)
  {
    return rho * 4.0 / 3.0 * M_PI * r * r * r;
  }

  /// A member: launches of the given radii, straight up at the given
  /// speeds, from a bed of free mass @p free_mass.
  std::pair<DemLaunches, LaunchStatistics>
  member(const std::vector<double> &radius, const std::vector<double> &speed, double free_mass)
  {
    DemLaunches      l;
    LaunchStatistics s;
    l.path      = "member";
    l.footprint = 1e-4;
    s.density   = rho;
    s.free_mass = free_mass;
    for (std::size_t j = 0; j < radius.size(); ++j)
      {
        l.radius.push_back(radius[j]);
        l.time.push_back(0.01 * double(j));
        l.grain_id.push_back(double(j));
        l.position.push_back({{0, 0, 0.01}});
        l.velocity.push_back({{0, 0, speed[j]}});
        s.launched_mass += sphere_mass(radius[j]);
        s.fraction_above_escape += speed[j] > 0.1 ? sphere_mass(radius[j]) : 0.0;
      }
    s.fraction_above_escape /= s.launched_mass;
    s.fraction   = s.launched_mass / free_mass;
    s.n_launched = radius.size();
    s.n_grains   = 10;
    return {l, s};
  }
} // namespace

TEST(Ensemble, MemberSeedsAndFolders)
{
  EXPECT_EQ(member_seed(7, 0), 7);
  EXPECT_EQ(member_seed(7, 2), 9);
  EXPECT_EQ(member_folder("theta_030.0", 0), "theta_030.0");
  EXPECT_EQ(member_folder("theta_030.0", 2), "theta_030.0_member2");
}

TEST(Ensemble, OneMemberIsItself)
{
  const auto [l, s] = member({1e-3, 2e-3}, {0.05, 0.2}, 1e-4);
  const auto e      = combine_members({l}, {s}, 0.1, 0.3);
  EXPECT_TRUE(e.launch_scale.empty());
  EXPECT_EQ(e.statistics.fraction, s.fraction);
  EXPECT_EQ(e.weight_total, s.launched_mass);
  EXPECT_EQ(e.launches.size(), 2u);
}

TEST(Ensemble, MembersWeightedOneOverN)
{
  // Member 0 lofts one 2 mm grain at 0.05 m/s from a bed of 1e-3 kg,
  // member 1 two 1 mm grains at 0.2 m/s from 2e-3 kg.
  const auto [l0, s0] = member({2e-3}, {0.05}, 1e-3);
  const auto [l1, s1] = member({1e-3, 1e-3}, {0.2, 0.2}, 2e-3);
  const auto  e       = combine_members({l0, l1}, {s0, s1}, 0.1, 0.3);
  const auto &st      = e.statistics;
  EXPECT_DOUBLE_EQ(st.fraction, 0.5 * (s0.fraction + s1.fraction));
  EXPECT_DOUBLE_EQ(st.free_mass, 1.5e-3);
  EXPECT_EQ(st.n_launched, 3u);
  EXPECT_EQ(st.n_grains, 20u);
  ASSERT_EQ(e.launches.size(), 3u);
  ASSERT_EQ(e.launch_scale.size(), 3u);
  // Each member's launches carry f_k / N of the weight.
  EXPECT_DOUBLE_EQ(sphere_mass(2e-3) * e.launch_scale[0], 0.5 * s0.fraction);
  EXPECT_DOUBLE_EQ(2 * sphere_mass(1e-3) * e.launch_scale[1], 0.5 * s1.fraction);
  EXPECT_DOUBLE_EQ(e.weight_total, st.fraction);
  // Above 0.1 m/s: member 1's mass only, so f_1 / (f_0 + f_1).
  EXPECT_DOUBLE_EQ(st.fraction_above_escape, s1.fraction / (s0.fraction + s1.fraction));
  EXPECT_DOUBLE_EQ(st.fraction_above_system_escape, 0);
  // f_0 = m(2 mm) / 1e-3, f_1 = 2 m(1 mm) / 2e-3 = f_0 / 8: member 0 holds
  // 8/9 of the weight, so the median is its speed and the 90 % quantile
  // member 1's.
  EXPECT_DOUBLE_EQ(st.speed_p50, 0.05);
  EXPECT_DOUBLE_EQ(st.speed_p90, 0.2);
  EXPECT_THROW(combine_members({l0}, {s0, s1}, 0.1, 0.3), InputError);
}

TEST(Ensemble, SpreadAndPropagation)
{
  const Spread s = spread_of({1, 2, 3, 6});
  EXPECT_DOUBLE_EQ(s.mean, 3);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(14.0 / 3));
  EXPECT_EQ(s.min, 1);
  EXPECT_EQ(s.max, 6);
  EXPECT_EQ(spread_of({4}).std, 0);
  EXPECT_THROW(spread_of({}), InputError);
  // Twice the dust flux of a 0.5 mag brightening: 1 + 2 (10^0.2 - 1).
  EXPECT_NEAR(scaled_brightening(-0.5, 2), -2.5 * std::log10(1 + 2 * (std::pow(10, 0.2) - 1)),
              1e-14);
  EXPECT_NEAR(scaled_brightening(-0.5, 1), -0.5, 1e-14);
  EXPECT_EQ(scaled_brightening(-0.5, 0), 0);
  const auto v = scaled(2, {0.5, 1.5});
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(v[1], 3);
}
