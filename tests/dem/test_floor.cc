// Verification 3 (issue 5): a single grain on the floor leaves it when the
// floor's deceleration exceeds g, with the floor's speed at that moment.
#include "dem/floor_table.h"
#include "dem_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <string>

using namespace cocoa::dem;

using test_util::lift_off;
using test_util::LiftOff;

TEST(Floor, LiftOffWhenDecelerationExceedsGravity)
{
  const double g = 1.0, A = 1e-3, t0 = 5e-3;
  for (double ratio : {2.0, 4.0, 10.0}) // peak deceleration / g
    {
      const double P = std::sqrt(A * M_PI * M_PI / (2 * ratio * g));
      const double s = P / M_PI * std::acos(-1 / ratio); // h'' = -g here
      const Sin2Pulse pulse(A, P, t0, false);
      const LiftOff   l = lift_off(A, P, g, t0);
      ASSERT_GT(l.time, 0) << "the grain never left the floor";
      EXPECT_NEAR((l.time - t0) / P, s / P, 2e-3) << "ratio " << ratio;
      EXPECT_NEAR(l.speed / pulse.velocity(t0 + s), 1.0, 2e-3) << "ratio " << ratio;
    }
}

TEST(Floor, StaysWhenDecelerationBelowGravity)
{
  const double g = 1.0, A = 1e-3, t0 = 5e-3;
  const double P = std::sqrt(A * M_PI * M_PI / (2 * 0.8 * g)); // peak 0.8 g
  EXPECT_LT(lift_off(A, P, g, t0).time, 0);
}

namespace
{
  /// A table that raises the floor's speed from rest to V by a sin^2 ramp of
  /// duration T from t0 (peak acceleration pi V / (2 T)) and ends there,
  /// moving: a pulse cut by the end of the wave record.
  std::string
  ramp_table(double V, double T, double t0)
  {
    const std::string path = ::testing::TempDir() + "/cocoa_floor_ramp.csv";
    std::ofstream     out(path);
    out << "time_s,displacement_m,velocity_m_s\n";
    const int n = 2000;
    double    h = 0, v_prev = 0;
    for (int k = 0; k <= n; ++k)
      {
        const double t = T * k / n, v = V * std::pow(std::sin(0.5 * M_PI * t / T), 2);
        if (k > 0)
          h += 0.5 * (T / n) * (v + v_prev);
        out << std::setprecision(17) << t0 + t << ',' << h << ',' << v << '\n';
        v_prev = v;
      }
    return path;
  }
} // namespace

TEST(Floor, TableEndingInMotionMovesOnUniformly)
{
  // The floor keeps the last row's velocity: a grain riding on it is not
  // launched by the table's end (the earlier reading, floor stopped at the
  // last row, threw it off at V), and moves on with the floor.
  const double g = 1.0, V = 1e-3, T = 0.01, t0 = 5e-3; // peak acceleration 0.157 g
  const std::string path = ramp_table(V, T, t0);
  auto floor = std::make_shared<FloorTable>(path);
  EXPECT_NEAR(floor->velocity(t0 + 3 * T), V, 1e-15);
  EXPECT_NEAR(floor->displacement(t0 + 3 * T) - floor->displacement(t0 + T), 2 * T * V, 1e-12);
  EXPECT_NEAR(floor->end_time(), t0 + T, 1e-15);

  auto s    = test_util::isolated(2e-7);
  s.gravity = {0, 0, -g};
  s.contact.wall_damping = 1e-6;
  const double r = 3e-4;
  Particles    p;
  p.add({0.05, 0.05, r}, r, 3000);
  Simulation sim(p, s, floor);
  bool       touched = false, left = false;
  sim.advance(static_cast<unsigned long>((t0 + 4 * T) / s.dt), [&](Simulation &sim) {
    const auto &gr = sim.grains();
    if (gr.contacts[0] > 0)
      touched = true;
    else if (touched && sim.time() > t0)
      left = true;
  });
  ASSERT_TRUE(touched);
  EXPECT_FALSE(left) << "the grain left a floor that never decelerated";
  EXPECT_NEAR(sim.grains().v[0].z / V, 1.0, 0.02);
}
