// The DEM box as a stepper of the common time loop (src/common/time_loop.h):
// Simulation::advance in runs of steps up to the next launch-removal check
// (one parallel region per run), the launch recorder fed after every step
// and the launch removal applied at its checks, whose end criterion ends
// the run. The observers (quantiles, snapshots, checkpoints, progress) see
// the Simulation const.
#pragma once

#include "common/time_loop.h"
#include "dem/floor_motion.h"
#include "dem/launch_recorder.h"
#include "dem/launch_removal.h"
#include "dem/simulation.h"

namespace cocoa::dem
{
  class BoxStepper : public BatchStepper<Simulation>
  {
  public:
    /// @p check_every: steps between launch-removal checks (0: no removal).
    BoxStepper(Simulation &sim, LaunchRecorder &launches, LaunchRemoval &removal,
               const FloorMotion &floor, unsigned long check_every);

    void
    advance_steps(const LoopClock &now, unsigned long n, double dt,
                  const std::function<bool(const LoopClock &)> &step_done) override;

    const Simulation &
    state() const override
    {
      return sim;
    }

    /// The launch removal's end criterion held at its last check.
    bool
    finished() const override
    {
      return ended;
    }

    /// After a checkpoint the neighbour list is built anew, as a run resumed
    /// from it builds it, so that both continue alike.
    void
    checkpointed() override;

  private:
    Simulation         &sim;
    LaunchRecorder     &launches;
    LaunchRemoval      &removal;
    const FloorMotion  &floor;
    const unsigned long check_every;
    bool                ended = false;
  };
} // namespace cocoa::dem
