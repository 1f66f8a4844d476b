#include "dem/aggregate_stiffness.h"

#include <cmath>

namespace cocoa::dem
{
  double
  mean_grain_diameter(double r_min, double r_max, bool power_law, double index)
  {
    if (!power_law || r_max == r_min)
      return r_min + r_max;
    // <r> = int r^(q+1) dr / int r^q dr over [r_min, r_max].
    auto integral = [&](double p) {
      return std::abs(p + 1) < 1e-12 ? std::log(r_max / r_min) :
                                       (std::pow(r_max, p + 1) - std::pow(r_min, p + 1)) / (p + 1);
    };
    return 2 * integral(index + 1) / integral(index);
  }

  double
  stiffness_for_p_speed(double v_p, double rho, double d, double C)
  {
    return rho * d * (v_p / C) * (v_p / C);
  }

  double
  p_speed_for_stiffness(double k_n, double rho, double d, double C)
  {
    return C * std::sqrt(k_n / (rho * d));
  }
} // namespace cocoa::dem
