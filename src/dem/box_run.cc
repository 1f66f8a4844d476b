#include "dem/box_run.h"

#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/interrupt.h"
#include "common/progress.h"
#include "common/time_loop.h"
#include "dem/box_stepper.h"
#include "dem/checkpoint.h"
#include "dem/floor_table.h"
#include "dem/launch_recorder.h"
#include "dem/launch_removal.h"
#include "dem/packing.h"
#include "dem/quantile_recorder.h"
#include "dem/sin2_pulse.h"
#include "dem/snapshot_writer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

namespace cocoa::dem
{
  namespace
  {
    /// 99th percentile of z + r of the grains that are not glued [m].
    double
    bed_surface(const Particles &p)
    {
      std::vector<double> top;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.state[i] != GrainState::glued)
          top.push_back(p.xr[i].z + p.xr[i].r);
      if (top.empty())
        return 0;
      const std::size_t k = std::min(top.size() - 1, top.size() * 99 / 100);
      std::nth_element(top.begin(), top.begin() + k, top.end());
      return top[k];
    }

    unsigned long
    steps_of(double interval, double dt)
    {
      return interval > 0 ? std::max(1UL, static_cast<unsigned long>(std::llround(interval / dt))) :
                            0;
    }
    /// The bed's packing: the output folder's own packing.h5 or the given
    /// file if made with these entries, else made here (and written).
    Packing
    obtain_packing(const BoxConfig &c, OutputDirectory &out, bool verbose)
    {
      std::ostream &log = std::cout;
      // The packing: reuse or make. The output folder's own packing.h5, left
      // by a run with other grain, box, contact or packing entries, is made
      // anew (a packing given from elsewhere must match: read_packing).
      namespace fs = std::filesystem;
      std::error_code ec;
      const bool      own_packing =
        !c.packing.file.empty() && fs::equivalent(c.packing.file, out.path("packing.h5"), ec);
      if (own_packing && stored_packing_hash(c.packing.file) != c.packing_hash)
        {
          if (verbose)
            log << "dem: the packing " << c.packing.file << " was made with other entries: "
                << "making it anew" << std::endl;
          fs::remove(c.packing.file);
        }
      Packing packing;
      if (!c.packing.file.empty() && std::filesystem::exists(c.packing.file))
        {
          packing = read_packing(c.packing.file, c.packing_hash, c.grains.density);
          if (own_packing)
            out.file("packing.h5"); // listed, so that a later run replacing it removes it
          if (verbose)
            log << "dem: packing read from " << c.packing.file << std::endl;
        }
      else
        {
          if (verbose && !c.packing.file.empty())
            log << "dem: no packing at '" << c.packing.file
                << "' yet: making it here (written to the output directory)" << std::endl;
          packing = make_packing(c, verbose);
          write_packing(out.file("packing.h5"), packing);
          if (verbose)
            log << "dem: packing made in " << packing.steps << " steps (" << packing.deposition_time
                << " s deposition, " << packing.relaxation_time << " s relaxation); written to "
                << out.path("packing.h5") << std::endl;
        }
      return packing;
    }

    /// The floor's motion: a table (a wave stage's floor pulse) or a sin^2 pulse.
    std::shared_ptr<const FloorMotion>
    make_floor(const BoxConfig &c, bool verbose)
    {
      // The floor drive.
      std::shared_ptr<const FloorMotion> floor;
      if (c.floor.table)
        floor = std::make_shared<FloorTable>(c.floor.table_file);
      else
        floor = std::make_shared<Sin2Pulse>(c.floor.amplitude, c.floor.half_duration, c.floor.delay,
                                            c.floor.return_to_rest);
      if (verbose)
        std::cout << "dem: floor " << floor->describe() << std::endl;
      return floor;
    }

    /// Summed in ascending order of the values, not in storage order: a box
    /// resumed from a checkpoint stores its grains in the order of its last
    /// neighbour-list sort, and the bed mass (hence every lofted mass after
    /// it) must not depend on that in the last bits.
    double
    sum_in_ascending_order(std::vector<double> values)
    {
      std::sort(values.begin(), values.end());
      double sum = 0;
      for (double v : values)
        sum += v;
      return sum;
    }

    /// The last lines of a box's log: steps, launches, rates, memory.
    void
    report_done(const Simulation &sim, const LaunchRecorder &launches, const System &system,
                unsigned long start_step, double loop_wall, double wall, double cpu)
    {
      std::ostream &log   = std::cout;
      const double  dt    = sim.config().dt;
      const double  steps = double(sim.step() - start_step);
      const double  rate  = steps * double(sim.grains().size()) / std::max(1e-9, loop_wall);
      log << "dem: done: " << sim.step() << " steps of " << dt << " s, "
          << sim.neighbours().n_builds() << " list builds, " << launches.launches.size()
          << " grains launched; of these " << 100 * launches.fraction_above(system.escape_speed())
          << " % faster than Dimorphos' escape speed " << system.escape_speed() << " m/s and "
          << 100 * launches.fraction_above(system.system_escape_speed())
          << " % faster than the binary's " << system.system_escape_speed() << " m/s\n"
          << "dem: wall time " << Progress::format_duration(wall) << ", " << rate / 1e6
          << " million particle-steps/s; processor time of the "
          << "stepping loop " << cpu << " s (all threads), "
          << steps * double(sim.grains().size()) / std::max(1e-9, cpu) / 1e6
          << " million particle-steps per processor-second\n";
      const double bytes = sim.grains().memory_bytes() + sim.neighbours().memory_bytes();
      log << "dem: memory of grains and neighbour list " << bytes / 1048576.0 << " MiB ("
          << bytes / sim.grains().size() << " bytes/grain, "
          << double(sim.neighbours().neighbour.size()) / sim.grains().size() << " list pairs/grain)"
          << std::endl;
    }
    /// Processor time of a box's stepping (all threads) and its wall time [s].
    struct SteppingTimes
    {
      double cpu, wall;
    };

