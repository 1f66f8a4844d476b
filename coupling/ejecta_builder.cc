#include "coupling/ejecta_builder.h"

#include "common/constants.h"
#include "common/error.h"
#include "coupling/local_gravity.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cocoa::coupling
{
  namespace
  {
    /// Counter-based SplitMix64: the stream of (seed, bin, particle).
    class Stream
    {
    public:
      Stream(std::uint64_t seed, std::uint64_t bin, std::uint64_t i)
        : state(seed * 0x9E3779B97F4A7C15ULL ^ (bin + 1) * 0xBF58476D1CE4E5B9ULL ^
                (i + 1) * 0x94D049BB133111EBULL)
      {}
      double
      uniform()
      {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
        z               = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z               = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        z ^= z >> 31;
        return (z >> 11) * (1.0 / 9007199254740992.0);
      }

    private:
      std::uint64_t state;
    };

    Vector
    cross(const Vector &a, const Vector &b)
    {
      return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
    }
    Vector
    unit(const Vector &a)
    {
      const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      return {{a[0] / n, a[1] / n, a[2] / n}};
    }
  } // namespace

  Ejecta
  build_ejecta(const std::vector<BinEjecta> &bins, const System &sys, const EjectaSettings &s)
  {
    if (!(s.law.s_max >= s.law.s_min && s.law.s_min > 0))
      throw InputError("Ejecta: need 0 < minimum radius <= maximum radius.");
    double total = 0;
    for (const auto &b : bins)
      total += b.lofted_mass;
    Ejecta       e;
    const double R     = sys.dimorphos_radius;
    const double omega = 2 * constants::pi / sys.mutual_period();
    for (std::size_t b = 0; b < bins.size(); ++b)
      {
        const BinEjecta &in = bins[b];
        if (!(in.lofted_mass > 0) || !in.launches || in.launches->size() == 0)
          continue;
        const DemLaunches &l  = *in.launches;
        const std::size_t  nl = l.size();
        const std::size_t  nb = std::max<std::size_t>(
          s.min_per_bin, std::llround(double(s.n_particles) * in.lofted_mass / total));
        // A seeded permutation of the launches and of the size strata.
        std::vector<std::size_t> perm(nl), strata(nb);
        std::iota(perm.begin(), perm.end(), 0);
        std::iota(strata.begin(), strata.end(), 0);
        Stream shuffle(s.seed, b, ~0ULL);
        for (std::size_t i = nl; i > 1; --i)
          std::swap(perm[i - 1], perm[std::size_t(shuffle.uniform() * i)]);
        for (std::size_t i = nb; i > 1; --i)
          std::swap(strata[i - 1], strata[std::size_t(shuffle.uniform() * i)]);
        const double        c_lo  = std::cos(in.lo_deg * constants::deg);
        const double        c_hi  = std::cos(in.hi_deg * constants::deg);
        const std::size_t   first = e.size();
        const double        s_lo  = std::clamp(in.min_radius, s.law.s_min, s.law.s_max);
        std::vector<double> w(nb);
        for (std::size_t i = 0; i < nb; ++i)
          {
            Stream       rng(s.seed, b, i);
            const auto   j  = perm[i % nl];
            const double u  = (strata[i] + rng.uniform()) / nb;
            const double sz = s_lo * std::pow(s.law.s_max / s_lo, u);
            double       mj = in.density * 4.0 / 3.0 * constants::pi * std::pow(l.radius[j], 3);
            if (in.launch_scale && !in.launch_scale->empty())
              mj *= (*in.launch_scale)[j];
            w[i]             = mj * s.law.mass_per_log_radius(sz);
            const double ct  = c_lo + rng.uniform() * (c_hi - c_lo);
            const double th  = std::acos(std::clamp(ct, -1.0, 1.0));
            const double phi = 2 * constants::pi * rng.uniform();
            const Point  p   = ring_point(sys, R, th, phi);
            const Vector n   = unit({{p[0], p[1], p[2]}});
            Vector       t1  = cross({{0, 0, 1}}, n);
            if (t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2] < 1e-20)
              t1 = {{1, 0, 0}};
            t1                = unit(t1);
            const Vector  t2  = cross(n, t1);
            const double  psi = 2 * constants::pi * rng.uniform();
            const double  cp = std::cos(psi), sp = std::sin(psi);
            const Vector &vb = l.velocity[j];
            const double  vx = cp * vb[0] - sp * vb[1], vy = sp * vb[0] + cp * vb[1];
            Vector        v;
            for (int k = 0; k < 3; ++k)
              v[k] = vx * t1[k] + vy * t2[k] + vb[2] * n[k];
            if (s.surface_rotation)
              {
                v[0] += -omega * p[1];
                v[1] += omega * p[0];
              }
            e.mass.push_back(0);
            e.radius.push_back(sz);
            e.launch_time.push_back(std::max(0.0, in.time_offset + l.time[j]));
            e.position.push_back({{p[0], p[1], p[2]}});
            e.velocity.push_back(v);
            e.bin.push_back(double(b));
            e.population.push_back(0);
          }
        const double W = std::accumulate(w.begin(), w.end(), 0.0);
        for (std::size_t i = 0; i < nb; ++i)
          e.mass[first + i] = in.lofted_mass * w[i] / W;
      }
    return e;
  }
} // namespace cocoa::coupling
