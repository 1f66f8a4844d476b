#include "dispersion/late_run.h"

#include "common/error.h"
#include "common/interrupt.h"
#include "common/progress.h"
#include "common/time_loop.h"
#include "dispersion/late_stepper.h"
#include "dispersion/late_tracks.h"
#include "dispersion/radiation_pressure.h"

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>

namespace cocoa::dispersion
{
  namespace
  {
    using dealii::Utilities::MPI::n_mpi_processes;
    using dealii::Utilities::MPI::this_mpi_process;

    /// Rank 0's message (empty: none), thrown on every rank as @p E.
    template <class E>
    void
    throw_from_root(std::string message, MPI_Comm comm)
    {
      unsigned long n = message.size();
      MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, 0, comm);
      if (n == 0)
        return;
      message.resize(n);
      MPI_Bcast(message.data(), int(n), MPI_CHAR, 0, comm);
      throw E(message);
    }

    /// The particles this run's checkpoint holds, loaded into @p tracks on
    /// rank 0 (collective; every rank gets their ids).
    std::vector<double>
    resume(const LateRunControl &c, std::size_t n, std::size_t nt, LateTracks &tracks,
           MPI_Comm comm)
    {
      std::vector<double> ids;
      if (c.checkpoint.empty() || !c.settings.resume)
        return ids;
      DoneTracks  done;
      std::string error, why;
      bool        found = false;
      if (this_mpi_process(comm) == 0)
        try
          {
            found = read_checkpoint(c.checkpoint, c.run_hash, n, nt, done, why);
          }
        catch (const std::exception &e)
          {
            error = e.what();
          }
      throw_from_root<InputError>(error, comm);
      if (found)
        {
          tracks.load(done);
          ids = done.ids;
        }
      unsigned long m = ids.size();
      MPI_Bcast(&m, 1, MPI_UNSIGNED_LONG, 0, comm);
      ids.resize(m);
      MPI_Bcast(ids.data(), int(m), MPI_DOUBLE, 0, comm);
      if (c.verbose && found)
        std::cout << "dispersion: resuming the late phase from " << c.checkpoint << ": " << m
                  << " of " << n << " particles done" << std::endl;
      else if (c.verbose && why.find("another run") != std::string::npos)
        std::cout << "dispersion: " << why << std::endl;
      return ids;
    }

    /// This rank's share of the particles not in @p done (increasing):
    /// every size-th, from the rank's own index.
    std::vector<std::size_t>
    queue_of(std::size_t n, const std::vector<double> &done, MPI_Comm comm)
    {
      std::vector<std::size_t> left, mine;
      std::size_t              j = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (j < done.size() && std::size_t(done[j]) == i)
          ++j;
        else
          left.push_back(i);
      const std::size_t size = n_mpi_processes(comm);
      for (std::size_t k = this_mpi_process(comm); k < left.size(); k += size)
        mine.push_back(left[k]);
      return mine;
    }

    /// The checkpoint writer (collective): the tracks so far to rank 0,
    /// which writes them.
    void
    write_done(const LateRunControl &c, const LateTracks &tracks, MPI_Comm comm)
    {
      const auto       start = std::chrono::steady_clock::now();
      const DoneTracks done  = tracks.done_on_root(comm);
      std::string      error;
      if (this_mpi_process(comm) == 0)
        try
          {
            write_checkpoint(c.checkpoint, c.run_hash, done);
          }
        catch (const std::exception &e)
          {
            error = "Writing the dispersion checkpoint '" + c.checkpoint + "' failed: " + e.what();
          }
      throw_from_root<RunError>(error, comm);
      if (c.verbose)
        std::cout << "dispersion: checkpoint of " << done.ids.size() << " of " << done.n_particles
                  << " particles written to " << c.checkpoint << " in "
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
                  << " s" << std::endl;
    }

    /// The observers: the tracks recorded, the progress line, the checkpoint
    /// (at its interval and at a signal) and the stop at a signal.
    void
    observe(TimeLoop<LateBatch> &loop, const LateStepper &stepper, LateTracks &tracks,
            Progress &progress, const LateRunControl &c, std::size_t n, MPI_Comm comm)
    {
      loop.after_step(
        Schedule::every(1),
        [&tracks](const LoopClock &, const LateBatch &b) {
          for (const auto &[i, track] : b.tracks)
            tracks.record(i, track);
        },
        "track recorder");
      const std::string extra =
        "(of " + std::to_string(n) + " on " + std::to_string(n_mpi_processes(comm)) + " rank(s))";
      loop.after_step(
        Schedule::every(1),
        [&progress, extra](const LoopClock &, const LateBatch &b) {
          // t: where rank 0's last particle ended (collision, switch or the
          // last output time).
          progress.update(b.done, b.t_last, extra);
        },
        "progress");
      if (c.checkpoint.empty())
        return;
      const double interval = c.settings.interval;
      loop.checkpoint(
        Schedule::when([&stepper, interval](unsigned long) {
          return interval > 0 && stepper.wall_since_checkpoint() >= interval;
        }),
        c.settings.at_signal,
        [&c, &tracks, comm](const LoopClock &, const LateBatch &) { write_done(c, tracks, comm); });
      loop.interrupt(
        [comm] { return agreed_interrupt_signal(comm); },
        [&c, &stepper, n](int, const LoopClock &) {
          throw_if_interrupted(
            "the dispersion stage stopped in its late phase after " +
            std::to_string(stepper.state().done) + " of " + std::to_string(n) + " particles; " +
            (c.settings.at_signal ?
               "checkpoint written to " + c.checkpoint + ": rerun the same command to continue" :
               std::string("no checkpoint written at the signal "
                           "(Dispersion/Checkpoint/At signal = false): a rerun "
                           "continues from the last periodic checkpoint, if any")));
        });
    }
  } // namespace

  LatePhaseResult
  run_late_phase(const LatePhase &phase, const EjectaPopulation &pop, const BinaryEphemeris &eph,
                 MPI_Comm comm, const LateRunControl &c)
  {
    const LatePhaseSettings &set = phase.settings;
    const std::size_t        n = pop.size(), nt = set.output_times.size();
    std::vector<double>      beta(n);
    for (std::size_t i = 0; i < n; ++i)
      beta[i] = radiation_pressure_beta(set.C_pr, set.Q_pr, pop.grain_density, pop.radius[i]);
    LateTracks                     tracks(n, nt);
    const std::vector<double>      done  = resume(c, n, nt, tracks, comm);
    const std::vector<std::size_t> queue = queue_of(n, done, comm);
    const std::size_t              size  = n_mpi_processes(comm);
    const std::size_t              left  = n - done.size();
    // A batch: a second of wall time, or the checkpoint interval if shorter.
    const double step_wall = c.settings.interval > 0 ? std::min(1.0, c.settings.interval) : 1.0;
    LateStepper  stepper(pop, eph, set, beta, queue, done.size(), step_wall, comm);
    // At most as many batches as the longest queue has particles.
    TimeLoop<LateBatch> loop(std::max<std::size_t>(1, (left + size - 1) / size), 1.0);
    Progress            progress("late phase", n, c.verbose, 10.0, done.size());
    observe(loop, stepper, tracks, progress, c, n, comm);
    std::unique_ptr<InterruptPolling> polling;
    if (!c.checkpoint.empty())
      polling = std::make_unique<InterruptPolling>();
    if (left > 0)
      loop.run(stepper);
    polling.reset();
    return tracks.result(set.output_times, beta, eph, comm);
  }
} // namespace cocoa::dispersion
