// The dispersion stage's result files (doc/exchange.md): heights.csv,
// height_histogram.csv and states.h5 (rank 0 writes them).
#pragma once

#include "common/system.h"
#include "dispersion/binary_ephemeris.h"
#include "dispersion/early_phase.h"
#include "dispersion/ejecta_population.h"
#include "dispersion/late_phase.h"

#include <string>

namespace cocoa::dispersion
{
  /// heights.csv: the early phase's heights and fractions at its series times.
  void
  write_heights(const EarlyPhaseResult &e, const EjectaPopulation &pop, const std::string &path);

  /// height_histogram.csv: the heights at the snapshot times in bins of
  /// @p width [m].
  void
  write_histogram(const EarlyPhaseResult &e, const EjectaPopulation &pop, double width,
                  const std::string &path);

  /// states.h5, atomically: the particles, the frame, the early snapshots
  /// and (if @p late) the late phase.
  void
  write_states(const std::string &path, const System &sys, const EjectaPopulation &pop,
               const BinaryEphemeris &eph, const EarlyPhaseResult &early,
               const LatePhaseResult *late);
} // namespace cocoa::dispersion
