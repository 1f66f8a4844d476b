// The DEM aggregate as a stepper of the common time loop
// (src/common/time_loop.h): two phases of different contact steps (the
// impact phase, then the later phase) and the self-gravity as a slow force
// (self_gravity.h, r-RESPA): each gravity interval of K contact steps is an
// opening half kick, K steps of Simulation::advance in one parallel region,
// the field at the new positions and a closing half kick. The loop's step is
// one contact step and its clock the simulation's; the recorders (after-step
// observers) see each contact step, at the end of an interval before the
// closing kick, which the stepper gives in observed(); progress and
// checkpoints come at the ends of the intervals, after it.
#pragma once

#include "dem/self_gravity.h"
#include "dem/simulation_stepper.h"

#include <array>

namespace cocoa::dem
{
  struct AggregateConfig;

  /// One phase of the time-step schedule.
  struct AggregatePhase
  {
    const char   *name;          ///< "impact" or "later"
    double        dt;            ///< contact step [s]
    unsigned long steps;         ///< contact steps
    unsigned long gravity_every; ///< contact steps per gravity interval
  };

  /// The impact phase (step @p dt_i [s], round(impact duration / dt_i)
  /// steps, at most round(end time / dt_i)) and the later phase (step
  /// @p dt_l [s] to the end time).
  std::array<AggregatePhase, 2>
  aggregate_phases(const AggregateConfig &c, double dt_i, double dt_l);

  class AggregateStepper : public SimulationStepper
  {
  public:
    /// @p sim at the start of a gravity interval, its field held in its
    /// grains.
    AggregateStepper(Simulation &sim, SelfGravity &gravity,
                     const std::array<AggregatePhase, 2> &phases);

    void
    advance_steps(const LoopClock &now, unsigned long n, double dt,
                  const std::function<bool(const LoopClock &)> &step_done) override;

    /// At the end of a gravity interval: the field at the new positions and
    /// the closing half kick.
    void
    observed(const LoopClock &next) override;

    /// True if (contact) step @p step ends a gravity interval (while it is
    /// the current step; the checkpoints and the progress come there).
    bool
    interval_ends_at(unsigned long step) const
    {
      return step == interval_end;
    }

    /// The phase the current interval belongs to.
    const AggregatePhase &
    phase() const
    {
      return phases[current];
    }

  private:
    /// The opening half kick of the interval starting at the current step,
    /// which ends at most at @p last (a change of phase sets its step).
    void
    open_interval(unsigned long last);

    SelfGravity                        &gravity;
    const std::array<AggregatePhase, 2> phases;
    int                                 current      = -1; ///< phase (-1: none yet)
    unsigned long                       interval_end = 0;
    double                              half_kick    = 0; ///< K dt / 2 [s]
  };
} // namespace cocoa::dem
