#include "dem/box_stepper.h"

#include <algorithm>

namespace cocoa::dem
{
  BoxStepper::BoxStepper(Simulation &sim, LaunchRecorder &launches, LaunchRemoval &removal,
                         const FloorMotion &floor, unsigned long check_every)
    : SimulationStepper(sim)
    , launches(launches)
    , removal(removal)
    , floor(floor)
    , check_every(check_every)
  {}

  void
  BoxStepper::advance_steps(const LoopClock &, unsigned long n, double,
                            const std::function<bool(const LoopClock &)> &step_done)
  {
    // With launch removal, in runs of steps up to the next check, so that
    // the run can end there. The clock is the simulation's.
    const unsigned long last  = sim.step() + n;
    bool                go_on = true;
    while (last > sim.step() && !ended && go_on)
      {
        const unsigned long k = sim.step();
        const unsigned long m =
          check_every ? std::min(last - k, check_every - k % check_every) : last - k;
        sim.advance(m, [&](Simulation &s) {
          launches.update(s);
          const unsigned long step = s.step();
          if (check_every && step % check_every == 0)
            {
              removal.apply(s, launches, floor);
              ended = removal.finished(s, floor);
            }
          // (false only at the last step or once ended: the end of this run of steps)
          go_on = step_done({step, s.time()});
        });
      }
  }
} // namespace cocoa::dem
