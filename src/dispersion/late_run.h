// The late phase's time loop: the stepper (late_stepper.h) with the track
// recorder, the progress line, the checkpoint writer (late_checkpoint.h)
// and the signal stop as its observers, resumed from a checkpoint of the
// same run if there is one.
#pragma once

#include "dispersion/binary_ephemeris.h"
#include "dispersion/ejecta_population.h"
#include "dispersion/late_checkpoint.h"
#include "dispersion/late_phase.h"

#include <mpi.h>

#include <string>

namespace cocoa::dispersion
{
  /// Where and when a stage's late phase checkpoints.
  struct LateRunControl
  {
    std::string        checkpoint; ///< the checkpoint's path; empty: none, no signal polling
    std::string        run_hash;   ///< the run's identity, recorded in the checkpoint
    CheckpointSettings settings;
    bool               verbose = false; ///< this process prints the log lines
  };

  /// The late phase of @p pop on @p comm (collective): particles split
  /// cyclically over the ranks (those a checkpoint holds left out); the
  /// result is complete on every rank and the same for any split, any
  /// number of ranks and any interruption. At a signal (with a checkpoint
  /// path) it writes the checkpoint, if Dispersion/Checkpoint/At signal,
  /// and throws Interrupted.
  LatePhaseResult
  run_late_phase(const LatePhase &phase, const EjectaPopulation &pop, const BinaryEphemeris &eph,
                 MPI_Comm comm, const LateRunControl &control);
} // namespace cocoa::dispersion
