// The floor stage's parameters (Coupling/Floor): where the floor motion
// comes from, how its main pulse is windowed and tabulated, and the boxes'
// gravity (doc/pipeline.md, "wave -> dem").
#pragma once

#include "common/parameters.h"
#include "coupling/floor_pulse.h"

#include <string>

namespace cocoa::coupling
{
  /// The section of the floor stage's entries.
  inline const std::string floor_section = "Coupling/Floor/";

  /// Coupling/Floor, parsed.
  struct FloorSettings
  {
    std::string history;
    /// Coupling/Floor/Source = aggregate: the aggregate run's folder, the
    /// width of its bins [deg]; max_depth is then the aggregate's entry.
    bool                aggregate = false;
    std::string         aggregate_run;
    double              bin_width = 10;
    double              max_depth = 1;
    unsigned int        stride    = 1;
    PulseWindowSettings window;
    double              interval = 1e-4, delay = 1e-3;
    bool                local_gravity  = true;
    double              gravity        = 0;
    bool                exclude_crater = true;
    double              crater_radius  = 15; ///< [m]
  };

  /// Declare Coupling/Floor (and Coupling/Crater/Radius).
  void
  declare_floor_settings(ParameterHandler &prm);

  /// Parse and check the entries declared above (InputError naming the entry).
  FloorSettings
  parse_floor_settings(const Parameters &p);
} // namespace cocoa::coupling
