#include "dem/aggregate_stepper.h"

#include "dem/aggregate_config.h"

#include <algorithm>
#include <cmath>

namespace cocoa::dem
{
  std::array<AggregatePhase, 2>
  aggregate_phases(const AggregateConfig &c, double dt_i, double dt_l)
  {
    const unsigned long n_i =
      dt_i > 0 ? std::min(std::llround(c.impact_duration / dt_i), std::llround(c.end_time / dt_i)) :
                 0;
    const double        t_i = n_i * dt_i;
    const unsigned long n_l =
      static_cast<unsigned long>(std::max(0LL, std::llround((c.end_time - t_i) / dt_l)));
    auto every = [&](double dt) {
      return std::max(1UL, static_cast<unsigned long>(std::llround(c.gravity_interval / dt)));
    };
    return {{{"impact", dt_i, n_i, every(dt_i)}, {"later", dt_l, n_l, every(dt_l)}}};
  }

  AggregateStepper::AggregateStepper(Simulation &sim, SelfGravity &gravity,
                                     const std::array<AggregatePhase, 2> &phases)
    : SimulationStepper(sim)
    , gravity(gravity)
    , phases(phases)
  {}

  void
  AggregateStepper::open_interval(unsigned long last)
  {
    const unsigned long k  = sim.step();
    const int           ph = k < phases[0].steps ? 0 : 1;
    if (ph != current)
      {
        sim.set_step(phases[ph].dt);
        current = ph;
      }
    const AggregatePhase &f         = phases[ph];
    const unsigned long   phase_end = ph == 0 ? f.steps : phases[0].steps + f.steps;
    const unsigned long   m         = std::min({f.gravity_every, phase_end - k, last - k});
    half_kick                       = 0.5 * double(m) * f.dt;
    interval_end                    = k + m;
    gravity.kick(sim.grains(), half_kick);
  }

  void
  AggregateStepper::advance_steps(const LoopClock &, unsigned long n, double,
                                  const std::function<bool(const LoopClock &)> &step_done)
  {
    // The clock is the simulation's (the phases' steps differ). The steps
    // of an interval but its last hand back inside the parallel region; the
    // last after it, so that the field and the closing kick (observed())
    // run on all threads.
    const unsigned long last  = sim.step() + n;
    bool                go_on = true;
    while (go_on && sim.step() < last)
      {
        open_interval(last);
        const unsigned long end = interval_end;
        sim.advance(end - sim.step(), [&](Simulation &s) {
          if (s.step() < end)
            go_on = step_done({s.step(), s.time()});
        });
        // (step_done is false only at the last step, an interval's end)
        if (go_on)
          go_on = step_done({sim.step(), sim.time()});
      }
  }

  void
  AggregateStepper::observed(const LoopClock &next)
  {
    if (next.step != interval_end)
      return;
    gravity.update(sim.grains());
    gravity.kick(sim.grains(), half_kick);
  }
} // namespace cocoa::dem
