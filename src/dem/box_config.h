// Every setting of a DEM box run, read and checked from the .prm before any
// work is done. Each entry is bound to its field once (bind_box,
// common/parameter_binding.h): the field's default is the entry's default.
#pragma once

#include "common/parameter_binding.h"
#include "common/system.h"
#include "dem/launch_removal.h"
#include "dem/shared_config.h"
#include "dem/simulation.h"
#include "dem/time_step.h"

#include <string>

namespace cocoa::dem
{
  /// DEM/Mode.
  enum class DemMode
  {
    box,
    aggregate
  };

  struct GrainSettings
  {
    unsigned long count       = 3000;
    double        r_min       = shared_default::r_min;       ///< [m]
    double        r_max       = shared_default::r_max;       ///< [m]
    bool          power_law   = shared_default::power_law;   ///< else uniform in radius
    double        power_index = shared_default::power_index; ///< n(r) ~ r^index
    double        density     = 3000;                        ///< [kg/m^3]
  };

  /// The box's footprint, lateral boundaries and lid (copied into
  /// BoxConfig::sim.domain, whose own defaults are the unit tests').
  struct BoxSettings
  {
    double lx = 0.01, ly = 0.01; ///< [m]
    bool   periodic   = true;
    bool   lid        = false;
    double lid_height = 0.02; ///< [m]
  };

  struct FloorSettings
  {
    bool        table          = false; ///< else the sin^2 pulse
    double      amplitude      = 1e-3;  ///< [m]
    double      half_duration  = 1e-3;  ///< [s]
    double      delay          = 1e-4;  ///< [s]
    bool        return_to_rest = false;
    std::string table_file;
    double      glued_height = 5e-4; ///< grains with centre below are glued [m]
  };

  struct PackingSettings
  {
    unsigned long seed = shared_default::seed;
    std::string   file; ///< an existing packing to reuse, or empty
    bool          only    = shared_default::packing_only; ///< stop after making the packing
    double        gravity = 100;                          ///< deposition gravity [m/s^2]
    double        stiffness_factor = 0.01;                ///< Y during deposition / Y
    double        damping          = 2e-6;                ///< A during deposition [s]
    double        drag             = 50;                  ///< deposition drag [1/s]
    double        threshold        = 1e-4;                ///< quiet: KE / (N m g r) below
    double        relax_drag       = 200;                 ///< relaxation drag [1/s]
    double        relax_threshold  = 1e-2;                ///< quiet under the run gravity
    double        max_time         = 2;                   ///< per phase [s]
  };

  struct OutputSettings
  {
    double       quantile_interval = 1e-5; ///< [s]
    double       snapshot_interval = shared_default::snapshot_interval;
    double       hist_min = 1e-4, hist_max = 10; ///< [m/s]
    unsigned int bins              = 50;
    double       launch_height     = 1e-3; ///< [m]
    double       ballistic_height  = 0.01; ///< [m] (copied into sim)
    double       progress_interval = shared_default::progress_interval;
  };

  struct BoxConfig
  {
    DemMode            mode              = DemMode::box;
    int                requested_threads = shared_default::threads; ///< DEM/Threads (0: all cores)
    SimulationSettings sim;
    GrainSettings      grains;
    BoxSettings        box;
    FloorSettings      floor;
    PackingSettings    packing;
    OutputSettings     output;
    LaunchRemovalSettings removal;
    double                end_time  = 3e-3; ///< (the latest end with launch removal) [s]
    double                time_step = 0;    ///< as given (0: the limit; sim.dt is in use) [s]
    double                checkpoint_interval  = shared_default::checkpoint_interval;
    bool                  resume               = shared_default::resume;
    bool                  checkpoint_at_signal = shared_default::checkpoint_at_signal;
    double                v_max                = 2; ///< collision speed of the step limit [m/s]
    double                packing_v_max        = 2; ///< impact speed of the packing's step [m/s]
    double                safety               = shared_default::safety;
    double                steps_per_collision  = shared_default::steps_per_collision;
    TimeStepLimit         limit;
    /// Hash of everything the packing depends on.
    std::string packing_hash;
  };

  /// Bind every DEM entry the box reads (the shared ones included) to its
  /// field of @p c.
  void
  bind_box(ParameterBinding &b, BoxConfig &c);

  /// Declare every DEM entry.
  void
  declare_box(ParameterHandler &prm);

  /// Read and check; InputError names the entry, value, file and line.
  BoxConfig
  read_box(const Parameters &p);

  /// DEM/Mode.
  DemMode
  read_mode(const Parameters &p);
} // namespace cocoa::dem
