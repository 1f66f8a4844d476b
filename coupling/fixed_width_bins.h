// Theta bins of fixed width for receivers that do not lie on rings (the DEM
// aggregate's near-surface grains, scattered over the surface): the surface
// is cut into bands [k w, (k + 1) w) of the angle theta from the impact
// point, and a band's receivers are those whose theta falls in it (issue 17,
// item 6; doc/pipeline.md, "The floor motion from a DEM aggregate").
#pragma once

#include "coupling/surface_history.h"

#include <string>
#include <vector>

namespace cocoa::coupling
{
  /// The bins [k w, (k + 1) w) for k = 0 .. 180 / w - 1 (the last one
  /// includes 180 deg), each with its centre as theta_deg, its band's area on
  /// the sphere of radius @p radius and the receivers whose theta falls in it
  /// and that are at most @p max_depth deep. @p width must divide 180 deg.
  /// Throws InputError naming @p path, the band and what to change if a bin
  /// has no such receiver (every band of the surface must be represented:
  /// a skipped band would drop its area from the lofted mass).
  std::vector<ThetaBin>
  fixed_width_bins(const std::vector<double> &theta_deg, const std::vector<double> &depth,
                   double max_depth, double width, double radius, const std::string &path);

  /// Whether @p width [deg] divides 180 deg into a whole number of bins.
  bool
  divides_half_circle(double width);
} // namespace cocoa::coupling