    /// The box's time loop from @p start_step to the end time or the launch
    /// removal's end: BoxStepper with the quantiles, snapshots, checkpoints,
    /// signal stop and progress as observers.
    SteppingTimes
    step_box(const BoxConfig &c, OutputDirectory &out, const std::string &checkpoint,
             Simulation &sim, LaunchRecorder &launches, LaunchRemoval &removal,
             const FloorMotion &floor_motion, QuantileRecorder &quantiles,
             SnapshotWriter &snapshots, unsigned long start_step, bool verbose)
    {
      const double         dt    = c.sim.dt;
      const unsigned long  total = static_cast<unsigned long>(std::llround(c.end_time / dt));
      const unsigned long  nr    = c.removal.enabled ? steps_of(c.removal.check_interval, dt) : 0;
      BoxStepper           stepper(sim, launches, removal, floor_motion, nr);
      TimeLoop<Simulation> loop(total, dt);
      loop.after_step(Schedule::every(steps_of(c.output.quantile_interval, dt)),
                      [&](const LoopClock &, const Simulation &s) { quantiles.record(s); });
      const Schedule snapshot_steps = Schedule::every(steps_of(c.output.snapshot_interval, dt));
      loop.after_step(
        Schedule::when([=](unsigned long k) { return k < total && snapshot_steps.due(k); }),
        [&](const LoopClock &, const Simulation &s) {
          snapshots.write(out, s.grains(), s.time());
        });
      // Checkpoints after everything of a step (a box whose launch removal
      // just ended it completes instead), periodic and at a signal.
      auto write = [&](const LoopClock &, const Simulation &s) {
        write_checkpoint(checkpoint, out.parameter_hash(), s, quantiles, launches, snapshots,
                         removal);
      };
      loop.checkpoint(Schedule::every(steps_of(c.checkpoint_interval, dt)),
                      c.checkpoint_at_signal && c.resume, write);
      loop.interrupt(interrupt_signal, [&](int, const LoopClock &) {
        stop_at_signal(sim, "the DEM box", checkpoint, c.checkpoint_at_signal && c.resume);
      });
      Progress progress("dem", total, verbose, c.output.progress_interval, start_step);
      loop.progress(
        progress,
        [&](const Simulation &s) {
          std::ostringstream os;
          os << "floor " << s.floor_height() << " m, launched " << launches.launches.size()
             << ", list builds " << s.neighbours().n_builds();
          return os.str();
        },
        Schedule::every(64).or_at(total));
      const std::clock_t cpu0 = std::clock();
      loop.run(stepper, start_step);
      const bool          ended = stepper.finished();
      const SteppingTimes times = {double(std::clock() - cpu0) / CLOCKS_PER_SEC,
                                   progress.elapsed()};
      if (sim.step() % steps_of(c.output.quantile_interval, dt) != 0)
        quantiles.record(sim);
      if (verbose && c.removal.enabled)
        std::cout << "dem: launch removal: " << removal.removed << " grains taken out of the bed; "
                  << (ended ? "the run ended at t = " : "the run reached its end time t = ")
                  << sim.time() << " s, the bed's kinetic energy in the floor's frame "
                  << removal.last_energy << " J against its peak " << removal.peak_energy << " J ("
                  << (removal.peak_energy > 0 ? removal.last_energy / removal.peak_energy : 0)
                  << "; the end fraction is " << c.removal.energy_fraction << ")" << std::endl;

      return times;
    }

    /// Where the box's stepping starts: a checkpoint's state (if resuming)
    /// or the packing with its lowest grains glued to the floor.
    struct BoxStart
    {
      bool          resumed = false;
      RunState      state; ///< the checkpoint's (resumed)
      Particles     grains;
      double        surface    = 0; ///< bed surface [m]
      unsigned long start_step = 0;
    };

