// One bin's DEM ensemble (boxes with different packing seeds, coupling/
// dem_members.h) combined into the launch set the ejecta stage uses: each
// member weighted 1/N, so that the bin's lofted fraction (and mass) is the
// members' mean and its launch-speed distribution the members' mean
// distribution (doc/dem.md, "Ensembles"). Pure functions.
#pragma once

#include "coupling/dem_launches.h"

#include <vector>

namespace cocoa::coupling
{
  struct EnsembleLaunches
  {
    /// The members' launches one after another (one member: its own).
    DemLaunches launches;
    /// Per launch of @c launches: the factor on its grain mass that makes
    /// member k's launches carry f_k / N of the total weight, 1 / (N
    /// free_mass_k) [1/kg]; empty for one member (the grain mass alone).
    std::vector<double> launch_scale;
    /// Sum over the launches of grain mass times launch_scale (one member:
    /// its launched mass).
    double weight_total = 0;
    /// The ensemble's statistics: fraction, free and launched mass and the
    /// unrecorded rising fraction the members' means; the grain counts
    /// their sums; the speed and elevation quantiles and the fractions
    /// above the escape speeds of the weighted pooled launches (one member:
    /// its own statistics, unchanged).
    LaunchStatistics statistics;
  };

  /// Combine the members of a bin: @p launches[k] and @p stats[k] (from
  /// launch_statistics) of member k; @p escape_speed, @p system_escape_speed
  /// as for launch_statistics. InputError if the lists are empty or of
  /// different lengths, or the members' grain densities differ.
  EnsembleLaunches
  combine_members(std::vector<DemLaunches> launches, const std::vector<LaunchStatistics> &stats,
                  double escape_speed, double system_escape_speed);
} // namespace cocoa::coupling
