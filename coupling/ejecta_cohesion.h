// Cohesion in the launch criterion: van der Waals attraction holds the
// smallest regolith grains on the floor against the inertia the floor's
// motion imposes (doc/pipeline.md, "Cohesion").
#pragma once

namespace cocoa::coupling
{
  /// Van der Waals cohesion between two grains of radius s in contact
  /// (Scheeres et al. 2010, Icarus 210, 968, their eq. for equal spheres;
  /// cocoa::van_der_waals_cohesion, common/van_der_waals.h, shared with the
  /// DEM's cohesive contacts):
  ///   F_c = A S^2 s / (48 Omega^2),
  /// A the Hamaker constant, Omega the interatomic distance at contact, S the
  /// cleanliness ratio (0 < S <= 1: a clean surface in vacuum S = 1; adsorbed
  /// layers widen the gap to Omega / S). A grain leaves with the bed only if
  /// the floor pulls away harder than gravity plus cohesion holds it:
  ///   m(s) (a_in - g) > F_c(s),   m = (4/3) pi rho s^3,
  /// a_in the floor's peak inward acceleration and g the local gravity. Since
  /// F_c ~ s and m ~ s^3, grains below
  ///   s_c = sqrt(3 A S^2 / (192 pi Omega^2 rho (a_in - g)))
  /// are held.
  struct Cohesion
  {
    bool   enabled              = true;
    double hamaker              = 4.3e-20; ///< A [J]
    double cleanliness          = 0.1;     ///< S [-]
    double interatomic_distance = 1.5e-10; ///< Omega [m]

    /// F_c for grains of radius @p s [N].
    double
    force(double s) const;
    /// s_c for grains of density @p rho under a net pull @p a_net = a_in - g
    /// [m/s^2]; 0 without cohesion, infinity if a_net <= 0.
    double
    smallest_lofted_radius(double rho, double a_net) const;
  };
} // namespace cocoa::coupling
