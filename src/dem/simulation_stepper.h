// What the DEM's steppers of the common time loop share (the box's,
// box_stepper.h, and the aggregate's, aggregate_stepper.h): a Simulation
// advanced in runs of steps in one parallel region each, the observers
// seeing it const, and the neighbour list built anew after a checkpoint.
#pragma once

#include "common/time_loop.h"
#include "dem/simulation.h"

namespace cocoa::dem
{
  class SimulationStepper : public BatchStepper<Simulation>
  {
  public:
    explicit SimulationStepper(Simulation &sim)
      : sim(sim)
    {}

    const Simulation &
    state() const override
    {
      return sim;
    }

    /// After a checkpoint the neighbour list is built anew, as a run resumed
    /// from it builds it, so that both continue alike.
    void
    checkpointed() override
    {
      sim.request_rebuild();
    }

  protected:
    Simulation &sim;
  };
} // namespace cocoa::dem
