#include "dispersion/dispersion_stage.h"

#include "common/constants.h"
#include "common/csv.h"
#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/progress.h"
#include "dispersion/binary_ephemeris.h"
#include "dispersion/early_phase.h"
#include "dispersion/late_phase.h"
#include "dispersion/parametric_ejecta.h"
#include "dispersion/states_xdmf.h"
#include "dispersion/weighted_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

namespace cocoa::dispersion
{
  namespace
  {
    const std::string F = "Dispersion/Frame/";

    /// Everything the run needs, parsed and checked.
    struct Settings
    {
      bool                            from_file = false;
      std::string                     file;
      std::optional<ParametricEjecta> model;
      EarlyPhase                      early;
      LatePhase                       late;
      Vec3                            pole;
      double                          azimuth = 0;
      double                          lofted_speed_factor = 1;
    };

    /// @p inputs: also check the ejecta file (Source = file).
    Settings
    parse(const Parameters &p, const System &s, bool inputs = true)
    {
      Settings st;
      st.from_file = p.get("Dispersion/Ejecta/Source") == "file";
      st.file      = p.get("Dispersion/Ejecta/File");
      st.lofted_speed_factor = p.positive("Dispersion/Ejecta/Lofted speed factor");
      if (!st.from_file)
        st.model = ParametricEjecta::from_parameters(p, s);
      st.early = EarlyPhase::from_parameters(p);
      st.late  = LatePhase::from_parameters(p);
      const double lat = p.in_closed_interval(F + "Pole latitude", -90, 90, "a latitude");
      st.pole    = ecliptic_direction(p.get_double(F + "Pole longitude") * constants::deg,
                                   lat * constants::deg);
      st.azimuth = p.get_double(F + "Orbital velocity azimuth") * constants::deg;
      // The Sun must not lie along the pole, or the azimuth is undefined.
      const HeliocentricOrbit h(s.heliocentric, s.impact_epoch, constants::GM_sun);
      const Vec3              sun = -unit(h.state(0).r);
      if (std::fabs(dot(sun, st.pole)) > 1 - 1e-9)
        throw p.error(F + "Pole latitude",
                      "the pole points at the Sun; the frame's x axis is undefined.");
      if (st.from_file && inputs)
        {
          if (st.file.empty())
            throw p.error("Dispersion/Ejecta/File", "Source = file needs a file.");
          {
            H5Reader probe(st.file); // fails early, naming the file
            if (!probe.has("mass_kg"))
              throw p.error("Dispersion/Ejecta/File",
                            "the file has no dataset 'mass_kg'; is it an ejecta.h5 "
                            "(doc/exchange.md)?");
          }
          // Every row is checked before any work (the run reads it again).
          std::size_t moved = 0;
          EjectaPopulation::read(st.file, s.dimorphos_radius, moved);
        }
      return st;
    }

    void
    write_heights(const EarlyPhaseResult &e, const EjectaPopulation &pop,
                  const std::string &path)
    {
      CsvWriter csv({"time_s", "mean_height_m", "median_height_m", "max_height_m",
                     "fraction_fallen", "fraction_escaped", "fraction_in_flight",
                     "n_in_flight"});
      for (std::size_t k = 0; k < e.series_times.size(); ++k)
        {
          std::vector<double> hv, w;
          double launched = 0, fallen = 0, escaped = 0, flying = 0, hmax = NAN;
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
          csv.row({e.series_times[k], weighted_mean(hv, w), weighted_median(hv, w), hmax,
                   fallen / L, escaped / L, flying / L, double(hv.size())});
        }
      csv.write(path);
    }

    void
    write_histogram(const EarlyPhaseResult &e, const EjectaPopulation &pop,
                    double width, const std::string &path)
    {
      CsvWriter csv({"time_s", "height_low_m", "height_high_m", "count", "mass_fraction"});
      const double total = pop.total_mass();
      for (std::size_t s = 0; s < e.snapshot_times.size(); ++s)
        {
          const auto   it = std::find(e.series_times.begin(), e.series_times.end(),
                                    e.snapshot_times[s]);
          const std::size_t k = it - e.series_times.begin();
          double hmax = 0;
          for (std::size_t i = 0; i < pop.size(); ++i)
            if (e.status[k][i] == 1)
              hmax = std::max(hmax, e.heights[k][i]);
          const std::size_t nb = std::max<std::size_t>(1, std::size_t(std::ceil(hmax / width)));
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
            csv.row({e.snapshot_times[s], b * width, (b + 1) * width, count[b],
                     mass[b] / total});
        }
      csv.write(path);
    }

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

