// The contact stiffness of a rubble-pile aggregate from the P speed of the
// packed material (issue 17).
//
// For linear spring-dashpot contacts the only stiffness scale of a packing
// of given geometry (radius distribution shape, packing fraction,
// coordination) is sqrt(k_n / m) / d: dimensional analysis gives
//   v_p = C sqrt(k_n / (rho_g d)),
// rho_g the grain density, d = 2 <r> the number-mean grain diameter of the
// radius distribution, and C a number set by the packing's geometry alone
// (gravity enters only through the overlaps it causes, F / k_n, a few
// 1e-7 of d here). C is measured with weak probes on small aggregates
// (doc/cross_validation.md, "Stiffness from the material"); its default is
// that measurement for the reference grains (1-2.5 m, n(r) ~ r^-3.5).
#pragma once

namespace cocoa::dem
{
  /// Number-mean grain diameter 2 <r> [m] of radii uniform in [r_min, r_max]
  /// or a power law n(r) ~ r^q on it (q = @p index).
  double
  mean_grain_diameter(double r_min, double r_max, bool power_law, double index);

  /// k_n [N/m] giving P speed @p v_p [m/s] for grain density @p rho [kg/m^3],
  /// mean diameter @p d [m] and prefactor @p C: rho d (v_p / C)^2.
  double
  stiffness_for_p_speed(double v_p, double rho, double d, double C);

  /// The inverse: C sqrt(k_n / (rho d)) [m/s].
  double
  p_speed_for_stiffness(double k_n, double rho, double d, double C);
} // namespace cocoa::dem
