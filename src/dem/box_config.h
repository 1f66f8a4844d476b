// Every setting of a DEM box run, read and checked from the .prm before any
// work is done.
#pragma once

#include "common/parameters.h"
#include "common/system.h"
#include "dem/launch_removal.h"
#include "dem/simulation.h"
#include "dem/time_step.h"

#include <string>

namespace cocoa::dem
{
  /// The grain-grain contact entries under @p D + "Contact/" (D = "DEM/"),
  /// checked; shared by the box and the aggregate modes. The wall entries
  /// are left at their defaults.
  ContactSettings
  read_grain_contact(const Parameters &p, const std::string &D);

  struct GrainSettings
  {
    unsigned long count = 3000;
    double        r_min = 2e-4, r_max = 5e-4; ///< [m]
    bool          power_law   = false; ///< else uniform in radius
    double        power_index = -3.5;  ///< n(r) ~ r^index
    double        density     = 3000;  ///< [kg/m^3]
  };

  struct FloorSettings
  {
    bool        table = false; ///< else the sin^2 pulse
    double      amplitude = 1e-3, half_duration = 1e-3, delay = 1e-4;
    bool        return_to_rest = false;
    std::string table_file;
    double      glued_height = 5e-4; ///< grains with centre below are glued [m]
  };

  struct PackingSettings
  {
    unsigned long seed = 1;
    std::string   file;         ///< an existing packing to reuse, or empty
    bool          only = false; ///< stop after making the packing
    double        gravity = 100;           ///< deposition gravity [m/s^2]
    double        stiffness_factor = 0.01; ///< Y during deposition / Y
    double        damping = 2e-6;          ///< A during deposition [s]
    double        drag = 50;               ///< deposition drag [1/s]
    double        threshold = 1e-4;        ///< quiet: KE / (N m g r) below
    double        relax_drag = 200;        ///< relaxation drag [1/s]
    double        relax_threshold = 1e-2;  ///< quiet under the run gravity
    double        max_time = 2;            ///< per phase [s]
  };

  struct OutputSettings
  {
    double       quantile_interval = 1e-5;
    double       snapshot_interval = 0;
    double       hist_min = 1e-4, hist_max = 10;
    unsigned int bins           = 50;
    double       launch_height  = 1e-3;
    double       progress_interval = 10;
  };

  struct BoxConfig
  {
    SimulationSettings sim;
    GrainSettings      grains;
    FloorSettings      floor;
    PackingSettings    packing;
    OutputSettings     output;
    LaunchRemovalSettings removal;
    double             end_time = 3e-3; ///< (the latest end with launch removal) [s]
    double             checkpoint_interval = 0;
    bool               resume = true;
    bool               checkpoint_at_signal = true;
    double             v_max  = 2;
    double             packing_v_max = 2; ///< impact speed of the packing's step [m/s]
    double             safety = 0.2, steps_per_collision = 20;
    TimeStepLimit      limit;
    /// Hash of everything the packing depends on.
    std::string packing_hash;
  };

  /// Declare every DEM entry.
  void
  declare_box(ParameterHandler &prm);

  /// Read and check; InputError names the entry, value, file and line.
  BoxConfig
  read_box(const Parameters &p);
} // namespace cocoa::dem