    void
    run(RunContext &ctx)
    {
      const Parameters &p   = ctx.parameters;
      const System &    sys = ctx.system;
      const Settings    st  = parse(p, sys);
      std::ostream &    log = std::cout;

      // --- the population
      EjectaPopulation pop;
      std::size_t      moved = 0;
      if (st.from_file)
        pop = EjectaPopulation::read(st.file, sys.dimorphos_radius, moved);
      else
        pop = st.model->generate();
      if (st.lofted_speed_factor != 1)
        for (std::size_t i = 0; i < pop.size(); ++i)
          if (pop.population.empty() || pop.population[i] == 0)
            pop.velocity[i] = st.lofted_speed_factor * pop.velocity[i];
      if (ctx.verbose)
        {
          log << "Ejecta population (" << pop.size() << " macro-particles, "
              << pop.total_mass() << " kg, source: " << pop.source << ")\n";
          if (st.model)
            log << st.model->describe();
          if (moved)
            log << "  note: " << moved << " launch points inside the sphere of radius "
                << sys.dimorphos_radius << " m were moved radially onto it\n";
        }

      // --- early phase: Kepler about Dimorphos
      Progress                early_progress("early phase", 0, ctx.verbose);
      const EarlyPhaseResult  early = st.early.run(pop, sys, ctx.comm);
      const BinaryEphemeris   eph(sys, st.pole, st.azimuth);
      std::size_t lands = 0, escapes = 0, orbits = 0;
      for (int f : early.fate)
        (f == 0 ? lands : f == 1 ? escapes : orbits)++;
      if (ctx.verbose)
        {
          log << "Early phase (two-body about Dimorphos, mu = "
              << constants::G * sys.dimorphos_mass << " m^3/s^2; Didymos, Sun and "
              << "radiation pressure neglected): " << lands << " land, " << escapes
              << " escape, " << orbits << " orbit without landing; "
              << early.series_times.size() << " times in "
              << Progress::format_duration(early_progress.elapsed()) << "\n";
          for (std::size_t s = 0; s < early.snapshot_times.size(); ++s)
            {
              const auto it = std::find(early.series_times.begin(), early.series_times.end(),
                                        early.snapshot_times[s]);
              const std::size_t   k = it - early.series_times.begin();
              std::vector<double> hv, w;
              for (std::size_t i = 0; i < pop.size(); ++i)
                if (early.status[k][i] == 1)
                  {
                    hv.push_back(early.heights[k][i]);
                    w.push_back(pop.mass[i]);
                  }
              char buf[200];
              std::snprintf(buf, sizeof buf,
                            "  t = %g s: %zu in flight, median height %.4g m, mean %.4g m\n",
                            early.snapshot_times[s], hv.size(), weighted_median(hv, w),
                            weighted_mean(hv, w));
              log << buf;
            }
          log << std::flush;
        }

      // --- late phase: N-body with the Sun and radiation pressure
      LatePhaseResult late;
      if (st.late.enabled)
        {
          int size = 1;
          MPI_Comm_size(ctx.comm, &size);
          const std::size_t mine0 = (pop.size() + size - 1) / size;
          Progress prog("late phase, rank 0's particles", mine0, ctx.verbose, 10.0);
          if (ctx.verbose)
            log << "Late phase: Gauss-Radau (15th order, tolerance "
                << st.late.settings.radau.tolerance << ") near the binary, "
                << "heliocentric Kepler beyond " << st.late.settings.switch_hill_radii
                << " Hill radii; forces:"
                << (st.late.settings.forces.body_gravity ? " bodies" : "")
                << (st.late.settings.forces.solar_gravity ? " solar-tide" : "")
                << (st.late.settings.forces.radiation_pressure ? " radiation-pressure" : "")
                << (st.late.settings.forces.shadows ? " shadows" : "") << "; "
                << size << " rank(s)\n"
                << std::flush;
          late = st.late.run(pop, eph, ctx.comm,
                             [&](std::size_t done, std::size_t, double t_end) {
                               // t: where the last particle ended (collision,
                               // switch or the last output time).
                               prog.update(done, t_end, "(of " + std::to_string(pop.size()) +
                                                          " on " + std::to_string(size) +
                                                          " rank(s))");
                             });
          if (ctx.verbose)
            {
              std::size_t c[6] = {0, 0, 0, 0, 0, 0};
              for (int f : late.fate)
                c[f]++;
              log << "  after " << Progress::format_duration(prog.elapsed()) << ": "
                  << c[1] << " still near the binary, " << c[4]
                  << " on heliocentric orbits, " << c[2] << " hit Dimorphos, " << c[3]
                  << " hit Didymos, " << c[5] << " stopped at the step limit; "
                  << late.total_steps << " steps (" << late.total_rejected
                  << " rejected, " << late.total_forced
                  << " forced at the minimum step)\n"
                  << std::flush;
            }
        }

      // --- outputs (rank 0)
      if (!ctx.verbose)
        return;
      pop.write(ctx.output.file("ejecta_population.h5"));
      write_heights(early, pop, ctx.output.file("heights.csv"));
      write_histogram(early, pop, st.early.bin_width, ctx.output.file("height_histogram.csv"));

      AtomicFile file(ctx.output.file("states.h5"));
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
        if (st.late.enabled)
          {
            const std::size_t nt = late.times.size();
            h5.write("late/time_s", late.times, "s");
            h5.write("late/position_m", flatten(late.r), {nt, n, 3}, "m");
            h5.write("late/velocity_m_s", flatten(late.v), {nt, n, 3}, "m/s");
            h5.write("late/status", flatten_scalar(late.status), {nt, n}, "-");
            h5.write("late/beta", late.beta, "-");
            std::vector<double> lf(late.fate.begin(), late.fate.end());
            h5.write("late/fate", lf, "-");
            h5.write("late/end_time_s", late.end_time, "s");
            std::vector<Vec3> B, VB;
            for (const auto &b : late.barycentre)
              {
                B.push_back(b.r);
                VB.push_back(b.v);
              }
            h5.write("late/barycentre_position_m", flatten(B), {nt, 3}, "m");
            h5.write("late/barycentre_velocity_m_s", flatten(VB), {nt, 3}, "m/s");
            h5.write("late/dimorphos_position_m", flatten(late.x_dimorphos), {nt, 3}, "m");
            h5.write("late/didymos_position_m", flatten(late.x_didymos), {nt, 3}, "m");
          }
        h5.close();
      }
      file.commit();
      // ParaView: the particles of each phase as a point time series.
      if (!early.snapshot_times.empty())
        write_xdmf_point_series(ctx.output.file("states_early.xmf"),
                                early_states_xdmf("states.h5", pop.size(), early.snapshot_times));
      if (st.late.enabled && !late.times.empty())
        write_xdmf_point_series(ctx.output.file("states_late.xmf"),
                                late_states_xdmf("states.h5", pop.size(), late.times));

