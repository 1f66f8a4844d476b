// The DEM box as a stepper of the common time loop (src/common/time_loop.h):
// Simulation::advance in runs of steps up to the next launch-removal check
// (one parallel region per run), the launch recorder fed after every step
// and the launch removal applied at its checks, whose end criterion ends
// the run. The observers (quantiles, snapshots, checkpoints, progress) see
// the Simulation const.
#pragma once

#include "dem/floor_motion.h"
#include "dem/launch_recorder.h"
#include "dem/launch_removal.h"
#include "dem/simulation_stepper.h"

namespace cocoa::dem
{
  class BoxStepper : public SimulationStepper
  {
  public:
    /// @p check_every: steps between launch-removal checks (0: no removal).
    BoxStepper(Simulation &sim, LaunchRecorder &launches, LaunchRemoval &removal,
               const FloorMotion &floor, unsigned long check_every);

    void
    advance_steps(const LoopClock &now, unsigned long n, double dt,
                  const std::function<bool(const LoopClock &)> &step_done) override;

    /// The launch removal's end criterion held at its last check.
    bool
    finished() const override
    {
      return ended;
    }

  private:
    LaunchRecorder     &launches;
    LaunchRemoval      &removal;
    const FloorMotion  &floor;
    const unsigned long check_every;
    bool                ended = false;
  };
} // namespace cocoa::dem
