// The 3x3 matrix of doubles the dispersion and photometry kernels need,
// beside the common 3-vector (common/vec3.h).
#pragma once

#include "common/vec3.h"

#include <array>
#include <cmath>

namespace cocoa::dispersion
{
  using cocoa::angle_between;
  using cocoa::cross;
  using cocoa::dot;
  using cocoa::max_abs;
  using cocoa::norm;
  using cocoa::unit;
  using cocoa::Vec3;

  /// A 3x3 matrix, row-major. Rotations map body-frame vectors to another
  /// frame: v_other = R v_body.
  struct Mat3
  {
    std::array<double, 9> a{{1, 0, 0, 0, 1, 0, 0, 0, 1}};

    /// The matrix whose columns are @p c0, @p c1, @p c2.
    static Mat3
    from_columns(const Vec3 &c0, const Vec3 &c1, const Vec3 &c2)
    {
      Mat3 m;
      m.a = {{c0.x, c1.x, c2.x, c0.y, c1.y, c2.y, c0.z, c1.z, c2.z}};
      return m;
    }
    Vec3
    operator*(const Vec3 &v) const
    {
      return {a[0] * v.x + a[1] * v.y + a[2] * v.z, a[3] * v.x + a[4] * v.y + a[5] * v.z,
              a[6] * v.x + a[7] * v.y + a[8] * v.z};
    }
    Mat3
    transpose() const
    {
      Mat3 t;
      t.a = {{a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]}};
      return t;
    }
    Vec3
    column(int j) const
    {
      return {a[j], a[3 + j], a[6 + j]};
    }
  };
} // namespace cocoa::dispersion
