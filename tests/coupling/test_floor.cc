// wave -> dem: the floor table of a synthetic wave history, and the local
// gravity.
#include "common/constants.h"
#include "common/error.h"
#include "common/parameters.h"
#include "common/system.h"
#include "coupling/crater_zone.h"
#include "coupling/floor_pulse.h"
#include "coupling/local_gravity.h"

#include <gtest/gtest.h>

#include "../common/default_system.h"

#include <cmath>

using namespace cocoa;
using namespace cocoa::coupling;

namespace
{
  /// A smooth velocity pulse v = V sin^2(pi (t - t0) / T) on [t0, t0 + T]
  /// (peak acceleration pi V / T).
  double
  pulse(double t, double V, double t0, double T)
  {
    return (t > t0 && t < t0 + T) ? V * std::pow(std::sin(M_PI * (t - t0) / T), 2) : 0.0;
  }

  std::vector<double>
  times(double dt, double end)
  {
    std::vector<double> t;
    for (int k = 0; k * dt <= end + 1e-12; ++k)
      t.push_back(k * dt);
    return t;
  }
} // namespace

TEST(Median, OddAndEvenCounts)
{
  EXPECT_EQ(pointwise_median({{1, 5}, {3, -1}, {2, 0}}), (std::vector<double>{2, 0}));
  EXPECT_EQ(pointwise_median({{1}, {4}, {2}, {10}}), (std::vector<double>{3}));
  EXPECT_THROW(pointwise_median({{1, 2}, {1}}), InputError);
}

TEST(FloorTable, SmoothPulseFromSyntheticReceivers)
{
  // Eight "receivers" of one ring: the pulse with amplitudes spread about
  // V = 0.5 m/s (median 0.5) sampled every 3.5 ms, as the wave stage does.
  const double V = 0.5, t0 = 0.8, T = 0.2, dt = 3.5e-3;
  const auto   t = times(dt, 2.0);
  std::vector<std::vector<double>> rec;
  for (double f : {0.8, 0.9, 0.95, 0.98, 1.02, 1.05, 1.1, 1.3})
    {
      std::vector<double> v;
      for (double x : t)
        v.push_back(pulse(x, f * V, t0, T));
      rec.push_back(v);
    }
  const auto v = pointwise_median(rec);
  for (std::size_t k = 0; k < t.size(); ++k)
    ASSERT_NEAR(v[k], pulse(t[k], V, t0, T), 1e-12);

  PulseWindowSettings s; // quiet: |v| < 0.05 m/s for 0.1 s; tapers of 0.02 s
  const PulseWindow   w = find_main_pulse(t, v, s);
  EXPECT_NEAR(w.t_peak, t0 + T / 2, dt);
  EXPECT_FALSE(w.truncated);
  // The window starts where |v| drops below 10 % of the peak before the pulse
  // (t0 + T asin(sqrt(0.1))/pi), minus the taper, and ends symmetrically.
  const double edge = T * std::asin(std::sqrt(0.1)) / M_PI;
  EXPECT_NEAR(w.t_start, t0 + edge - s.taper, dt);
  EXPECT_NEAR(w.t_end, t0 + T - edge + s.taper, dt);

  const FloorTableRows r = make_floor_table(t, v, w, s, 1e-4, 1e-3);
  EXPECT_EQ(r.time.front(), 0);
  EXPECT_EQ(r.velocity.front(), 0);
  EXPECT_NEAR(r.time[1], 1e-3, 1e-15);
  EXPECT_NEAR(r.velocity[1], 0, 1e-12); // tapered to rest
  EXPECT_NEAR(r.velocity.back(), 0, 1e-12);
  for (std::size_t k = 1; k < r.time.size(); ++k)
    ASSERT_GT(r.time[k], r.time[k - 1]);
  // The table is the tapered pulse w v (cubic interpolation of the 3.5 ms
  // samples) and its displacement the integral of w v, computed here by
  // Simpson's rule on the analytic pulse with the documented sin^2 tapers.
  auto wv = [&](double x) {
    double f = 1;
    if (x < w.t_start + s.taper)
      f *= std::pow(std::sin(0.5 * M_PI * std::max(0.0, x - w.t_start) / s.taper), 2);
    if (x > w.t_end - s.taper)
      f *= std::pow(std::sin(0.5 * M_PI * std::max(0.0, w.t_end - x) / s.taper), 2);
    return f * pulse(x, V, t0, T);
  };
  double max_dv = 0, max_du = 0, max_da = 0, u = 0, x_prev = w.t_start;
  for (std::size_t k = 1; k < r.time.size(); ++k)
    {
      const double x = r.time[k] - 1e-3 + w.t_start;
      const int    m = 20;
      for (int i = 0; i < m; ++i)
        {
          const double a = x_prev + (x - x_prev) * i / m, b = x_prev + (x - x_prev) * (i + 1) / m;
          u += (b - a) / 6 * (wv(a) + 4 * wv(0.5 * (a + b)) + wv(b));
        }
      x_prev = x;
      max_dv = std::max(max_dv, std::abs(r.velocity[k] - wv(x)));
      max_du = std::max(max_du, std::abs(r.displacement[k] - u));
      // away from the tapers and the pulse's kinks: the pulse's acceleration
      if (x > t0 + 0.05 && x < t0 + T - 0.05 && k + 1 < r.time.size())
        max_da = std::max(max_da, std::abs(r.acceleration[k] - M_PI * V / T * std::sin(2 * M_PI * (x - t0) / T)));
    }
  EXPECT_LT(max_dv, 2e-3 * V);
  EXPECT_LT(max_du, 1e-4 * V * T);
  EXPECT_LT(max_da, 0.01 * M_PI * V / T);
  EXPECT_NEAR(r.peak_velocity(), V, 2e-3 * V);
  // A taper adds at most quiet fraction x V x pi / (2 taper) to the
  // acceleration of the quiet stretch it lies in.
  const double taper_bound = s.quiet_fraction * V * M_PI / (2 * s.taper);
  EXPECT_GE(r.peak_outward_acceleration(), 0.99 * M_PI * V / T);
  EXPECT_LE(r.peak_outward_acceleration(), M_PI * V / T + taper_bound);
  EXPECT_LE(r.peak_inward_acceleration(), M_PI * V / T + taper_bound);
  EXPECT_GT(r.lowest_displacement(), -1e-4 * V * T); // the interpolation's undershoot only
  // The CSV is the DEM's table format.
  EXPECT_EQ(r.csv().substr(0, 35), "time_s,displacement_m,velocity_m_s\n");
}

