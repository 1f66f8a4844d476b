// dem -> surface -> dispersion: launch statistics and mass scaling by hand,
// and the checks of the exchange files.
#include "common/constants.h"
#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/parameters.h"
#include "common/system.h"
#include "coupling/dem_launches.h"
#include "coupling/ejecta_builder.h"
#include "coupling/ejecta_cohesion.h"
#include "coupling/ejecta_crater.h"
#include "coupling/floor_stage.h"
#include "coupling/surface_history.h"

#include <gtest/gtest.h>

#include "../common/default_system.h"
#include "../common/input_error.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>

using namespace cocoa;
using namespace cocoa::coupling;
using cocoa::testing::input_error_of;

namespace
{
  using cocoa::testing::default_system;

  double
  sphere_mass(double rho, double r)
  {
    return rho * 4.0 / 3.0 * M_PI * r * r * r;
  }

  std::string
  tmp(const std::string &name)
  {
    const auto d = std::filesystem::temp_directory_path() / "cocoa_test_coupling";
    std::filesystem::create_directories(d);
    return (d / name).string();
  }

  /// tmp("floor_bins.csv"): its header, then @p rows.
  void
  write_floor_bins(const std::string &rows)
  {
    std::ofstream(tmp("floor_bins.csv"))
      << "theta_deg,theta_low_deg,theta_high_deg,area_m2,gravity_m_s2,window_start_s,window_end_s,"
         "delay_s,peak_velocity_m_s,peak_outward_acceleration_m_s2,peak_inward_acceleration_m_s2,"
         "lowest_displacement_m,final_displacement_m,truncated,run_dem,crater_fraction,"
         "final_velocity_m_s\n"
      << rows;
  }

  /// A box of 4 grains (radii 1, 2, 2, 3 mm, density 2000): grain 0 glued,
  /// grains 1 and 3 launched (3 straight up at 0.3 m/s, 1 at 45 degrees at
  /// 0.05 m/s), grain 2 left on the bed.
  void
  write_box(const std::string &launches, const std::string &final_state, double n_launched_attr = 2)
  {
    const double rho = 2000;
    const std::vector<double> r = {1e-3, 2e-3, 2e-3, 3e-3};
    double bed = 0;
    for (double x : r)
      bed += sphere_mass(rho, x);
    {
      H5Writer h(launches);
      h.write("radius_m", {2e-3, 3e-3}, "m");
      h.write("launch_time_s", {0.01, 0.02}, "s");
      h.write("position_m", {0, 0, 0.01, 0, 0, 0.01}, {2, 3}, "m");
      const double c = 0.05 / std::sqrt(2.0);
      h.write("velocity_m_s", {c, 0, c, 0, 0, 0.3}, {2, 3}, "m/s");
      h.write("grain_id", {1, 3}, "-");
      h.attribute("n_grains", 4.0);
      h.attribute("n_launched", n_launched_attr);
      h.attribute("bed_mass_kg", bed);
      h.attribute("footprint_m2", 1e-4);
      h.close();
    }
    {
      H5Writer h(final_state);
      h.write("radius_m", r, "m");
      h.write("state", {1, 2, 0, 2}, "-");
      h.write("velocity_m_s", {0, 0, 0, 0, 0, 0.04, 0, 0, 0.2, 0, 0, 0.3}, {4, 3}, "m/s");
      h.write("position_m", std::vector<double>(12, 0.0), {4, 3}, "m");
      h.close();
    }
  }
} // namespace

TEST(LaunchStatistics, FractionsByMassByHand)
{
  write_box(tmp("launches.h5"), tmp("final_state.h5"));
  const DemLaunches l = DemLaunches::read(tmp("launches.h5"));
  const DemBed      b = DemBed::read(tmp("final_state.h5"));
  const double v_esc = 0.0876, v_sys = 0.2426;
  const LaunchStatistics s = launch_statistics(l, b, v_esc, v_sys, 0.01, 0);
  const double m1 = sphere_mass(2000, 2e-3), m2 = m1, m3 = sphere_mass(2000, 3e-3);
  EXPECT_NEAR(s.density, 2000, 1e-9);
  EXPECT_EQ(s.n_glued, 1u);
  EXPECT_EQ(s.n_launched, 2u);
  EXPECT_NEAR(s.free_mass, m1 + m2 + m3, 1e-15);
  EXPECT_NEAR(s.fraction, (m1 + m3) / (m1 + m2 + m3), 1e-12);
  // only grain 3 (0.3 m/s) beats both escape speeds
  EXPECT_NEAR(s.fraction_above_escape, m3 / (m1 + m3), 1e-12);
  EXPECT_NEAR(s.fraction_above_system_escape, m3 / (m1 + m3), 1e-12);
  // mass-weighted median: grain 3 carries 77 % of the launched mass
  EXPECT_NEAR(s.speed_p50, 0.3, 1e-12);
  EXPECT_NEAR(s.speed_p10, 0.05, 1e-12);
  EXPECT_NEAR(s.elevation_p10, 45, 1e-9);
  // grain 2 rises at 0.2 m/s at the end without being counted
  EXPECT_NEAR(s.unrecorded_rising_fraction, m2 / (m1 + m2 + m3), 1e-12);
  // ... but not on a floor that still rises at 0.2 m/s (a held pulse): it
  // rides with it
  EXPECT_EQ(launch_statistics(l, b, v_esc, v_sys, 0.01, 0.2).unrecorded_rising_fraction, 0.0);
}

