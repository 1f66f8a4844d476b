// The entries of the DEM's van der Waals cohesion, DEM/Contact/Cohesion/
// (the force law: dem/cohesion_law.h; doc/dem.md, "Cohesion").
#pragma once

#include "common/parameters.h"
#include "dem/cohesion_law.h"

#include <string>

namespace cocoa::dem
{
  /// Declare the entries under @p D + "Contact/Cohesion/" (D = "DEM/").
  void
  declare_cohesion(ParameterHandler &prm, const std::string &D);

  /// Read and check them; the cutoff gap must leave the neighbour list a
  /// margin: at most half of @p skin, the value of D + "Neighbour search/Skin"
  /// (InputError naming both entries otherwise).
  CohesionSettings
  read_cohesion(const Parameters &p, const std::string &D, double skin);

  /// InputError if the cohesion is switched on: @p mode (the aggregate) has
  /// none.
  void
  refuse_cohesion(const Parameters &p, const std::string &D, const std::string &mode);
} // namespace cocoa::dem