TEST(FloorTable, QuietStretchesDelimitTheMainPulse)
{
  const double dt = 2e-3;
  const auto   t  = times(dt, 3.0);
  // A weak precursor (0.2 of the peak) far before the main pulse is left
  // out; the same precursor 0.05 s before it (a shorter gap than the quiet
  // duration) is part of the pulse.
  for (double gap : {0.5, 0.05})
    {
      std::vector<double> v;
      for (double x : t)
        v.push_back(pulse(x, 0.2, 1.0 - gap - 0.1, 0.1) + pulse(x, -1.0, 1.0, 0.2));
      const PulseWindow w = find_main_pulse(t, v, PulseWindowSettings());
      EXPECT_NEAR(w.v_peak, -1.0, 1e-3);
      if (gap > 0.1)
        EXPECT_GT(w.t_start, 1.0 - PulseWindowSettings().taper - 0.01);
      else
        EXPECT_LT(w.t_start, 1.0 - gap - 0.1 + 0.01);
    }
  // A pulse cut by the end of the record is flagged; by default its table
  // ends at the floor's last velocity (held by the DEM), not tapered to rest.
  std::vector<double> v;
  for (double x : t)
    v.push_back(pulse(x, 1.0, 2.9, 0.2));
  const PulseWindow wt = find_main_pulse(t, v, PulseWindowSettings());
  EXPECT_TRUE(wt.truncated);
  EXPECT_FALSE(wt.taper_end);
  EXPECT_EQ(wt.t_end, t.back());
  const FloorTableRows held = make_floor_table(t, v, wt, PulseWindowSettings(), 1e-4, 1e-3);
  EXPECT_NEAR(held.velocity.back(), v.back(), 1e-12);
  EXPECT_GT(held.velocity.back(), 0.5); // the pulse is still near its peak
  // Tapered on request: it ends at rest, with the deceleration the taper
  // imposes (about v_end pi / (2 taper)), far above the pulse's own.
  PulseWindowSettings tapered;
  tapered.taper_truncated_end = true;
  const PulseWindow    wtt  = find_main_pulse(t, v, tapered);
  const FloorTableRows rest = make_floor_table(t, v, wtt, tapered, 1e-4, 1e-3);
  EXPECT_TRUE(wtt.taper_end);
  EXPECT_NEAR(rest.velocity.back(), 0, 1e-12);
  EXPECT_GT(rest.peak_inward_acceleration(), 0.5 * v.back() * M_PI / (2 * tapered.taper));
  EXPECT_GT(rest.peak_inward_acceleration(), 3 * held.peak_inward_acceleration());
  // A pulse at the very start (theta = 0: the impact point) starts there.
  std::vector<double> v0;
  for (double x : t)
    v0.push_back(pulse(x, 1.0, 0.0, 0.2));
  const PulseWindow w0 = find_main_pulse(t, v0, PulseWindowSettings());
  EXPECT_EQ(w0.t_start, 0);
  EXPECT_FALSE(w0.taper_start);
  EXPECT_THROW(find_main_pulse(t, std::vector<double>(t.size(), 0.0), PulseWindowSettings()),
               InputError);
}

