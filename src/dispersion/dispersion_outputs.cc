#include "dispersion/dispersion_outputs.h"

#include "common/csv.h"
#include "common/hdf5_file.h"
#include "common/output_directory.h"
#include "dispersion/weighted_statistics.h"

#include <algorithm>
#include <cmath>

namespace cocoa::dispersion
{
  namespace
  {
    std::vector<double>
    flatten(const std::vector<std::vector<Vec3>> &a)
    {
      std::vector<double> out;
      for (const auto &row : a)
        for (const auto &x : row)
          for (int c = 0; c < 3; ++c)
            out.push_back(x[c]);
      return out;
    }
    std::vector<double>
    flatten(const std::vector<Vec3> &a)
    {
      std::vector<double> out;
      for (const auto &x : a)
        for (int c = 0; c < 3; ++c)
          out.push_back(x[c]);
      return out;
    }
    template <class T>
    std::vector<double>
    flatten_scalar(const std::vector<std::vector<T>> &a)
    {
      std::vector<double> out;
      for (const auto &row : a)
        for (const auto &x : row)
          out.push_back(double(x));
      return out;
    }
  } // namespace

  void
  write_heights(const EarlyPhaseResult &e, const EjectaPopulation &pop, const std::string &path)
  {
    CsvWriter csv({"time_s", "mean_height_m", "median_height_m", "max_height_m", "fraction_fallen",
                   "fraction_escaped", "fraction_in_flight", "n_in_flight"});
    for (std::size_t k = 0; k < e.series_times.size(); ++k)
      {
        std::vector<double> hv, w;
        double              launched = 0, fallen = 0, escaped = 0, flying = 0, hmax = NAN;
        for (std::size_t i = 0; i < pop.size(); ++i)
          {
            const int st = e.status[k][i];
            if (st == 0)
              continue;
            launched += pop.mass[i];
            if (st == 2)
              fallen += pop.mass[i];
            if (st == 1)
              {
                hv.push_back(e.heights[k][i]);
                w.push_back(pop.mass[i]);
                flying += pop.mass[i];
                hmax = std::isnan(hmax) ? e.heights[k][i] : std::max(hmax, e.heights[k][i]);
                if (e.energy[i] >= 0)
                  escaped += pop.mass[i];
              }
          }
        const double L = launched > 0 ? launched : NAN;
        csv.row({e.series_times[k], weighted_mean(hv, w), weighted_median(hv, w), hmax, fallen / L,
                 escaped / L, flying / L, double(hv.size())});
      }
    csv.write(path);
  }

  void
  write_histogram(const EarlyPhaseResult &e, const EjectaPopulation &pop, double width,
                  const std::string &path)
  {
    CsvWriter    csv({"time_s", "height_low_m", "height_high_m", "count", "mass_fraction"});
    const double total = pop.total_mass();
    for (std::size_t s = 0; s < e.snapshot_times.size(); ++s)
      {
        const auto it =
          std::find(e.series_times.begin(), e.series_times.end(), e.snapshot_times[s]);
        const std::size_t k    = it - e.series_times.begin();
        double            hmax = 0;
        for (std::size_t i = 0; i < pop.size(); ++i)
          if (e.status[k][i] == 1)
            hmax = std::max(hmax, e.heights[k][i]);
        const std::size_t   nb = std::max<std::size_t>(1, std::size_t(std::ceil(hmax / width)));
        std::vector<double> count(nb, 0.0), mass(nb, 0.0);
        for (std::size_t i = 0; i < pop.size(); ++i)
          if (e.status[k][i] == 1)
            {
              const std::size_t b =
                std::min(nb - 1, std::size_t(std::max(0.0, e.heights[k][i]) / width));
              count[b] += 1;
              mass[b] += pop.mass[i];
            }
        for (std::size_t b = 0; b < nb; ++b)
          csv.row({e.snapshot_times[s], b * width, (b + 1) * width, count[b], mass[b] / total});
      }
    csv.write(path);
  }

