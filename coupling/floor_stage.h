// The coupling stage "floor" (wave -> dem): for every theta bin, the
// representative floor motion (pointwise median of the radial velocity of
// the bin's near-surface receivers), windowed around its main pulse, as the
// DEM's floor table, with the local gravity; bins too weakly shaken to loft
// anything are marked to be skipped (doc/pipeline.md).
#pragma once

#include "common/application.h"

#include <string>
#include <vector>

namespace cocoa::coupling
{
  /// What the DEM step needs of one bin (a row of floor_bins.csv).
  struct FloorBin
  {
    double theta_deg = 0, lo_deg = 0, hi_deg = 0, area_m2 = 0;
    double gravity      = 0;                 ///< normal gravity used [m/s^2]
    double window_start = 0, window_end = 0; ///< in the wave's time [s]
    double delay                     = 0;    ///< the table's rest before the window [s]
    double peak_velocity             = 0;    ///< largest outward floor velocity [m/s]
    double peak_outward_acceleration = 0, peak_inward_acceleration = 0; ///< [m/s^2]
    double lowest_displacement = 0, final_displacement = 0;             ///< [m]
    double final_velocity =
      0; ///< the table's last velocity (0 unless a held truncated pulse) [m/s]
    bool truncated = false, run_dem = false;
    /// Fraction of the bin's area inside the crater (excavated, not
    /// lofted; coupling/crater_zone.h) [-]
    double crater_fraction = 0;

    /// "theta_030.0": the bin's file and folder name.
    std::string
    name() const;
  };

  /// Read floor_bins.csv with checks (InputError naming the file and row).
  std::vector<FloorBin>
  read_floor_bins(const std::string &path);

  Stage
  make_floor_stage();
} // namespace cocoa::coupling
