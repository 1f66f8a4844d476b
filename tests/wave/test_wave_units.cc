// Pure functions of the wave stage: source time functions, receiver metrics,
// the tridiagonal eigenvalue, and the Lamb frequency equations used by the
// free-oscillation test, checked against published values.
#include "lamb.h"
#include "common/receiver_metrics.h"
#include "wave/source_time_function.h"
#include "wave/tridiagonal_eigenvalue.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cocoa::wave;

TEST(SourceTimeFunction, UnitImpulseAndRate)
{
  HalfSinePulse h(0.2);
  GaussianPulse g(0.3);
  HertzPulse    z(118461.5, 23.571, 1.4045, 1.797e7);
  for (const SourceTimeFunction *f : {static_cast<const SourceTimeFunction *>(&h),
                                      static_cast<const SourceTimeFunction *>(&g),
                                      static_cast<const SourceTimeFunction *>(&z)})
    {
      EXPECT_EQ(f->cumulative(-1.0), 0.0);
      EXPECT_EQ(f->cumulative(0.0), 0.0);
      EXPECT_EQ(f->cumulative(f->end_time()), 1.0) << f->name();
      // S' = s: centred differences inside the pulse.
      for (double a : {0.2, 0.5, 0.7})
        {
          const double t = a * f->end_time(), e = 1e-6 * f->end_time();
          EXPECT_NEAR((f->cumulative(t + e) - f->cumulative(t - e)) / (2 * e),
                      f->rate(t), 1e-5 * f->rate(t))
            << f->name() << " at " << t;
        }
    }
}

TEST(SourceTimeFunction, HertzDurationMatchesTheory)
{
  // Contact time of Hertz impact: 2.9432 delta_max / v (e.g. Johnson,
  // Contact Mechanics, 11.2), delta_max = (5 m v^2 / (4 k))^(2/5).
  for (double v : {0.1, 23.571, 300.0})
    {
      HertzPulse z(118461.5, v, 1.4045, 1.797e7);
      EXPECT_NEAR(z.end_time() / z.analytic_duration(), 1.0, 2e-4) << v;
      // The force history is symmetric in time for elastic Hertz contact.
      const double T = z.end_time();
      EXPECT_NEAR(z.rate(0.3 * T), z.rate(0.7 * T), 1e-3 * z.peak_rate());
    }
}

TEST(ReceiverMetrics, RiseAndArrival)
{
  std::vector<double> t, v;
  for (int i = 0; i <= 1000; ++i)
    {
      t.push_back(i * 1e-3);
      // Linear ramp from 0 at t = 0.2 s to 1e-2 m/s at t = 0.3 s.
      const double x = std::clamp((t.back() - 0.2) / 0.1, 0.0, 1.0);
      v.push_back(-1e-2 * x);
    }
  // |v| = 1e-4 at t = 0.201, 1e-3 at t = 0.210.
  EXPECT_NEAR(cocoa::rise_time(t, v, 1e-4, 1e-3), 0.009, 1e-9);
  std::vector<double> speed(v.size());
  for (size_t i = 0; i < v.size(); ++i)
    speed[i] = std::abs(v[i]);
  EXPECT_NEAR(cocoa::arrival_time(t, speed, 0.05), 0.205, 1e-9);
  EXPECT_TRUE(std::isnan(cocoa::rise_time(t, v, 1e-4, 1.0)));
  EXPECT_DOUBLE_EQ(cocoa::median({3, 1, 2, NAN}), 2.0);
}

TEST(Tridiagonal, LargestEigenvalue)
{
  // The n x n matrix tridiag(-1, 2, -1) has eigenvalues 2 - 2 cos(k pi/(n+1)).
  const unsigned      n = 50;
  std::vector<double> a(n, 2.0), b(n - 1, -1.0);
  EXPECT_NEAR(largest_eigenvalue_tridiagonal(a, b), 2 - 2 * std::cos(n * M_PI / (n + 1)),
              1e-12);
}

TEST(Lamb, PublishedFrequenciesOfAPoissonSphere)
{
  // Homogeneous Poisson solid (lambda = mu): omega R / v_s of the
  // fundamentals 0T2 = 2.5011 and 0S2 = 2.6399 (Lamb 1882; e.g. Lapwood &
  // Usami, Free Oscillations of the Earth, 1981). The radial mode solves
  // 1 - x cot x = x^2 v_p^2 / (4 v_s^2), x = omega R / v_p, whose first root
  // for v_p^2 = 3 v_s^2 is x = 2.56343 (checked by hand: x cot x = -3.9277).
  const lamb::Material m{1.0, std::sqrt(3.0), 1.0, 1.0};
  EXPECT_NEAR(lamb::toroidal_frequency(2, m), 2.5011, 2e-4);
  EXPECT_NEAR(lamb::spheroidal_frequency(2, m), 2.6399, 2e-4);
  const double x = lamb::spheroidal_frequency(0, m) / std::sqrt(3.0);
  EXPECT_NEAR(x, 2.56343, 2e-5);
  EXPECT_NEAR(1 - x / std::tan(x), 0.75 * x * x, 1e-9);
}
