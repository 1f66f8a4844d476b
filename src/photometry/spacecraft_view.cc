#include "photometry/spacecraft_view.h"

#include "photometry/optically_thick_cells.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cocoa::photometry
{
  namespace
  {
    /// Nearest positive intersection of the ray o + t d (d unit) with a
    /// sphere, or infinity.
    double
    hit(const Vec3 &o, const Vec3 &d, const Vec3 &c, double R)
    {
      const Vec3   oc   = o - c;
      const double b    = dot(oc, d);
      const double q    = dot(oc, oc) - R * R;
      const double disc = b * b - q;
      if (disc < 0)
        return std::numeric_limits<double>::infinity();
      const double s  = std::sqrt(disc);
      const double t0 = -b - s, t1 = -b + s;
      if (t0 > 0)
        return t0;
      if (t1 > 0)
        return t1;
      return std::numeric_limits<double>::infinity();
    }
  } // namespace

  View
  render_view(const Camera &cam, const Vec3 &sun_in, const std::vector<Body> &bodies,
              const Vec3 &impact_normal, const Grains &g, const PhaseFunction &phase,
              double dust_albedo)
  {
    const std::size_t N   = cam.pixels;
    const Vec3        sun = unit(sun_in);
    const Vec3        O   = cam.position;
    const Vec3        f   = unit(bodies[0].centre - O);
    Vec3              u   = cam.up - dot(cam.up, f) * f;
    if (norm(u) < 1e-6)
      u = Vec3{0, 1, 0} - dot(Vec3{0, 1, 0}, f) * f;
    u                  = unit(u);
    const Vec3   r     = cross(f, u);
    const double delta = cam.field_of_view / N; // pixel size [rad]
    const double c     = 0.5 * N;

    View v;
    v.image         = FitsImage(N, N);
    v.tau           = FitsImage(N, N);
    v.distance      = norm(bodies[0].centre - O);
    v.phase_deg     = dispersion::angle_between(sun, O - bodies[0].centre) * 180 / M_PI;
    v.pixel_scale_m = delta * v.distance;
    v.sun_right     = dot(sun, r);
    v.sun_up        = dot(sun, u);

    // Per pixel: distance to the first surface, which body, the ray.
    std::vector<double> t_hit(N * N), surf(N * N, 0.0);
    std::vector<int>    which(N * N, -1);
    std::vector<char>   impacted(N * N, 0);
    auto                ray = [&](double i, double j) {
      return unit(f + ((i + 0.5 - c) * delta) * r + ((j + 0.5 - c) * delta) * u);
    };
    for (std::size_t j = 0; j < N; ++j)
      for (std::size_t i = 0; i < N; ++i)
        {
          const Vec3 d    = ray(i, j);
          double     best = std::numeric_limits<double>::infinity();
          int        b    = -1;
          for (std::size_t k = 0; k < bodies.size(); ++k)
            {
              const double t = hit(O, d, bodies[k].centre, bodies[k].radius);
              if (t < best)
                {
                  best = t;
                  b    = int(k);
                }
            }
          const std::size_t px = j * N + i;
          t_hit[px]            = best;
          which[px]            = b;
          if (b >= 0)
            {
              const Vec3   P   = O + best * d;
              const Vec3   nn  = unit(P - bodies[b].centre);
              const double mu0 = dot(nn, sun);
              surf[px]         = mu0 > 0 ? 1.5 * bodies[b].albedo * mu0 : 0.0;
              impacted[px]     = (b == 0 && dot(nn, impact_normal) > 0);
            }
        }

    // Deposit the grains (cloud-in-cell), only where they lie in front of
    // the first surface along the pixel's ray.
    std::vector<double> tau(N * N, 0.0), dust(N * N, 0.0);
    const Body         &dim = bodies[0];
    // Each grain's share of the disk's and the impacted hemisphere's tau
    // sums (their sums and sums of squares): the sampling error below.
    double cd_sum = 0, cd_sq = 0, ci_sum = 0, ci_sq = 0;
    for (std::size_t k = 0; k < g.r.size(); ++k)
      {
        const Vec3   d     = g.r[k] - O;
        const double depth = dot(d, f);
        if (depth <= 0)
          continue;
        const double dist = norm(d);
        const double pi_  = dot(d, r) / depth / delta + c - 0.5;
        const double pj   = dot(d, u) / depth / delta + c - 0.5;
        if (pi_ < -1 || pj < -1 || pi_ > N || pj > N)
          continue;
        // Shadowed by Dimorphos: behind it as seen from the Sun.
        const Vec3   q      = g.r[k] - dim.centre;
        const double along  = dot(q, sun);
        const bool   shadow = along < 0 && norm(q - along * sun) < dim.radius;
        const double alpha  = dispersion::angle_between(sun, O - g.r[k]) * 180 / M_PI;
        const double bright = shadow ? 0.0 : dust_albedo * phase.value(alpha) * g.sigma[k];
        const int    i0 = int(std::floor(pi_)), j0 = int(std::floor(pj));
        const double fx = pi_ - i0, fy = pj - j0;
        double       cd = 0, ci = 0;
        for (int dj = 0; dj < 2; ++dj)
          for (int di = 0; di < 2; ++di)
            {
              const int ii = i0 + di, jj = j0 + dj;
              if (ii < 0 || jj < 0 || ii >= int(N) || jj >= int(N))
                continue;
              const std::size_t px = std::size_t(jj) * N + ii;
              if (dist >= t_hit[px])
                continue; // hidden behind the surface
              const double w = (di ? fx : 1 - fx) * (dj ? fy : 1 - fy);
              // Solid angle of the pixel (gnomonic: delta^2 cos^3 theta).
              const double x = (ii + 0.5 - c) * delta, y = (jj + 0.5 - c) * delta;
              const double omega = delta * delta / std::pow(1 + x * x + y * y, 1.5);
              const double a     = w / (dist * dist * omega);
              tau[px] += g.sigma_ext[k] * a;
              dust[px] += bright * a;
              if (which[px] == 0)
                {
                  cd += g.sigma_ext[k] * a;
                  ci += impacted[px] ? g.sigma_ext[k] * a : 0.0;
                }
            }
        cd_sum += cd, cd_sq += cd * cd, ci_sum += ci, ci_sq += ci * ci;
      }
    const double n_grains  = double(g.r.size());
    auto         bootstrap = [&](double sum, double sq, std::size_t pixels) {
      return n_grains > 0 && pixels ? std::sqrt(std::max(0.0, sq - sum * sum / n_grains)) / pixels :
                                              0.0;
    };

    double st = 0, str = 0, si = 0, sit = 0;
    for (std::size_t px = 0; px < N * N; ++px)
      {
        const double T   = std::exp(-tau[px]);
        v.image.data[px] = float(surf[px] * T + dust[px] * slab_factor(tau[px]));
        v.tau.data[px]   = float(tau[px]);
        if (which[px] == 0)
          {
            v.max_tau = std::max(v.max_tau, tau[px]);
            st += tau[px];
            str += T;
            ++v.disk_pixels;
            if (impacted[px])
              {
                si += tau[px];
                sit += T;
                ++v.impacted_pixels;
              }
          }
      }
    if (v.disk_pixels)
      {
        v.mean_tau_disk          = st / v.disk_pixels;
        v.mean_transmission_disk = str / v.disk_pixels;
      }
    v.sampling_error_tau_disk     = bootstrap(cd_sum, cd_sq, v.disk_pixels);
    v.sampling_error_tau_impacted = bootstrap(ci_sum, ci_sq, v.impacted_pixels);
    if (v.impacted_pixels)
      {
        v.mean_tau_impacted          = si / v.impacted_pixels;
        v.mean_transmission_impacted = sit / v.impacted_pixels;
      }
    return v;
  }
} // namespace cocoa::photometry
