// The stiffness-from-P-speed relation of the aggregate (issue 17): the
// number-mean grain diameter of the radius distributions against a direct
// quadrature of the same densities and against the mean of radii drawn by
// the packing's own sampler; k_n and v_p inverse to each other.
#include "dem/aggregate_stiffness.h"
#include "dem/radius_distribution.h"
#include "dem/random.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cocoa::dem;

namespace
{
  /// 2 <r> of n(r) ~ r^q on [a, b] by the midpoint rule (independent of the
  /// closed form).
  double
  quadrature_diameter(double a, double b, double q)
  {
    const int n = 200000;
    double    num = 0, den = 0;
    for (int i = 0; i < n; ++i)
      {
        const double r = a + (i + 0.5) * (b - a) / n, w = std::pow(r, q);
        num += r * w, den += w;
      }
    return 2 * num / den;
  }
} // namespace

TEST(AggregateStiffness, MeanDiameter)
{
  EXPECT_DOUBLE_EQ(mean_grain_diameter(3, 6, false, 0), 9.0);
  for (double q : {-3.5, -2.0, -1.0, 0.0, 1.5})
    EXPECT_NEAR(mean_grain_diameter(1, 2.5, true, q), quadrature_diameter(1, 2.5, q), 1e-9) << q;
  // The sampler the packing draws radii with has this mean (1e6 draws).
  Random rng(7);
  double sum = 0;
  const int n = 1000000;
  for (int i = 0; i < n; ++i)
    sum += draw_radius(1, 2.5, true, -3.5, rng);
  EXPECT_NEAR(2 * sum / n, mean_grain_diameter(1, 2.5, true, -3.5), 3e-3);
}

TEST(AggregateStiffness, SpeedAndStiffnessAreInverse)
{
  const double rho = 3443, d = 2.7, C = 0.7;
  for (double v : {30.0, 100.0, 4900.0})
    {
      const double k = stiffness_for_p_speed(v, rho, d, C);
      EXPECT_NEAR(p_speed_for_stiffness(k, rho, d, C), v, 1e-12 * v);
      // v_p ~ sqrt(k_n): four times the stiffness, twice the speed.
      EXPECT_NEAR(p_speed_for_stiffness(4 * k, rho, d, C), 2 * v, 1e-12 * v);
    }
}