TEST(Ejecta, MassScalingGeometryAndSizes)
{
  write_box(tmp("launches.h5"), tmp("final_state.h5"));
  const DemLaunches l   = DemLaunches::read(tmp("launches.h5"));
  const System      sys = default_system();
  // The band 30-40 deg: regolith 0.1 m x 3000 kg/m^3 x (1 - 0.5) per m^2.
  RegolithLayer layer;
  const double  R    = sys.dimorphos_radius;
  const double  area = 2 * M_PI * R * R * (std::cos(30 * M_PI / 180) - std::cos(40 * M_PI / 180));
  EXPECT_NEAR(layer.mass_per_area(), 150, 1e-12);
  const double M = 0.4 * area * layer.mass_per_area(); // a lofted fraction of 0.4
  EjectaSettings s;
  s.n_particles      = 2000;
  s.min_per_bin      = 10;
  s.surface_rotation = false;
  const Ejecta e = build_ejecta({{30, 40, M, 5.0, 2000, &l}, {40, 50, 0.0, 0, 2000, &l}}, sys, s);
  ASSERT_EQ(e.size(), 2000u); // all of them in the one bin that lofts
  EXPECT_NEAR(std::accumulate(e.mass.begin(), e.mass.end(), 0.0), M, 1e-9 * M);
  const auto n = sys.impact_direction();
  double     small = 0, launched_3 = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    {
      const auto & p = e.position[i];
      const double r = std::hypot(p[0], p[1], p[2]);
      ASSERT_NEAR(r, R, 1e-9);
      const double th = std::acos((p[0] * n[0] + p[1] * n[1] + p[2] * n[2]) / r) * 180 / M_PI;
      ASSERT_GE(th, 30 - 1e-9);
      ASSERT_LE(th, 40 + 1e-9);
      // the DEM's speed and its vertical component are kept
      const auto & v  = e.velocity[i];
      const double sp = std::hypot(v[0], v[1], v[2]);
      const double vn = (v[0] * p[0] + v[1] * p[1] + v[2] * p[2]) / r;
      const bool   is3 = std::abs(sp - 0.3) < 1e-12;
      ASSERT_TRUE(is3 || std::abs(sp - 0.05) < 1e-12);
      ASSERT_NEAR(vn, is3 ? 0.3 : 0.05 / std::sqrt(2.0), 1e-12);
      ASSERT_NEAR(e.launch_time[i], 5.0 + (is3 ? 0.02 : 0.01), 1e-12);
      ASSERT_GE(e.radius[i], s.law.s_min * (1 - 1e-12));
      ASSERT_LE(e.radius[i], s.law.s_max * (1 + 1e-12));
      if (e.radius[i] < 1e-4)
        small += e.mass[i];
      if (is3)
        launched_3 += e.mass[i];
    }
  // Sizes: dN/ds ~ s^-3.5 on 1 um - 1 cm puts (1e-4^0.5 - 1e-6^0.5)/(1e-2^0.5 - 1e-6^0.5)
  // = 9.1 % of the mass below 100 um; launches: grain 3's share of the
  // DEM's launched mass, 27/35. Both to the stratified sampling's noise.
  const double f_small = (std::sqrt(1e-4) - std::sqrt(1e-6)) / (std::sqrt(1e-2) - std::sqrt(1e-6));
  EXPECT_NEAR(small / M, f_small, 0.01);
  EXPECT_NEAR(launched_3 / M, 27.0 / 35.0, 0.03);
  // The same inputs give the same particles.
  const Ejecta e2 = build_ejecta({{30, 40, M, 5.0, 2000, &l}}, sys, s);
  EXPECT_EQ(e.mass, e2.mass);
  // With the surface's rotation the speed changes by at most omega R.
  s.surface_rotation = true;
  const Ejecta e3    = build_ejecta({{30, 40, M, 5.0, 2000, &l}}, sys, s);
  const double wR    = 2 * M_PI / sys.mutual_period() * R;
  for (std::size_t i = 0; i < e3.size(); ++i)
    {
      const auto &v = e3.velocity[i], &w = e.velocity[i];
      ASSERT_LE(std::hypot(v[0] - w[0], v[1] - w[1], v[2] - w[2]), wR * (1 + 1e-12));
    }
}

