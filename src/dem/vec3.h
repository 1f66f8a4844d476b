// The DEM's use of the common 3-vector (common/vec3.h): the position-radius
// record of the neighbour loops and the n x 3 layout of its HDF5 data sets.
#pragma once

#include "common/vec3.h"

#include <vector>

namespace cocoa::dem
{
  using cocoa::Vec3;

  /// Position and radius side by side: what the neighbour loops read.
  struct PositionRadius
  {
    double x, y, z, r;
  };
  /// x0, y0, z0, x1, ... (the layout of an n x 3 HDF5 data set).
  inline std::vector<double>
  flatten(const std::vector<Vec3> &a)
  {
    std::vector<double> d(3 * a.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      d[3 * i] = a[i].x, d[3 * i + 1] = a[i].y, d[3 * i + 2] = a[i].z;
    return d;
  }

  /// The inverse of flatten().
  inline std::vector<Vec3>
  unflatten(const std::vector<double> &a)
  {
    std::vector<Vec3> v(a.size() / 3);
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] = {a[3 * i], a[3 * i + 1], a[3 * i + 2]};
    return v;
  }
} // namespace cocoa::dem