  void
  write_states(const std::string &path, const System &sys, const EjectaPopulation &pop,
               const BinaryEphemeris &eph, const EarlyPhaseResult &early,
               const LatePhaseResult *late)
  {
    AtomicFile file(path);
    {
      H5Writer          h5(file.temp());
      const std::size_t n = pop.size();
      h5.attribute("impact_epoch_utc", sys.impact_epoch.iso());
      h5.attribute("grain_density_kg_m3", pop.grain_density);
      h5.attribute("source", pop.source);
      h5.attribute("dimorphos_radius_m", sys.dimorphos_radius);
      h5.attribute("didymos_radius_m", sys.didymos_radius);
      h5.write("particles/mass_kg", pop.mass, "kg");
      h5.write("particles/radius_m", pop.radius, "m");
      h5.write("particles/launch_time_s", pop.launch_time, "s");
      std::vector<double> population = pop.population;
      population.resize(n, 0.0); // parametric populations: lofted dust
      h5.write("particles/population", population, "-");
      h5.write("particles/launch_position_m", flatten(pop.position), {n, 3}, "m");
      h5.write("particles/launch_velocity_m_s", flatten(pop.velocity), {n, 3}, "m/s");
      std::vector<double> rot(eph.to_ecliptic.a.begin(), eph.to_ecliptic.a.end());
      h5.write("frame/body_to_ecliptic", rot, {3, 3}, "-");
      const Vec3 sun_body = eph.to_ecliptic.transpose() * (-unit(eph.barycentre(0).r));
      h5.write("frame/sun_direction_body", {sun_body.x, sun_body.y, sun_body.z}, "-");
      const std::size_t ns = early.snapshot_times.size();
      h5.write("early/time_s", early.snapshot_times, "s");
      h5.write("early/position_m", flatten(early.snapshot_r), {ns, n, 3}, "m");
      h5.write("early/velocity_m_s", flatten(early.snapshot_v), {ns, n, 3}, "m/s");
      std::vector<std::vector<int>> est;
      for (std::size_t s = 0; s < ns; ++s)
        {
          const auto it = std::find(early.series_times.begin(), early.series_times.end(),
                                    early.snapshot_times[s]);
          est.push_back(early.status[it - early.series_times.begin()]);
        }
      h5.write("early/status", flatten_scalar(est), {ns, n}, "-");
      std::vector<double> fate(early.fate.begin(), early.fate.end());
      h5.write("early/fate", fate, "-");
      h5.write("early/landing_time_s", early.landing_time, "s");
      h5.write("early/landing_point_m", flatten(early.landing_point), {n, 3}, "m");
      if (late)
        {
          const std::size_t nt = late->times.size();
          h5.write("late/time_s", late->times, "s");
          h5.write("late/position_m", flatten(late->r), {nt, n, 3}, "m");
          h5.write("late/velocity_m_s", flatten(late->v), {nt, n, 3}, "m/s");
          h5.write("late/status", flatten_scalar(late->status), {nt, n}, "-");
          h5.write("late/beta", late->beta, "-");
          std::vector<double> lf(late->fate.begin(), late->fate.end());
          h5.write("late/fate", lf, "-");
          h5.write("late/end_time_s", late->end_time, "s");
          std::vector<Vec3> B, VB;
          for (const auto &b : late->barycentre)
            {
              B.push_back(b.r);
              VB.push_back(b.v);
            }
          h5.write("late/barycentre_position_m", flatten(B), {nt, 3}, "m");
          h5.write("late/barycentre_velocity_m_s", flatten(VB), {nt, 3}, "m/s");
          h5.write("late/dimorphos_position_m", flatten(late->x_dimorphos), {nt, 3}, "m");
          h5.write("late/didymos_position_m", flatten(late->x_didymos), {nt, 3}, "m");
        }
      h5.close();
    }
    file.commit();
  }
} // namespace cocoa::dispersion
