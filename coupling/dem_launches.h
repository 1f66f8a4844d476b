// What one DEM box tells the coupling (doc/exchange.md, dem -> coupling):
// its launches.h5 and the bed of its final_state.h5, read with checks, and
// the launch statistics of the box (fraction of the bed lofted, launch
// speeds and directions). Pure functions apart from the readers.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace cocoa::coupling
{
  using Vector = std::array<double, 3>;

  /// launches.h5 of a DEM box.
  struct DemLaunches
  {
    std::string         path;
    std::vector<double> radius, time, grain_id;
    std::vector<Vector> position, velocity; ///< box frame, z up
    double              n_grains = 0, bed_mass = 0, footprint = 0;

    std::size_t
    size() const
    {
      return radius.size();
    }
    /// InputError naming the file and the dataset or attribute on a missing
    /// dataset, inconsistent shapes, n_launched != rows, non-finite values,
    /// non-positive radii or grain numbers outside 0..n_grains-1.
    static DemLaunches
    read(const std::string &path);
  };

  /// The grains of final_state.h5 (ordered by grain number).
  struct DemBed
  {
    std::string         path;
    std::vector<double> radius, state; ///< state: 0 free, 1 glued, 2 ballistic
    std::vector<Vector> velocity;
    static DemBed
    read(const std::string &path);
  };

  /// Launch statistics of one box, by mass.
  struct LaunchStatistics
  {
    double      density = 0;         ///< grain density [kg/m^3] (bed mass / grain volume)
    double      free_mass = 0;       ///< grains not glued to the floor [kg]
    double      launched_mass = 0;   ///< [kg]
    double      fraction = 0;        ///< launched / free mass
    std::size_t n_grains = 0, n_glued = 0, n_launched = 0;
    double      speed_p10 = 0, speed_p50 = 0, speed_p90 = 0; ///< launch speed quantiles [m/s]
    double      elevation_p10 = 0, elevation_p50 = 0, elevation_p90 = 0; ///< above the horizontal [deg]
    double      fraction_above_escape = 0, fraction_above_system_escape = 0; ///< of launched mass
    /// Free grains not recorded as launched that rise at the end of the run
    /// faster than @p rising_speed relative to the floor (which moves at
    /// @p floor_velocity then: a held truncated pulse): their mass / free
    /// mass (a diagnostic of the launch criterion; small when the run was
    /// long enough).
    double unrecorded_rising_fraction = 0;
  };

  /// Quantile @p q of values weighted by @p w (the smallest value whose
  /// cumulative weight reaches q of the total; NaN if empty).
  double
  weighted_quantile(std::vector<double> values, std::vector<double> w, double q);

  /// The 10th, 50th and 90th percentiles of launch speed and elevation in
  /// @p s, weighted by @p w (a box's grain masses, or an ensemble's weights).
  void
  set_launch_quantiles(LaunchStatistics &s, const std::vector<double> &speed,
                       const std::vector<double> &elevation, const std::vector<double> &w);

  LaunchStatistics
  launch_statistics(const DemLaunches &l,
                    const DemBed &     bed,
                    double             escape_speed,
                    double             system_escape_speed,
                    double             rising_speed,
                    double             floor_velocity);
} // namespace cocoa::coupling
