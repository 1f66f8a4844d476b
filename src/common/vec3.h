// The one 3-vector of doubles of cocoa's kernels (DEM, dispersion,
// photometry, coupling): no deal.II in the hot code. Plain arithmetic, so
// that every operation rounds as the component-wise formula does.
#pragma once

#include <array>
#include <cmath>

namespace cocoa
{
  struct Vec3
  {
    double x = 0, y = 0, z = 0;

    constexpr Vec3() = default;
    constexpr Vec3(double x, double y, double z)
      : x(x)
      , y(y)
      , z(z)
    {}
    explicit Vec3(const std::array<double, 3> &a)
      : x(a[0])
      , y(a[1])
      , z(a[2])
    {}

    double &
    operator[](int i)
    {
      return i == 0 ? x : (i == 1 ? y : z);
    }
    double
    operator[](int i) const
    {
      return i == 0 ? x : (i == 1 ? y : z);
    }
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
  operator+(Vec3 a, const Vec3 &b)
  {
    return a += b;
  }
  inline Vec3
  operator-(Vec3 a, const Vec3 &b)
  {
    return a -= b;
  }
  inline Vec3
  operator-(const Vec3 &a)
  {
    return {-a.x, -a.y, -a.z};
  }
  inline Vec3
  operator*(double s, Vec3 a)
  {
    return a *= s;
  }
  inline Vec3
  operator*(Vec3 a, double s)
  {
    return a *= s;
  }
  inline Vec3
  operator/(Vec3 a, double s)
  {
    return a *= 1.0 / s;
  }
  inline double
  dot(const Vec3 &a, const Vec3 &b)
  {
    return a.x * b.x + a.y * b.y + a.z * b.z;
  }
  inline Vec3
  cross(const Vec3 &a, const Vec3 &b)
  {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  }
  inline double
  norm(const Vec3 &a)
  {
    return std::sqrt(dot(a, a));
  }
  inline Vec3
  unit(const Vec3 &a)
  {
    return a / norm(a);
  }
  inline double
  max_abs(const Vec3 &a)
  {
    return std::fmax(std::fabs(a.x), std::fmax(std::fabs(a.y), std::fabs(a.z)));
  }
  /// Angle between two vectors [rad], accurate for small and large angles.
  inline double
  angle_between(const Vec3 &a, const Vec3 &b)
  {
    return std::atan2(norm(cross(a, b)), dot(a, b));
  }
} // namespace cocoa
