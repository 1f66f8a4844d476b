#include "coupling/dem_ensemble.h"

#include "common/error.h"

#include <cmath>

namespace cocoa::coupling
{
  namespace
  {
    double
    grain_mass(double density, double radius)
    {
      return density * 4.0 / 3.0 * M_PI * std::pow(radius, 3);
    }

    /// The members' launches one after another.
    DemLaunches
    pooled(const std::vector<DemLaunches> &m)
    {
      DemLaunches p;
      p.path      = m[0].path + " and " + std::to_string(m.size() - 1) + " other member(s)";
      p.footprint = m[0].footprint;
      for (const auto &l : m)
        {
          p.radius.insert(p.radius.end(), l.radius.begin(), l.radius.end());
          p.time.insert(p.time.end(), l.time.begin(), l.time.end());
          p.grain_id.insert(p.grain_id.end(), l.grain_id.begin(), l.grain_id.end());
          p.position.insert(p.position.end(), l.position.begin(), l.position.end());
          p.velocity.insert(p.velocity.end(), l.velocity.begin(), l.velocity.end());
          p.n_grains += l.n_grains;
          p.bed_mass += l.bed_mass;
        }
      return p;
    }
  } // namespace

  EnsembleLaunches
  combine_members(std::vector<DemLaunches> launches, const std::vector<LaunchStatistics> &stats,
                  double v_esc, double v_sys)
  {
    if (launches.empty() || launches.size() != stats.size())
      throw InputError("combine_members: one launch set and one statistics per member needed.");
    EnsembleLaunches e;
    if (launches.size() == 1)
      {
        e.launches     = std::move(launches[0]);
        e.statistics   = stats[0];
        e.weight_total = stats[0].launched_mass;
        return e;
      }
    const double      n       = double(stats.size());
    const double      density = stats[0].density;
    LaunchStatistics &s       = e.statistics;
    s.density                 = density;
    for (std::size_t k = 0; k < stats.size(); ++k)
      {
        const LaunchStatistics &m = stats[k];
        if (std::abs(m.density / density - 1) > 1e-9)
          throw InputError("The DEM members of '" + launches[0].path +
                           "' have different grain densities: rerun the DEM.");
        s.free_mass += m.free_mass / n;
        s.launched_mass += m.launched_mass / n;
        s.fraction += m.fraction / n;
        s.unrecorded_rising_fraction += m.unrecorded_rising_fraction / n;
        s.n_grains += m.n_grains;
        s.n_glued += m.n_glued;
        s.n_launched += m.n_launched;
        for (std::size_t j = 0; j < launches[k].size(); ++j)
          e.launch_scale.push_back(m.free_mass > 0 ? 1 / (n * m.free_mass) : 0.0);
      }
    e.launches = pooled(launches);
    std::vector<double> speed, elevation, w;
    double              above = 0, above_sys = 0;
    for (std::size_t j = 0; j < e.launches.size(); ++j)
      {
        const Vector &v  = e.launches.velocity[j];
        const double  sp = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        const double  wj = grain_mass(density, e.launches.radius[j]) * e.launch_scale[j];
        speed.push_back(sp);
        elevation.push_back(std::atan2(v[2], std::hypot(v[0], v[1])) * 180 / M_PI);
        w.push_back(wj);
        e.weight_total += wj;
        above += sp > v_esc ? wj : 0;
        above_sys += sp > v_sys ? wj : 0;
      }
    if (e.weight_total > 0)
      {
        s.fraction_above_escape        = above / e.weight_total;
        s.fraction_above_system_escape = above_sys / e.weight_total;
      }
    set_launch_quantiles(s, speed, elevation, w);
    return e;
  }
} // namespace cocoa::coupling
