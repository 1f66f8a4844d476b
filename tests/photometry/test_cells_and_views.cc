// The optically thick model, ten times the dust, and the spacecraft view.
#include "dispersion/random_stream.h"
#include "photometry/optically_thick_cells.h"
#include "photometry/phase_function.h"
#include "photometry/spacecraft_view.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cocoa::photometry;
using cocoa::dispersion::RandomStream;

namespace
{
  /// A cloud of n macro-particles, uniform in a disk of radius a, total
  /// cross-section sigma, half in front of the target.
  std::vector<SkyParticle>
  cloud(std::size_t n, double a, double sigma)
  {
    RandomStream             rng(1, 2);
    std::vector<SkyParticle> p(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        const double r = a * std::sqrt(rng.uniform()), t = 2 * M_PI * rng.uniform();
        p[i].x         = r * std::cos(t);
        p[i].y         = r * std::sin(t);
        p[i].depth     = (i % 2 ? 1 : -1) * a * rng.uniform();
        p[i].sigma_ext = sigma / n;
        p[i].flux      = sigma / n; // flux proportional to cross-section
      }
    return p;
  }
  double
  mag(double f)
  {
    return -2.5 * std::log10(f);
  }

  /// A camera 10 km from the body along +x, 64 x 64 pixels over 0.03 rad.
  Camera
  camera_10km()
  {
    Camera cam;
    cam.position      = {1e4, 0, 0};
    cam.field_of_view = 0.03;
    cam.pixels        = 64;
    return cam;
  }

  /// A sheet of n grains 1 km in front of the body (x = 1000 m), uniform
  /// over a @p side square, of optical depth @p tau (cross-section per area).
  Grains
  dust_sheet(int n, double side, double tau, RandomStream rng)
  {
    Grains g;
    for (int i = 0; i < n; ++i)
      {
        g.r.push_back({1000, side * (rng.uniform() - 0.5), side * (rng.uniform() - 0.5)});
        g.sigma.push_back(tau * side * side / n);
        g.sigma_ext.push_back(tau * side * side / n);
      }
    return g;
  }
} // namespace

TEST(ThickDust, TenTimesTheMassIsTwoAndAHalfMagnitudesWhenThin)
{
  const CellSettings set;
  const double       a = 1e4; // 10 km
  // Optically thin: tau ~ 1e-6 over the cloud.
  const auto f1  = aperture_flux(cloud(4000, a, 3e2), 2 * a, set);
  const auto f10 = aperture_flux(cloud(4000, a, 3e3), 2 * a, set);
  EXPECT_NEAR(mag(f10.thick) - mag(f1.thick), -2.5, 1e-5);
  EXPECT_NEAR(f1.thick / f1.thin, 1.0, 1e-5);
  // Optically thick (mean tau ~ 3 and ~ 30): the dust light saturates at
  // about the covered area times the flux per cross-section, so ten times
  // the mass brightens by a fraction of a magnitude only.
  const auto   t1   = aperture_flux(cloud(4000, a, 3 * M_PI * a * a), 2 * a, set);
  const auto   t10  = aperture_flux(cloud(4000, a, 30 * M_PI * a * a), 2 * a, set);
  const double gain = mag(t10.thick) - mag(t1.thick);
  EXPECT_GT(gain, -0.5);
  EXPECT_LT(gain, 0.0);
  EXPECT_LT(t10.thick, 0.05 * t10.thin);
  // The covered area (cells straddling the cloud's sharp edge add ~15 %).
  EXPECT_GT(t10.thick / (M_PI * a * a), 0.9);
  EXPECT_LT(t10.thick / (M_PI * a * a), 1.25);
}

TEST(ThickDust, SlabFactorAndNucleusDimming)
{
  EXPECT_NEAR(slab_factor(1e-9), 1.0, 1e-9);
  EXPECT_NEAR(slab_factor(1.0), 1 - std::exp(-1.0), 1e-15);
  EXPECT_NEAR(slab_factor(50.0), 1.0 / 50, 1e-15);
  // A uniform screen of tau = 0.5 in front of the origin, and as much
  // behind: the nucleus sees only the front half.
  const double a = 100;
  auto         p = cloud(20000, a, 2 * 0.5 * M_PI * a * a);
  CellSettings set;
  set.max_per_cell = 400; // large cells: little shot noise
  const auto f     = aperture_flux(p, a, set);
  EXPECT_NEAR(f.tau_centre, 0.5, 0.05);
}