using cocoa::testing::default_system;

TEST(LocalGravity, SelfGravityTideAndRotation)
{
  const System s  = default_system();
  const double R  = s.dimorphos_radius;
  const double g0 = constants::G * s.dimorphos_mass / (R * R);
  const double a  = s.mutual_semi_major_axis;
  const double t  = constants::G * s.didymos_mass / (a * a * a); // tidal scale
  const double n2 = constants::G * (s.didymos_mass + s.dimorphos_mass) / (a * a * a);
  // Hill's approximation: towards and away from Didymos the normal gravity
  // is lowered by (2 t + n^2) R, along the orbital velocity by (n^2 - t) R
  // (nearly zero), at the poles raised by t R. Exact to O(R/a) of the tide.
  // Along the line to Didymos the next order (1.5 R/a of the tide) is odd:
  // it cancels in the mean of the near and the far side.
  const double near_side = normal_gravity(s, {{0, R, 0}}), far_side = normal_gravity(s, {{0, -R, 0}});
  EXPECT_NEAR(0.5 * (near_side + far_side), g0 - (2 * t + n2) * R, 0.01 * (2 * t + n2) * R);
  EXPECT_NEAR(far_side - near_side, 2 * 3 * t * R * R / a, 0.1 * 6 * t * R * R / a);
  EXPECT_NEAR(normal_gravity(s, {{R, 0, 0}}), g0 - (n2 - t) * R, 0.02 * t * R);
  EXPECT_NEAR(normal_gravity(s, {{0, 0, R}}), g0 + t * R, 0.02 * t * R);
  // The whole band 0-180 deg averages to g0 minus the mean of the tide
  // and centrifugal terms over the sphere ((2/3) n^2 R from the rotation;
  // the tide averages to zero).
  const BandGravity b = band_gravity(s, 0, 180);
  EXPECT_NEAR(b.mean, g0 - 2.0 / 3.0 * n2 * R, 0.02 * n2 * R);
  EXPECT_LT(b.min, b.mean);
  EXPECT_GT(b.max, b.mean);
  // Ring points lie on the sphere at the requested angle from the impact.
  const auto n = s.impact_direction();
  for (double th : {0.0, 0.3, 1.5, 3.0})
    {
      const Point  p = ring_point(s, R, th, 1.0);
      const double c = (p[0] * n[0] + p[1] * n[1] + p[2] * n[2]) / R;
      EXPECT_NEAR(std::hypot(p[0], p[1], p[2]), R, 1e-9);
      EXPECT_NEAR(std::acos(std::min(1.0, c)), th, 1e-7);
    }
}

TEST(CraterZone, AreaFractionOfBands)
{
  const double R = 84, r = 15, a = r / R; // the nominal: a = 10.2 deg
  const double d = M_PI / 180;
  // Wholly inside, wholly outside, and straddling (spherical-band areas).
  EXPECT_DOUBLE_EQ(crater_area_fraction(0, 2.5, r, R), 1.0);
  EXPECT_DOUBLE_EQ(crater_area_fraction(2.5, 7.5, r, R), 1.0);
  EXPECT_DOUBLE_EQ(crater_area_fraction(12.5, 17.5, r, R), 0.0);
  EXPECT_NEAR(crater_area_fraction(7.5, 12.5, r, R),
              (std::cos(7.5 * d) - std::cos(a)) / (std::cos(7.5 * d) - std::cos(12.5 * d)), 1e-14);
  // The fractions of a partition weight the bands' areas to the cap's area.
  double cap = 0;
  for (double lo = 0; lo < 180; lo += 5)
    cap += crater_area_fraction(lo, lo + 5, r, R) * (std::cos(lo * d) - std::cos((lo + 5) * d));
  EXPECT_NEAR(cap, 1 - std::cos(a), 1e-14);
  EXPECT_DOUBLE_EQ(crater_area_fraction(0, 180, 0, R), 0.0);
  // The impacted hemisphere's share of a band symmetric about the equator.
  EXPECT_NEAR(cap_area_fraction(85, 95, 90), 0.5, 1e-14);
  EXPECT_DOUBLE_EQ(cap_area_fraction(0, 180, 180), 1.0);
  EXPECT_THROW(crater_area_fraction(10, 5, r, R), InputError);
}
