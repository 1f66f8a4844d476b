// What the DEM's steppers of the common time loop share (the box's,
// box_stepper.h, and the aggregate's, aggregate_stepper.h): a Simulation
// advanced in runs of steps in one parallel region each, the observers
// seeing it const, the neighbour list built anew after a checkpoint, and
// the stop at a signal.
#pragma once

#include "common/interrupt.h"
#include "common/time_loop.h"
#include "dem/simulation.h"

#include <string>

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

  /// At a signal (after the loop wrote the checkpoint, if @p written: DEM/
  /// Checkpoint/At signal and Resume allow it): throw Interrupted saying
  /// where @p run ("the DEM box", "the DEM aggregate") stopped and how to go
  /// on.
  inline void
  stop_at_signal(const Simulation &s, const std::string &run, const std::string &checkpoint,
                 bool written)
  {
    std::string what = run + " stopped after step " + std::to_string(s.step()) +
                       " (t = " + std::to_string(s.time()) + " s); ";
    if (written)
      what += "checkpoint written to " + checkpoint + ": rerun the same command to continue";
    else
      what += "no checkpoint written at the signal (DEM/Checkpoint/At signal = false): a "
              "rerun continues from the last periodic checkpoint, if any";
    throw_if_interrupted(what);
  }
} // namespace cocoa::dem
