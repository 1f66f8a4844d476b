// A small 3-vector for the DEM kernels (no deal.II in the hot code).
#pragma once

#include <cmath>
#include <vector>

namespace cocoa::dem
{
  struct Vec3
  {
    double x = 0, y = 0, z = 0;

    Vec3 &
    operator+=(const Vec3 &b)
    {
      x += b.x;
      y += b.y;
      z += b.z;
      return *this;
    }
    Vec3 &
    operator-=(const Vec3 &b)
    {
      x -= b.x;
      y -= b.y;
      z -= b.z;
      return *this;
    }
    Vec3 &
    operator*=(double s)
    {
      x *= s;
      y *= s;
      z *= s;
      return *this;
    }
  };

  inline Vec3
  operator+(const Vec3 &a, const Vec3 &b)
  {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
  }
  inline Vec3
  operator-(const Vec3 &a, const Vec3 &b)
  {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
  }
  inline Vec3
  operator-(const Vec3 &a)
  {
    return {-a.x, -a.y, -a.z};
  }
  inline Vec3
  operator*(double s, const Vec3 &a)
  {
    return {s * a.x, s * a.y, s * a.z};
  }
  inline double
  dot(const Vec3 &a, const Vec3 &b)
  {
    return a.x * b.x + a.y * b.y + a.z * b.z;
  }
  inline Vec3
  cross(const Vec3 &a, const Vec3 &b)
  {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z,
            a.x * b.y - a.y * b.x};
  }
  inline double
  norm(const Vec3 &a)
  {
    return std::sqrt(dot(a, a));
  }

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
