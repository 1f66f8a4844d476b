// The van der Waals cohesion of two regolith grains in contact: the one
// formula that the ejecta stage's size cut (coupling/ejecta_cohesion.h) and
// the DEM's cohesive contacts (dem/cohesion_law.h) both use.
#pragma once

namespace cocoa
{
  /// Cohesive force of two spheres in contact [N] (Scheeres et al. 2010,
  /// Icarus 210, 968; Perko et al. 2001, J. Geotech. Geoenviron. Eng. 127,
  /// 371):
  ///   F_c = A S^2 R_eff / (24 Omega^2),   R_eff = r1 r2 / (r1 + r2),
  /// which for two equal spheres of radius s (R_eff = s/2) is Scheeres et
  /// al.'s F_c = A S^2 s / (48 Omega^2), and for a sphere of radius r on a
  /// plane (R_eff = r) twice that of two such spheres. @p hamaker A [J],
  /// @p cleanliness S in (0, 1] (clean surfaces in vacuum: 1; adsorbed layers
  /// widen the gap to Omega / S), @p interatomic_distance Omega [m], @p r_eff
  /// [m]. The geometric factor R_eff is Hamaker's (1937) for two spheres; the
  /// prefactor 1/24 is Scheeres et al.'s, a quarter of the Derjaguin-Hamaker
  /// A R_eff / (6 D^2) at the gap D = Omega / S.
  inline double
  van_der_waals_cohesion(double hamaker, double cleanliness, double interatomic_distance,
                         double r_eff)
  {
    return hamaker * cleanliness * cleanliness * r_eff /
           (24 * interatomic_distance * interatomic_distance);
  }
} // namespace cocoa
