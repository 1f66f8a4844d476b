#include "coupling/ejecta_cohesion.h"

#include "common/constants.h"
#include "common/van_der_waals.h"

#include <cmath>
#include <limits>

namespace cocoa::coupling
{
  double
  Cohesion::force(double s) const
  {
    if (!enabled)
      return 0;
    // two equal spheres: R_eff = s / 2
    return van_der_waals_cohesion(hamaker, cleanliness, interatomic_distance, 0.5 * s);
  }

  double
  Cohesion::smallest_lofted_radius(double rho, double a_net) const
  {
    if (!enabled)
      return 0;
    if (!(a_net > 0))
      return std::numeric_limits<double>::infinity();
    // (4/3) pi rho s^3 a_net = F_c(1 m) s
    return std::sqrt(force(1.0) / (4.0 / 3.0 * constants::pi * rho * a_net));
  }
} // namespace cocoa::coupling
