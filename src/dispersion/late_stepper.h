// The late phase as a stepper on the time loop (common/time_loop.h). Its
// particles are independent: each is integrated alone by integrate_particle
// from its launch to the last output time, so that its track does not
// depend on which rank integrates it, nor when. A step is a batch: each
// rank integrates the next particles of its queue until the step's wall
// time is used (at least one particle, if any are left); the ranks then
// agree on whether every queue is empty (the stepper finished), on how many
// particles are done and on the wall time since the last checkpoint. The
// loop's observers (the track recorder, the progress line, the checkpoint
// writer) run after each step, and the signal poll after it.
#pragma once

#include "common/time_loop.h"
#include "dispersion/ejecta_population.h"
#include "dispersion/late_phase.h"

#include <mpi.h>

#include <chrono>
#include <cstddef>
#include <utility>
#include <vector>

namespace cocoa::dispersion
{
  /// What the observers see after a step.
  struct LateBatch
  {
    /// The particles this rank finished in the step, with their tracks.
    std::vector<std::pair<std::size_t, ParticleTrack>> tracks;
    std::size_t done   = 0; ///< particles done on every rank so far (agreed)
    double      t_last = 0; ///< where this rank's last particle ended [s]
  };

  class LateStepper : public Stepper<LateBatch>
  {
  public:
    /// This rank integrates the particles @p queue in its order; @p done
    /// particles were done before (a checkpoint's); a step takes about
    /// @p step_wall seconds of wall time.
    LateStepper(const EjectaPopulation &pop, const BinaryEphemeris &eph,
                const LatePhaseSettings &settings, const std::vector<double> &beta,
                std::vector<std::size_t> queue, std::size_t done, double step_wall, MPI_Comm comm);

    void
    advance(const LoopClock &now, double dt) override;

    const LateBatch &
    state() const override
    {
      return batch;
    }

    bool
    finished() const override
    {
      return all_done;
    }

    /// Restarts the wall clock of wall_since_checkpoint().
    void
    checkpointed() override;

    /// The longest wall time of the ranks since the start or the last
    /// checkpoint, as agreed after the last step [s].
    double
    wall_since_checkpoint() const
    {
      return since_checkpoint;
    }

  private:
    /// Particle @p i from its launch state to the last output time.
    ParticleTrack
    integrate(std::size_t i) const;

    using Clock = std::chrono::steady_clock;
    const EjectaPopulation    &pop;
    const BinaryEphemeris     &eph;
    const LatePhaseSettings   &settings;
    const std::vector<double> &beta;
    std::vector<std::size_t>   queue;
    std::size_t                next = 0;
    double                     step_wall;
    MPI_Comm                   comm;
    LateBatch                  batch;
    bool                       all_done         = false;
    Clock::time_point          last_checkpoint  = Clock::now();
    double                     since_checkpoint = 0;
  };
} // namespace cocoa::dispersion