TEST(ExchangeFiles, InconsistentOrTruncatedFilesAreNamed)
{
  // launches.h5 whose n_launched disagrees with its rows
  write_box(tmp("bad_launches.h5"), tmp("final_state.h5"), 3);
  {
    const std::string m = input_error_of([&] { DemLaunches::read(tmp("bad_launches.h5")); });
    EXPECT_NE(m.find("bad_launches.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("n_launched"), std::string::npos) << m;
  }
  // a truncated file
  {
    std::ifstream in(tmp("launches.h5"), std::ios::binary);
    std::string   bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(tmp("truncated.h5"), std::ios::binary);
    out << bytes.substr(0, bytes.size() / 3);
  }
  {
    const std::string m = input_error_of([&] { DemLaunches::read(tmp("truncated.h5")); });
    EXPECT_NE(m.find("truncated.h5"), std::string::npos) << m;
  }
  // final_state.h5 of another box than launches.h5
  {
    H5Writer h(tmp("other_state.h5"));
    h.write("radius_m", {1e-3, 1e-3, 1e-3}, "m");
    h.write("state", {0, 0, 0}, "-");
    h.write("velocity_m_s", std::vector<double>(9, 0.0), {3, 3}, "m/s");
    h.close();
  }
  {
    const std::string m = input_error_of([&] {
      launch_statistics(DemLaunches::read(tmp("launches.h5")), DemBed::read(tmp("other_state.h5")),
                        1, 1, 0, 0);
    });
    EXPECT_NE(m.find("other_state.h5"), std::string::npos) << m;
  }
  // surface_history.h5 with a history of the wrong shape
  {
    H5Writer h(tmp("surface_history.h5"));
    h.write("time", {0, 0.1, 0.2, 0.3}, "s");
    h.write("receivers/theta_deg", {0, 90}, "deg");
    h.write("receivers/azimuth_deg", {0, 0}, "deg");
    h.write("receivers/depth", {0, 0}, "m");
    h.write("radial/velocity", std::vector<double>(8, 0.0), {4, 2}, "m/s");
    h.write("radial/displacement", std::vector<double>(6, 0.0), {3, 2}, "m");
    h.close();
  }
  {
    const std::string m = input_error_of([&] { SurfaceHistory::read(tmp("surface_history.h5")); });
    EXPECT_NE(m.find("surface_history.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("radial/displacement"), std::string::npos) << m;
    EXPECT_NE(m.find("3 x 2"), std::string::npos) << m;
  }
  // floor_bins.csv with bins out of order
  write_floor_bins("10,5,15,100,4e-5,0.1,0.5,1e-3,0.1,1,1,0,0,0,1,0,0\n"
                   "5,0,10,100,4e-5,0.1,0.5,1e-3,0.1,1,1,0,0,0,1,0,0\n");
  {
    const std::string m = input_error_of([&] { read_floor_bins(tmp("floor_bins.csv")); });
    EXPECT_NE(m.find("floor_bins.csv', data row 2"), std::string::npos) << m;
  }
  // ... and with a crater fraction outside [0, 1]
  write_floor_bins("5,0,10,100,4e-5,0.1,0.5,1e-3,0.1,1,1,0,0,0,1,0.5,0\n"
                   "10,5,15,100,4e-5,0.1,0.5,1e-3,0.1,1,1,0,0,0,1,1.5,0\n");
  {
    const std::string m = input_error_of([&] { read_floor_bins(tmp("floor_bins.csv")); });
    EXPECT_NE(m.find("data row 2: crater_fraction"), std::string::npos) << m;
  }
}

TEST(Cohesion, VanDerWaalsForceAndTheRadiusItHolds)
{
  // F_c = A S^2 s / (48 Omega^2): 4.3e-20 J, S = 1, 1.5e-10 m, 1 um -> 3.981e-8 N,
  // about 3e6 times the weight of the grain under 1 m/s^2.
  Cohesion c;
  c.cleanliness = 1;
  EXPECT_NEAR(c.force(1e-6), 4.3e-20 * 1e-6 / (48 * 2.25e-20), 1e-20);
  // At s_c the grain's inertia under the net pull equals the cohesion; larger
  // grains leave, smaller ones stay.
  const double rho = 3000, a = 30;
  const double s_c = c.smallest_lofted_radius(rho, a);
  auto inertia = [&](double s) { return 4.0 / 3.0 * M_PI * rho * s * s * s * a; };
  EXPECT_NEAR(inertia(s_c) / c.force(s_c), 1, 1e-12);
  EXPECT_LT(inertia(0.9 * s_c), c.force(0.9 * s_c));
  EXPECT_GT(inertia(1.1 * s_c), c.force(1.1 * s_c));
  EXPECT_NEAR(s_c, 3.2498e-4, 1e-8); // 0.32 mm for clean grains shaken at 30 m/s^2
  // S^2: a cleanliness of 0.1 lowers s_c tenfold; a stronger pull lowers it as 1/sqrt(a)
  Cohesion dirty;
  dirty.cleanliness = 0.1;
  EXPECT_NEAR(dirty.smallest_lofted_radius(rho, a), s_c / 10, 1e-12);
  EXPECT_NEAR(c.smallest_lofted_radius(rho, 4 * a), s_c / 2, 1e-12);
  // no net pull: nothing leaves; no cohesion: everything may
  EXPECT_TRUE(std::isinf(c.smallest_lofted_radius(rho, 0)));
  c.enabled = false;
  EXPECT_EQ(c.smallest_lofted_radius(rho, a), 0);
}

TEST(Cohesion, HeldGrainsAreNotLofted)
{
  write_box(tmp("launches.h5"), tmp("final_state.h5"));
  const DemLaunches l   = DemLaunches::read(tmp("launches.h5"));
  const System      sys = default_system();
  EjectaSettings    s;
  s.n_particles = 1000;
  BinEjecta b{30, 40, 1e5, 0, 2000, &l};
  b.min_radius   = 2e-4; // cohesion holds grains below 0.2 mm
  const Ejecta e = build_ejecta({b}, sys, s);
  double       total = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    {
      ASSERT_GE(e.radius[i], 2e-4 * (1 - 1e-12));
      total += e.mass[i];
    }
  EXPECT_NEAR(total, 1e5, 1e-6);
  // the stage's lofted mass is the DEM's times the mass of the sizes above s_c
  EXPECT_NEAR(s.law.mass_fraction_above(2e-4),
              (std::sqrt(1e-2) - std::sqrt(2e-4)) / (std::sqrt(1e-2) - std::sqrt(1e-6)), 1e-12);
}

TEST(CraterEjecta, ScalingLawSpeedsConeAndMomentum)
{
  const System sys = default_system();
  CraterEjecta c;
  c.mass        = 1e7;
  c.n_particles = 20000;
  const auto law = dispersion::SizeLaw::broken(1e-6, 5e-2, -2.5, -3.7, 3e-3);
  const auto e   = crater_ejecta(c, sys, law, 3000);
  ASSERT_EQ(e.size(), 20000u);
  const dispersion::Vec3 n(sys.impact_direction());
  double total = 0, fast = 0, p_manual = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    {
      ASSERT_EQ(e.population[i], 1);
      const double v = norm(e.velocity[i]);
      ASSERT_GE(v, c.speed_min * (1 - 1e-12));
      ASSERT_LE(v, c.speed_max * (1 + 1e-12));
      // within the cone about the impact normal
      ASSERT_LE(std::acos(std::min(1.0, dot(e.velocity[i], n) / v)) * 180 / M_PI,
                c.cone_half_angle_deg + 1e-9);
      // launch points within the source radius of the impact point
      ASSERT_LE(norm(e.position[i] - sys.dimorphos_radius * n), c.source_radius * 1.001);
      total += e.mass[i];
      if (v > 10)
        fast += 1;
      if (v > sys.escape_speed())
        p_manual += e.mass[i] * dot(e.velocity[i], n);
    }
  EXPECT_NEAR(total, c.mass, 1e-6 * c.mass);
  // M(>v) ~ v^(-3 mu) between the speed limits (Housen & Holsapple 2011): the
  // fraction faster than 10 m/s is (10^-1.2 - 500^-1.2) / (0.1^-1.2 - 500^-1.2) = 0.4 %;
  // speeds do not depend on size, so it is also the fraction of the particles
  // (80 +/- 9 of 20000)
  const double k = -3 * c.mu;
  const double expect =
    (std::pow(10, k) - std::pow(c.speed_max, k)) / (std::pow(c.speed_min, k) - std::pow(c.speed_max, k));
  EXPECT_NEAR(fast / e.size(), expect, 0.3 * expect);
  EXPECT_NEAR(escaping_momentum_along(e.mass, e.velocity, n, sys.escape_speed()), p_manual,
              1e-9 * p_manual);
  EXPECT_GT(p_manual, 0);
}