TEST(SpacecraftView, BareLambertSphereAndDimmingByADustScreen)
{
  // Camera 10 km from an 84 m sphere along +x, Sun behind the camera.
  const Camera            cam = camera_10km();
  const Vec3              sun{1, 0, 0};
  const std::vector<Body> bodies = {{Vec3{}, 84, 0.15}};
  const IsotropicPhase    iso;
  const View              bare = render_view(cam, sun, bodies, Vec3{1, 0, 0}, Grains{}, iso, 0.15);
  // Centre pixels at zero phase: I/F = 1.5 p mu0, mu0 ~ 1.
  EXPECT_NEAR(bare.image.at(32, 32), 1.5 * 0.15, 2e-3);
  EXPECT_NEAR(bare.phase_deg, 0.0, 1e-9);
  EXPECT_EQ(bare.mean_tau_disk, 0.0);
  // Area of the disk in pixels: pi (84 / pixel scale)^2.
  const double px = cam.field_of_view / cam.pixels * 1e4;
  EXPECT_NEAR(bare.disk_pixels / (M_PI * std::pow(84 / px, 2)), 1.0, 0.06);

  // A sheet of grains 1 km in front of the body (500 m square) of optical
  // depth 0.7 (cross-section per area), with ~25 macro-particles per pixel:
  // the disk is dimmed by exp(-0.7). tau per solid angle uses the sheet's
  // own distance, sigma / (d^2 Omega).
  const double tau = 0.7;
  Grains       g   = dust_sheet(300000, 500, tau, RandomStream(3, 0));
  const View   dim = render_view(cam, sun, bodies, Vec3{1, 0, 0}, g, iso, 0.0);
  EXPECT_NEAR(dim.mean_tau_disk, tau, 0.02);
  // Shot noise of the macro-particles raises <exp(-tau)> a little (Jensen).
  EXPECT_NEAR(dim.mean_transmission_disk, std::exp(-tau), 0.02);
  // With albedo 0 the dust adds no light: the centre is the dimmed surface.
  EXPECT_NEAR(dim.image.at(32, 32) / bare.image.at(32, 32), std::exp(-tau), 0.1);
  // Grains behind the body are hidden and do not dim it.
  for (auto &r : g.r)
    r.x = -1000;
  const View behind = render_view(cam, sun, bodies, Vec3{1, 0, 0}, g, iso, 0.0);
  EXPECT_EQ(behind.mean_tau_disk, 0.0);
}

TEST(SpacecraftView, SamplingErrorIsTheScatterOfRealisations)
{
  // The macro-particle sampling error of the mean tau (a bootstrap over
  // the grains) against the scatter of 40 independent realisations of a
  // sparse screen (2000 grains over 500 m, ~40 on the disk) of tau 0.7.
  const Camera            cam = camera_10km();
  const Vec3              sun{1, 0, 0};
  const std::vector<Body> bodies = {{Vec3{}, 84, 0.15}};
  const IsotropicPhase    iso;
  const int               n = 2000, runs = 40;
  const double            side = 500, tau = 0.7;
  double                  sum = 0, sq = 0, err = 0;
  for (int k = 0; k < runs; ++k)
    {
      const Grains g = dust_sheet(n, side, tau, RandomStream(11, k));
      const View   v = render_view(cam, sun, bodies, Vec3{1, 0, 0}, g, iso, 0.0);
      sum += v.mean_tau_disk;
      sq += v.mean_tau_disk * v.mean_tau_disk;
      err += v.sampling_error_tau_disk / runs;
      EXPECT_GT(v.sampling_error_tau_impacted, 0);
    }
  const double mean    = sum / runs;
  const double scatter = std::sqrt((sq - runs * mean * mean) / (runs - 1));
  EXPECT_NEAR(mean, tau, 3 * scatter / std::sqrt(runs));
  // The estimate of one realisation is the realisations' scatter (the
  // scatter of 40 is known to about 11 %).
  EXPECT_NEAR(err / scatter, 1.0, 0.3);
  // A screen of identical grains at one point has no sampling error.
  Grains same;
  for (int i = 0; i < 100; ++i)
    {
      same.r.push_back({1000, 0.3, 0.2});
      same.sigma.push_back(1.0);
      same.sigma_ext.push_back(1.0);
    }
  EXPECT_NEAR(render_view(cam, sun, bodies, Vec3{1, 0, 0}, same, iso, 0.0).sampling_error_tau_disk,
              0.0, 1e-9);
}
