#include "dispersion/dispersion_stage.h"

#include "common/bound_struct.h"
#include "common/constants.h"
#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/progress.h"
#include "common/sha256.h"
#include "dispersion/binary_ephemeris.h"
#include "dispersion/dispersion_outputs.h"
#include "dispersion/early_phase.h"
#include "dispersion/late_checkpoint.h"
#include "dispersion/late_phase.h"
#include "dispersion/late_run.h"
#include "dispersion/parametric_ejecta.h"
#include "dispersion/states_xdmf.h"
#include "dispersion/weighted_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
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
      double                          azimuth             = 0;
      double                          lofted_speed_factor = 1;
      CheckpointSettings              checkpoint;
    };

    /// Source = file: the ejecta file holds a population (every row is
    /// checked before any work; the run reads it again).
    void
    check_ejecta_file(const Parameters &p, const std::string &file, const System &s)
    {
      if (file.empty())
        throw p.error("Dispersion/Ejecta/File", "Source = file needs a file.");
      {
        H5Reader probe(file); // fails early, naming the file
        if (!probe.has("mass_kg"))
          throw p.error("Dispersion/Ejecta/File",
                        "the file has no dataset 'mass_kg'; is it an ejecta.h5 "
                        "(doc/exchange.md)?");
      }
      std::size_t moved = 0;
      EjectaPopulation::read(file, s.dimorphos_radius, moved);
    }

    /// @p inputs: also check the ejecta file (Source = file).
    Settings
    parse(const Parameters &p, const System &s, bool inputs = true)
    {
      Settings            st;
      const EjectaEntries e  = EjectaEntries::read(p);
      st.from_file           = e.from_file;
      st.file                = e.file;
      st.lofted_speed_factor = e.lofted_speed_factor;
      if (!st.from_file)
        st.model = ParametricEjecta::from_entries(p, e, s);
      st.early                 = EarlyPhase::from_parameters(p);
      st.late                  = LatePhase::from_parameters(p);
      st.checkpoint            = read_bound<CheckpointSettings>(p);
      const FrameEntries frame = read_bound<FrameEntries>(p);
      st.pole                  = ecliptic_direction(frame.pole_longitude * constants::deg,
                                                    frame.pole_latitude * constants::deg);
      st.azimuth               = frame.azimuth * constants::deg;
      // The Sun must not lie along the pole, or the azimuth is undefined.
      const HeliocentricOrbit h(s.heliocentric, s.impact_epoch, constants::GM_sun);
      const Vec3              sun = -unit(h.state(0).r);
      if (std::fabs(dot(sun, st.pole)) > 1 - 1e-9)
        throw p.error(F + "Pole latitude",
                      "the pole points at the Sun; the frame's x axis is undefined.");
      if (st.from_file && inputs)
        check_ejecta_file(p, st.file, s);
      return st;
    }

    /// The macro-particles: read from the ejecta file or generated, the
    /// lofted dust's speeds scaled; @p moved: launch points moved onto the
    /// sphere.
    EjectaPopulation
    make_population(const Settings &st, const System &sys, std::size_t &moved)
    {
      EjectaPopulation pop;
      moved = 0;
      if (st.from_file)
        pop = EjectaPopulation::read(st.file, sys.dimorphos_radius, moved);
      else
        pop = st.model->generate();
      if (st.lofted_speed_factor != 1)
        for (std::size_t i = 0; i < pop.size(); ++i)
          if (pop.population.empty() || pop.population[i] == 0)
            pop.velocity[i] = st.lofted_speed_factor * pop.velocity[i];
      return pop;
    }

    void
    report_population(const Settings &st, const System &sys, const EjectaPopulation &pop,
                      std::size_t moved)
    {
      std::ostream &log = std::cout;
      log << "Ejecta population (" << pop.size() << " macro-particles, " << pop.total_mass()
          << " kg, source: " << pop.source << ")\n";
      if (st.model)
        log << st.model->describe();
      if (moved)
        log << "  note: " << moved << " launch points inside the sphere of radius "
            << sys.dimorphos_radius << " m were moved radially onto it\n";
    }

    /// How many land, escape and orbit in the early phase.
    struct EarlyFates
    {
      std::size_t lands = 0, escapes = 0, orbits = 0;
    };

    EarlyFates
    count_fates(const EarlyPhaseResult &early)
    {
      EarlyFates c;
      for (int f : early.fate)
        (f == 0 ? c.lands : f == 1 ? c.escapes : c.orbits)++;
      return c;
    }

    void
    report_early(const EarlyPhaseResult &early, const EjectaPopulation &pop, const System &sys,
                 double seconds)
    {
      std::ostream    &log = std::cout;
      const EarlyFates c   = count_fates(early);
      log << "Early phase (two-body about Dimorphos, mu = " << constants::G * sys.dimorphos_mass
          << " m^3/s^2; Didymos, Sun and radiation pressure neglected): " << c.lands << " land, "
          << c.escapes << " escape, " << c.orbits << " orbit without landing; "
          << early.series_times.size() << " times in " << Progress::format_duration(seconds)
          << "\n";
      for (std::size_t s = 0; s < early.snapshot_times.size(); ++s)
        {
          const auto          it = std::find(early.series_times.begin(), early.series_times.end(),
                                             early.snapshot_times[s]);
          const std::size_t   k  = it - early.series_times.begin();
          std::vector<double> hv, w;
          for (std::size_t i = 0; i < pop.size(); ++i)
            if (early.status[k][i] == 1)
              {
                hv.push_back(early.heights[k][i]);
                w.push_back(pop.mass[i]);
              }
          char buf[200];
          std::snprintf(
            buf, sizeof buf, "  t = %g s: %zu in flight, median height %.4g m, mean %.4g m\n",
            early.snapshot_times[s], hv.size(), weighted_median(hv, w), weighted_mean(hv, w));
          log << buf;
        }
      log << std::flush;
    }

    /// The late phase's identity in its checkpoint: the stage's parameter
    /// hash (in the pipeline it covers the input files' contents; run
    /// alone, not) and the ejecta file's SHA-256.
    std::string
    late_run_hash(const Settings &st, const OutputDirectory &out)
    {
      return out.parameter_hash() + (st.from_file ? " " + sha256_file(st.file) : std::string());
    }

    /// The late phase with its log lines and its checkpoint.
    LatePhaseResult
    run_late(const Settings &st, const EjectaPopulation &pop, const BinaryEphemeris &eph,
             RunContext &ctx)
    {
      std::ostream &log  = std::cout;
      const auto   &set  = st.late.settings;
      int           size = 1;
      MPI_Comm_size(ctx.comm, &size);
      if (ctx.verbose)
        log << "Late phase: Gauss-Radau (15th order, tolerance " << set.radau.tolerance
            << ") near the binary, heliocentric Kepler beyond " << set.switch_hill_radii
            << " Hill radii; forces:" << (set.forces.body_gravity ? " bodies" : "")
            << (set.forces.solar_gravity ? " solar-tide" : "")
            << (set.forces.radiation_pressure ? " radiation-pressure" : "")
            << (set.forces.shadows ? " shadows" : "") << "; " << size << " rank(s)\n"
            << std::flush;
      const Progress        timer("late phase", 0, false);
      const LateRunControl  control{ctx.output.path(checkpoint_name), late_run_hash(st, ctx.output),
                                   st.checkpoint, ctx.verbose};
      const LatePhaseResult late = run_late_phase(st.late, pop, eph, ctx.comm, control);
      if (ctx.verbose)
        {
          std::size_t c[6] = {0, 0, 0, 0, 0, 0};
          for (int f : late.fate)
            c[f]++;
          log << "  after " << Progress::format_duration(timer.elapsed()) << ": " << c[1]
              << " still near the binary, " << c[4] << " on heliocentric orbits, " << c[2]
              << " hit Dimorphos, " << c[3] << " hit Didymos, " << c[5]
              << " stopped at the step limit; " << late.total_steps << " steps ("
              << late.total_rejected << " rejected, " << late.total_forced
              << " forced at the minimum step)\n"
              << std::flush;
        }
      return late;
    }

    void
    write_summary(const std::string &path, const EjectaPopulation &pop, std::size_t moved,
                  const EarlyPhaseResult &early, const LatePhaseResult *late)
    {
      const EarlyFates f = count_fates(early);
      JsonObject       j;
      j.add("n_particles", double(pop.size()))
        .add("total_mass_kg", pop.total_mass())
        .add("source", pop.source)
        .add("early_lands", double(f.lands))
        .add("early_escapes", double(f.escapes))
        .add("early_orbits", double(f.orbits))
        .add("launch_points_moved", double(moved));
      if (late)
        {
          double c[6] = {0, 0, 0, 0, 0, 0};
          for (int x : late->fate)
            c[x] += 1;
          j.add("late_near_binary", c[1])
            .add("late_heliocentric", c[4])
            .add("late_hit_dimorphos", c[2])
            .add("late_hit_didymos", c[3])
            .add("late_stopped", c[5])
            .add("late_steps", double(late->total_steps))
            .add("late_rejected_steps", double(late->total_rejected))
            .add("late_forced_steps", double(late->total_forced));
        }
      write_file_atomically(path, j.str());
    }

    /// Rank 0: every result file; then the checkpoint is removed.
    void
    write_outputs(const Settings &st, RunContext &ctx, const EjectaPopulation &pop,
                  std::size_t moved, const BinaryEphemeris &eph, const EarlyPhaseResult &early,
                  const LatePhaseResult *late)
    {
      OutputDirectory &out = ctx.output;
      pop.write(out.file("ejecta_population.h5"));
      write_heights(early, pop, out.file("heights.csv"));
      write_histogram(early, pop, st.early.bin_width, out.file("height_histogram.csv"));
      write_states(out.file("states.h5"), ctx.system, pop, eph, early, late);
      // ParaView: the particles of each phase as a point time series.
      if (!early.snapshot_times.empty())
        write_xdmf_point_series(out.file("states_early.xmf"),
                                early_states_xdmf("states.h5", pop.size(), early.snapshot_times));
      if (late && !late->times.empty())
        write_xdmf_point_series(out.file("states_late.xmf"),
                                late_states_xdmf("states.h5", pop.size(), late->times));
      write_summary(out.file("dispersion_summary.json"), pop, moved, early, late);
      std::error_code ec;
      std::filesystem::remove(out.path(checkpoint_name), ec); // the results are complete
      std::cout << "wrote " << out.directory()
                << "/{states.h5 (+ states_early.xmf, states_late.xmf), heights.csv, "
                   "height_histogram.csv, ejecta_population.h5, dispersion_summary.json}\n";
    }

    void
    run(RunContext &ctx)
    {
      const System          &sys   = ctx.system;
      const Settings         st    = parse(ctx.parameters, sys);
      std::size_t            moved = 0;
      const EjectaPopulation pop   = make_population(st, sys, moved);
      if (ctx.verbose)
        report_population(st, sys, pop, moved);
      // The early phase: Kepler about Dimorphos (seconds; a resumed run
      // computes it again).
      const Progress         early_timer("early phase", 0, false);
      const EarlyPhaseResult early = st.early.run(pop, sys, ctx.comm);
      if (ctx.verbose)
        report_early(early, pop, sys, early_timer.elapsed());
      // The late phase: N-body with the Sun and radiation pressure.
      const BinaryEphemeris eph(sys, st.pole, st.azimuth);
      LatePhaseResult       late;
      if (st.late.enabled)
        late = run_late(st, pop, eph, ctx);
      if (ctx.verbose)
        write_outputs(st, ctx, pop, moved, eph, early, st.late.enabled ? &late : nullptr);
    }
  } // namespace

  void
  FrameEntries::bind(ParameterBinding &b)
  {
    b.number(F + "Pole longitude", pole_longitude, any_number(), "deg",
             "Ecliptic (J2000) longitude of the mutual orbit's pole, "
             "taken as Dimorphos' spin axis (z of the body frame). "
             "Default: the Didymos reference model (ESA/Hera SPICE "
             "kernel, lambda = 310, beta = -84; retrograde).");
    b.number(F + "Pole latitude", pole_latitude, closed(-90, 90), "deg",
             "Ecliptic latitude of the pole.");
    b.number(F + "Orbital velocity azimuth", azimuth, any_number(), "deg",
             "Direction of Dimorphos' orbital velocity at the impact (x "
             "of the body frame, where the impact hemisphere faces: "
             "DART struck nearly head-on), counter-clockwise about the "
             "pole from the projection of the Sun direction onto the "
             "orbital plane. Approximate default: the impact "
             "hemisphere faces about 60 deg from the Sun, as DART's "
             "approach phase angle.");
  }

  void
  declare_parameters(ParameterHandler &prm)
  {
    declare_bound<EjectaEntries>(prm);
    declare_bound<EarlyPhase>(prm);
    declare_bound<LatePhase>(prm);
    declare_bound<CheckpointSettings>(prm);
    declare_bound<FrameEntries>(prm);
  }

  Stage
  make_stage()
  {
    Stage s;
    s.name        = "dispersion";
    s.purpose     = "where the lofted dust goes: exact Kepler motion about "
                    "Dimorphos in the first minutes, then the binary, the Sun "
                    "and radiation pressure for weeks";
    s.parallelism = "MPI over particles (cyclic split; after a resume, of the "
                    "particles its checkpoint does not hold); each particle is "
                    "integrated alone, so results are identical for any "
                    "number of ranks and with or without a resume. One thread "
                    "per rank.";
    s.declare     = declare_parameters;
    check_by(s, [](const Parameters &p, const System &sys, bool inputs) { parse(p, sys, inputs); });
    s.run = run;
    return s;
  }
} // namespace cocoa::dispersion