      JsonObject j;
      j.add("n_particles", double(pop.size()))
        .add("total_mass_kg", pop.total_mass())
        .add("source", pop.source)
        .add("early_lands", double(lands))
        .add("early_escapes", double(escapes))
        .add("early_orbits", double(orbits))
        .add("launch_points_moved", double(moved));
      if (st.late.enabled)
        {
          double c[6] = {0, 0, 0, 0, 0, 0};
          for (int f : late.fate)
            c[f] += 1;
          j.add("late_near_binary", c[1])
            .add("late_heliocentric", c[4])
            .add("late_hit_dimorphos", c[2])
            .add("late_hit_didymos", c[3])
            .add("late_stopped", c[5])
            .add("late_steps", double(late.total_steps))
            .add("late_rejected_steps", double(late.total_rejected))
            .add("late_forced_steps", double(late.total_forced));
        }
      write_file_atomically(ctx.output.file("dispersion_summary.json"), j.str());
      log << "wrote " << ctx.output.directory()
          << "/{states.h5 (+ states_early.xmf, states_late.xmf), heights.csv, height_histogram.csv, ejecta_population.h5, "
             "dispersion_summary.json}\n";
    }
  } // namespace

  void
  declare_parameters(ParameterHandler &prm)
  {
    using namespace Patterns;
    ParametricEjecta::declare(prm);
    cocoa::declare(prm, "Dispersion/Ejecta/Lofted speed factor", "1", Patterns::Double(0), "-",
                   "Multiplies the launch velocities of the lofted dust (population 0; every "
                   "particle of a parametric model), not the crater ejecta: the speed scale "
                   "of the inversion's grid (tools/cocoa_invert.py).");
    EarlyPhase::declare(prm);
    LatePhase::declare(prm);
    cocoa::declare(prm, F + "Pole longitude", "310", Double(), "deg",
                   "Ecliptic (J2000) longitude of the mutual orbit's pole, "
                   "taken as Dimorphos' spin axis (z of the body frame). "
                   "Default: the Didymos reference model (ESA/Hera SPICE "
                   "kernel, lambda = 310, beta = -84; retrograde).");
    cocoa::declare(prm, F + "Pole latitude", "-84", Double(), "deg",
                   "Ecliptic latitude of the pole.");
    cocoa::declare(prm, F + "Orbital velocity azimuth", "60", Double(), "deg",
                   "Direction of Dimorphos' orbital velocity at the impact (x "
                   "of the body frame, where the impact hemisphere faces: "
                   "DART struck nearly head-on), counter-clockwise about the "
                   "pole from the projection of the Sun direction onto the "
                   "orbital plane. Approximate default: the impact "
                   "hemisphere faces about 60 deg from the Sun, as DART's "
                   "approach phase angle.");
  }

  Stage
  make_stage()
  {
    Stage s;
    s.name        = "dispersion";
    s.purpose     = "where the lofted dust goes: exact Kepler motion about "
                    "Dimorphos in the first minutes, then the binary, the Sun "
                    "and radiation pressure for weeks";
    s.parallelism = "MPI over particles (cyclic split); each particle is "
                    "integrated alone, so results are identical for any "
                    "number of ranks. One thread per rank.";
    s.declare     = declare_parameters;
    s.check       = [](const Parameters &p, const System &sys) { parse(p, sys); };
    s.check_parameters = [](const Parameters &p, const System &sys) { parse(p, sys, false); };
    s.run         = run;
    return s;
  }
} // namespace cocoa::dispersion
