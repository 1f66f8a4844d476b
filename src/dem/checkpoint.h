// Checkpoints: the complete state of a box run (grains in their current
// order, contact springs, recorded quantiles and launches, snapshot list),
// written atomically. A checkpoint is taken right after a step and the
// neighbour list is rebuilt at the next step both in the run that wrote it
// and in a run restarted from it, so a restart continues bit for bit.
#pragma once

#include "dem/launch_recorder.h"
#include "dem/launch_removal.h"
#include "dem/quantile_recorder.h"
#include "dem/simulation.h"
#include "dem/snapshot_writer.h"

#include <string>

namespace cocoa::dem
{
  struct RunState
  {
    unsigned long    step = 0;
    double           dt   = 0;
    Particles        grains;
    std::vector<std::uint32_t> spring_ids;
    std::vector<Vec3>          springs;
    QuantileRecorder quantiles;
    std::vector<Launch> launches;
    double           surface = 0;
    double           removal_peak_energy = 0; ///< LaunchRemoval::peak_energy (floor frame) [J]
    std::size_t      removed = 0;             ///< LaunchRemoval::removed
    std::vector<std::pair<double, std::string>> snapshots;
  };

  /// Write the state of @p sim and the recorders to @p path.
  void
  write_checkpoint(const std::string &path, const std::string &run_hash,
                   const Simulation &sim, const QuantileRecorder &q,
                   const LaunchRecorder &l, const SnapshotWriter &s,
                   const LaunchRemoval &r);

  /// Read a checkpoint; returns false if it belongs to another run (hash).
  bool
  read_checkpoint(const std::string &path, const std::string &run_hash,
                  double density, RunState &state);
} // namespace cocoa::dem
