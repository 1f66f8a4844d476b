// The ejecta stage's parameters: its inputs, the regolith layer
// (Coupling/Regolith), the macro-particles and sizes (Coupling/Ejecta),
// cohesion (Coupling/Cohesion) and the crater ejecta (Coupling/Crater
// ejecta); doc/pipeline.md, "dem -> surface".
#pragma once

#include "common/parameters.h"
#include "coupling/ejecta_builder.h"
#include "coupling/ejecta_cohesion.h"
#include "coupling/ejecta_crater.h"

#include <string>

namespace cocoa::coupling
{
  /// The ejecta stage's entries, parsed.
  struct EjectaStageSettings
  {
    std::string    floor_bins, dem_directory;
    RegolithLayer  layer;
    EjectaSettings ejecta;
    Cohesion       cohesion;
    CraterEjecta   crater;
    int            seeds = 1; ///< DEM boxes per bin (coupling/dem_members.h)
  };

  /// Declare the entries above (with Coupling/Crater/Radius and
  /// Coupling/DEM/Seeds per bin, which other stages share).
  void
  declare_ejecta_settings(ParameterHandler &prm);

  /// Parse and check them (InputError naming the entry).
  EjectaStageSettings
  parse_ejecta_settings(const Parameters &p);
} // namespace cocoa::coupling
