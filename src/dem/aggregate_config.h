// Every setting of a rubble-pile aggregate run (issue 8, `DEM/Mode =
// aggregate`), read and checked from the .prm before any work is done.
//
// Shared with the box: the grain radii (`DEM/Grains`), the contact law
// (`DEM/Contact`), `DEM/Threads`, the skin, `DEM/Time/Safety factor` and
// `Steps per collision`, the packing seed and file, snapshots, progress and
// checkpoints. The body (radius, mass) and the synthetic projectile come from
// the `System` section.
#pragma once

#include "common/constants.h"
#include "common/parameter_binding.h"
#include "common/system.h"
#include "dem/contact_settings.h"
#include "dem/shared_config.h"
#include "dem/time_step.h"
#include "dem/vec3.h"

#include <string>
#include <vector>

namespace cocoa::dem
{
  struct AggregatePackingSettings
  {
    unsigned long seed = shared_default::seed;
    std::string   file;                                ///< an existing packing to reuse, or empty
    bool          only = shared_default::packing_only; ///< stop after making the packing
    double        expected_fraction = 0.55;            ///< packing fraction the cloud is sized for
    double        cloud_fraction    = 0.25;            ///< packing fraction of the initial cloud
    double        gravity_overlap   = 0.01; ///< soft overlap under the central pressure / r_min
    double        drag              = 2e-3; ///< collapse drag [1/s]
    double        relaxation_drag   = 0.02; ///< drag of the stiffening stages [1/s]
    double        stiffening        = 10;   ///< stiffness factor between relaxation stages
    double        threshold         = 1e-3; ///< quiet: KE per grain / (m g r), collapse and stages
    double        final_threshold   = 1e-6; ///< quiet with the real law
    double        max_time          = 2e4;  ///< simulated time per phase [s]
    double        final_time        = 0.5;  ///< longest relaxation with the real law [s]
    unsigned int  gravity_steps     = 10;   ///< steps between gravity updates
  };

  /// The defaults of the entries shared with the box are shared_default's
  /// (dem/shared_config.h) and ContactSettings' own; each other field is
  /// bound to its entry in bind_aggregate.
  struct AggregateConfig
  {
    int requested_threads = shared_default::threads; ///< DEM/Threads (0: all cores)
    int threads           = 1;                       ///< in use
    // Grains
    double r_min       = shared_default::r_min; ///< [m] (DEM/Grains, shared with the box)
    double r_max       = shared_default::r_max; ///< [m]
    bool   power_law   = shared_default::power_law;
    double power_index = shared_default::power_index;
    // Body (System section)
    double radius = 84, mass = 4.83e9, G = constants::G;
    // Contacts: law settings; the linear law's k_n comes from the maximum
    // overlap once the grain density is known (stiffness()).
    ContactSettings contact;
    double          max_overlap    = 0.01; ///< at the projectile speed, / r_min (0: k_n as given)
    double          target_p_speed = 0;    ///< [m/s] of the packed material (0: not used)
    double          p_speed_prefactor         = 1.646; ///< C of v_p = C sqrt(k_n / (rho_g d)) [-]
    double          mean_diameter             = 0;     ///< number-mean grain diameter 2 <r> [m]
    double          skin                      = shared_default::skin; ///< [m]
    double          safety                    = shared_default::safety;
    double          steps_per_collision       = shared_default::steps_per_collision;
    double          later_steps_per_collision = 10;
    // Gravity
    double       theta            = 0.5;
    unsigned int leaf_size        = 16;
    double       gravity_interval = 0.01; ///< [s] between tree evaluations in the run
    // Projectile
    Projectile projectile;
    Vec3       impact_direction;   ///< unit vector, body frame
    double     initial_gap = 0.01; ///< [m]
    // Time
    double end_time = 2.5, impact_duration = 0.2;
    double impact_dt = 0, later_dt = 0; ///< 0: the limit
    double later_v_max        = 5;      ///< [m/s], Hertz limit of the later phase
    double ballistic_distance = 200;    ///< [m] from the centre
    // Receivers and outputs
    double                   receiver_depth = 7, sample_interval = 2e-3;
    double                   rise_low = 1e-4, rise_high = 1e-3, arrival_fraction = 0.05;
    std::vector<double>      section_times{1, 2};
    unsigned int             section_points       = 41;
    double                   section_half_width   = 0; ///< 0: max(cell/2, r_max)
    double                   snapshot_interval    = shared_default::snapshot_interval;
    double                   progress_interval    = shared_default::progress_interval;
    double                   checkpoint_interval  = shared_default::checkpoint_interval;
    bool                     resume               = shared_default::resume;
    bool                     checkpoint_at_signal = shared_default::checkpoint_at_signal;
    AggregatePackingSettings packing;
    /// Hash of everything the packing depends on.
    std::string packing_hash;

    /// Grain density [kg/m^3] for a total grain volume @p volume [m^3].
    double
    density(double volume) const
    {
      return mass / volume;
    }
    /// The contact settings of the run for grain density @p rho: the linear
    /// law's k_n from the target P speed (if target_p_speed > 0):
    /// k_n = rho d (v_p / C)^2 (aggregate_stiffness.h); else from the
    /// maximum-overlap criterion (if max_overlap > 0):
    /// k_n = m* v0^2 / (f r_min)^2, m* the larger reduced mass of
    /// (projectile, largest grain) and (largest grain, largest grain).
    ContactSettings
    contacts_for(double rho) const;
    /// Largest overlap [m] of the projectile hitting the largest grain
    /// head-on at its speed with the linear law of @p rho (0 for Hertz).
    double
    projectile_overlap(double rho) const;
    /// Step limits of the impact and the later phase at grain density @p rho:
    /// time_step_limit() of the grains, and the collision of the projectile
    /// with the smallest grain.
    TimeStepLimit
    impact_limit(double rho) const;
    TimeStepLimit
    later_limit(double rho) const;
    /// The steps in use (the limits where the .prm says 0); RunError if a
    /// step given in the .prm exceeds its limit.
    double
    impact_step(double rho) const;
    double
    later_step(double rho) const;
    /// Density the cloud is made with: mass / (expected fraction x volume).
    double
    expected_density() const;
  };

  /// Bind the aggregate's own entries (DEM/Aggregate/) to their fields of
  /// @p c.
  void
  bind_aggregate(ParameterBinding &b, AggregateConfig &c);
  /// Bind the entries the aggregate shares with the box (declared by the
  /// box) to their fields of @p c.
  void
  bind_aggregate_shared(ParameterBinding &b, AggregateConfig &c);

  /// Declare the aggregate entries (the shared ones are declared by the box).
  void
  declare_aggregate(ParameterHandler &prm);

  /// Read and check; InputError names the entry, value, file and line.
  AggregateConfig
  read_aggregate(const Parameters &p, const System &system);
} // namespace cocoa::dem
