// The DEM entries the box and the aggregate share (DEM/Threads, DEM/Grains
// radii, DEM/Contact, the skin, the step's safety factor and steps per
// collision, the packing's seed and file, snapshots, progress, checkpoints):
// declared once (by the box, declare_box), read into either mode's struct by
// the same binding, their defaults here once.
#pragma once

#include "common/parameter_binding.h"
#include "dem/contact_settings.h"

#include <string>

namespace cocoa::dem
{
  /// The shared entries' defaults, used by the box's and the aggregate's
  /// structs alike (the grain contact's are ContactSettings' own).
  namespace shared_default
  {
    constexpr int           threads              = 0;    ///< 0: all cores
    constexpr double        r_min                = 2e-4; ///< [m]
    constexpr double        r_max                = 5e-4; ///< [m]
    constexpr bool          power_law            = false;
    constexpr double        power_index          = -3.5;
    constexpr double        skin                 = 1e-4; ///< [m]
    constexpr double        safety               = 0.2;
    constexpr double        steps_per_collision  = 20;
    constexpr unsigned long seed                 = 1;
    constexpr double        snapshot_interval    = 0;  ///< [s]
    constexpr double        progress_interval    = 10; ///< [s]
    constexpr double        checkpoint_interval  = 0;  ///< [s]
    constexpr bool          packing_only         = false;
    constexpr bool          resume               = true;
    constexpr bool          checkpoint_at_signal = true;
  } // namespace shared_default

  /// The fields of one mode's struct that the shared entries set.
  struct SharedFields
  {
    int             &threads; ///< as given (0: all cores)
    double          &r_min;
    double          &r_max;
    bool            &power_law;
    double          &power_index;
    ContactSettings &contact; ///< the grain-grain entries (not the walls)
    double          &skin;
    double          &safety;
    double          &steps_per_collision;
    unsigned long   &seed;
    std::string     &packing_file;
    bool            &packing_only;
    double          &snapshot_interval;
    double          &progress_interval;
    double          &checkpoint_interval;
    bool            &resume;
    bool            &checkpoint_at_signal;
  };

  /// Bind every shared entry to @p f.
  void
  bind_shared(ParameterBinding &b, const SharedFields &f);

  /// The grain-grain contact entries under DEM/Contact/.
  void
  bind_grain_contact(ParameterBinding &b, ContactSettings &k);

  /// Threads (0: all cores) as a thread count.
  int
  resolved_threads(int threads);
} // namespace cocoa::dem