    BoxStart
    box_start(const BoxConfig &c, const Packing &packing, OutputDirectory &out,
              const std::string &checkpoint, QuantileRecorder &quantiles, SnapshotWriter &snapshots,
              bool verbose)
    {
      BoxStart s;
      s.resumed = c.resume && std::filesystem::exists(checkpoint) &&
                  read_checkpoint(checkpoint, out.parameter_hash(), c.grains.density, s.state);
      if (s.resumed)
        {
          s.grains          = std::move(s.state.grains);
          s.surface         = s.state.surface;
          s.start_step      = s.state.step;
          quantiles         = s.state.quantiles;
          snapshots.written = s.state.snapshots;
          for (auto &w : snapshots.written)
            out.file(w.second);
          if (verbose)
            std::cout << "dem: resuming from " << checkpoint << " at step " << s.start_step
                      << " (t = " << s.start_step * c.sim.dt << " s)" << std::endl;
          return s;
        }
      s.grains = packing.grains;
      for (std::size_t i = 0; i < s.grains.size(); ++i)
        if (s.grains.xr[i].z < c.floor.glued_height)
          {
            s.grains.state[i]  = GrainState::glued;
            s.grains.anchor[i] = {s.grains.xr[i].x, s.grains.xr[i].y, s.grains.xr[i].z};
          }
      s.surface = bed_surface(s.grains);
      return s;
    }

    /// The bed's mass [kg], reported; RunError if a moving floor has no
    /// glued grain.
    double
    bed_mass(const BoxConfig &c, const BoxStart &s, bool verbose)
    {
      std::size_t n_glued = 0;
      for (std::size_t i = 0; i < s.grains.size(); ++i)
        n_glued += s.grains.state[i] == GrainState::glued;
      const double mass = sum_in_ascending_order(s.grains.mass);
      if (verbose)
        std::cout << "dem: " << s.grains.size() << " grains (" << n_glued
                  << " glued to the floor), bed surface at " << s.surface << " m, bed mass " << mass
                  << " kg" << std::endl;
      if (n_glued == 0 && c.floor.amplitude > 0)
        throw RunError("No grain lies below 'DEM/Floor/Glued layer height' = " +
                       std::to_string(c.floor.glued_height) + " m: nothing is glued to the floor.");
      return mass;
    }

    /// The resumed run's recorders and springs from the checkpoint, or the
    /// first step's forces, quantiles and snapshot.
    void
    prepare_stepping(const BoxStart &s, const Packing &packing, OutputDirectory &out,
                     Simulation &sim, LaunchRecorder &launches, LaunchRemoval &removal,
                     QuantileRecorder &quantiles, SnapshotWriter &snapshots)
    {
      if (s.resumed)
        {
          launches.launches   = s.state.launches;
          removal.peak_energy = s.state.removal_peak_energy;
          removal.removed     = s.state.removed;
          sim.neighbours().set_pending_springs(s.state.spring_ids, s.state.springs);
          sim.mark_forces_current();
          return;
        }
      sim.neighbours().set_pending_springs(packing.spring_ids, packing.springs);
      sim.refresh();
      quantiles.record(sim);
      snapshots.write(out, sim.grains(), 0);
    }
  } // namespace

  void
  run_box(const BoxConfig &c, const System &system, OutputDirectory &out, bool verbose)
  {
    using clock      = std::chrono::steady_clock;
    const auto wall0 = clock::now();
    if (verbose)
      std::cout << "dem: " << c.limit.describe() << "; step in use " << c.sim.dt << " s; "
                << c.sim.threads << " thread(s)" << std::endl;
    const Packing packing = obtain_packing(c, out, verbose);
    if (c.packing.only)
      return;
    const std::shared_ptr<const FloorMotion> floor = make_floor(c, verbose);
    QuantileRecorder                         quantiles;
    SnapshotWriter                           snapshots;
    const std::string                        checkpoint = out.file("checkpoint.h5");
    BoxStart     start = box_start(c, packing, out, checkpoint, quantiles, snapshots, verbose);
    const double mass  = bed_mass(c, start, verbose);
    // Ballistic flight starts 'Ballistic height' above the bed surface.
    SimulationSettings run_settings = c.sim;
    run_settings.ballistic_height   = start.surface + c.sim.ballistic_height;
    run_settings.launch_height      = start.surface + c.output.launch_height;
    Simulation     sim(std::move(start.grains), run_settings, floor, 0, start.start_step);
    LaunchRecorder launches(start.surface, c.output.launch_height);
    LaunchRemoval  removal(c.removal, -c.sim.gravity.z);
    prepare_stepping(start, packing, out, sim, launches, removal, quantiles, snapshots);
    const SteppingTimes times = step_box(c, out, checkpoint, sim, launches, removal, *floor,
                                         quantiles, snapshots, start.start_step, verbose);
    require_finite_velocities(sim);
    snapshots.write(out, sim.grains(), sim.time());
    quantiles.write(out.file("quantiles.csv"));
    launches.write(out.file("launches.h5"), system, c.output.hist_min, c.output.hist_max,
                   c.output.bins, sim.grains().size(), mass, c.sim.domain.lx * c.sim.domain.ly);
    write_final_state(out.file("final_state.h5"), sim.grains(), sim.time());
    const double wall = std::chrono::duration<double>(clock::now() - wall0).count();
    if (verbose)
      report_done(sim, launches, system, start.start_step, times.wall, wall, times.cpu);
  }
} // namespace cocoa::dem
