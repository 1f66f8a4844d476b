#include "coupling/crater_zone.h"

#include "common/constants.h"
#include "common/error.h"

#include <algorithm>
#include <cmath>

namespace cocoa::coupling
{
  namespace
  {
    const std::string entry = "Coupling/Crater/Radius";
  }

  void
  declare_crater_radius(ParameterHandler &prm)
  {
    cocoa::declare(prm, entry, "15", Patterns::Double(0), "m",
                   "Radius of the impact's crater, measured along the surface from the "
                   "impact point. The crater ejecta launch within it (Coupling/Crater "
                   "ejecta); the floor stage does not shake the regolith inside it (it is "
                   "excavated: Coupling/Floor/Exclude crater zone). 15 m is assumed (the "
                   "order of DART's crater in impact simulations of a weak target); the "
                   "wave stage's small-strain continuum does not describe this zone "
                   "(doc/wave.md).");
  }

  double
  crater_radius(const Parameters &p)
  {
    return p.positive(entry);
  }

  double
  crater_area_fraction(double lo_deg, double hi_deg, double crater_radius, double body_radius)
  {
    if (!(hi_deg > lo_deg) || lo_deg < 0 || hi_deg > 180 || !(body_radius > 0) || crater_radius < 0)
      throw InputError("crater_area_fraction: need 0 <= lo < hi <= 180 deg, a positive body "
                       "radius and a non-negative crater radius.");
    const double a  = std::min(crater_radius / body_radius, M_PI);
    const double lo = lo_deg * constants::deg, hi = hi_deg * constants::deg;
    if (a <= lo)
      return 0;
    // Areas of spherical bands are proportional to the differences of cos.
    return std::clamp((std::cos(lo) - std::cos(std::min(a, hi))) / (std::cos(lo) - std::cos(hi)),
                      0.0, 1.0);
  }
} // namespace cocoa::coupling
