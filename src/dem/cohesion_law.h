// Van der Waals cohesion of grain-grain and grain-wall contacts: an
// attraction added to the normal force, outside the contact law's "no
// attraction" clamp.
//
// The force law (an attraction F(delta) >= 0 along the line of centres, at
// overlap delta; delta < 0 is a gap g = -delta between the surfaces):
//   delta >= 0:       F = F_c,
//   0 < g < g_c:      F = F_c (q(g)^2 - q_c^2) / (1 - q_c^2),
//                     q(g) = D0 / (D0 + g), q_c = q(g_c),
//   g >= g_c:         F = 0,
// with F_c = A S^2 R_eff / (24 Omega^2) (cocoa::van_der_waals_cohesion,
// common/van_der_waals.h: Scheeres et al. 2010, Icarus 210, 968; Perko et
// al. 2001) and D0 = Omega / S, the effective distance of surfaces "in
// contact". Across the gap the force decays as Hamaker's 1 / D^2 for two
// spheres at close range (D = D0 + g), shifted by its value at the cutoff g_c
// and rescaled so that it is continuous at contact (F_c) and at the cutoff
// (0). Over the overlap it stays F_c, which the elastic repulsion balances (a
// simplification: no JKR growth of the contact area, no adhesion hysteresis
// beyond the contact law's damping). R_eff = r1 r2 / (r1 + r2) for two
// grains, r for a grain and a wall (a sphere on a plane).
//
// Pull-off force: with the repulsion of the contact law, which vanishes at
// delta = 0, the largest net attraction is F_c (reached as delta -> 0+; across
// the gap the attraction only decreases), so two spheres in contact part
// under a tensile load above F_c. Two equal spheres of radius s:
//   F_pull-off = F_c = A S^2 s / (48 Omega^2),
// the ejecta stage's cohesion (coupling/ejecta_cohesion.h).
//
// The force depends on delta only, so it has a potential (energy()), zero
// beyond the cutoff:
//   0 < g < g_c:  U = -F_c / (1 - q_c^2) (D0^2 / (D0 + g) - D0^2 / (D0 + g_c)
//                                         - q_c^2 (g_c - g)),
//   delta >= 0:   U = U(g = 0) - F_c delta.
//
// Each kernel is a small value type; the force loops are templated on it
// (ForceField<Law, Cohesion>), so without cohesion (NoCohesion) the loops are
// those of a cohesionless DEM, with no branch on the model.
#pragma once

#include "common/van_der_waals.h"

namespace cocoa::dem
{
  /// The cohesion entries of the .prm, as plain numbers
  /// (DEM/Contact/Cohesion/, dem/cohesion_settings.h).
  struct CohesionSettings
  {
    bool   enabled              = false;   ///< Model = van der Waals
    double hamaker              = 4.3e-20; ///< A [J]
    double cleanliness          = 0.1;     ///< S [-]
    double interatomic_distance = 1.5e-10; ///< Omega [m]
    double cutoff_gap           = 1e-7;    ///< g_c [m]

    /// The largest gap across which grains attract [m] (0 without cohesion).
    double
    reach() const
    {
      return enabled ? cutoff_gap : 0;
    }
  };

  /// No cohesion: the force loops compile without it.
  struct NoCohesion
  {
    static constexpr bool enabled = false;
  };

  /// The van der Waals cohesion above.
  struct VanDerWaalsCohesion
  {
    static constexpr bool enabled = true;
    double                k;        ///< F_c / R_eff = A S^2 / (24 Omega^2) [N/m]
    double                d0;       ///< D0 = Omega / S [m]
    double                cutoff;   ///< g_c [m]
    double                q_c2;     ///< q(g_c)^2 [-]
    double                inv_span; ///< 1 / (1 - q_c^2) [-]

    static VanDerWaalsCohesion
    from_settings(const CohesionSettings &c)
    {
      const double d0 = c.interatomic_distance / c.cleanliness;
      const double qc = d0 / (d0 + c.cutoff_gap);
      return {van_der_waals_cohesion(c.hamaker, c.cleanliness, c.interatomic_distance, 1.0), d0,
              c.cutoff_gap, qc * qc, 1 / (1 - qc * qc)};
    }

    /// F_c, the attraction at contact and over the overlap [N].
    double
    contact_force(double r_eff) const
    {
      return k * r_eff;
    }

    /// The attraction across a gap @p g >= 0 [N] (0 from the cutoff on).
    double
    gap_force(double g, double r_eff) const
    {
      if (!(g < cutoff))
        return 0;
      const double q = d0 / (d0 + g);
      return k * r_eff * (q * q - q_c2) * inv_span;
    }

    /// The attraction at overlap @p delta (negative: a gap) [N].
    double
    force(double delta, double r_eff) const
    {
      return delta >= 0 ? contact_force(r_eff) : gap_force(-delta, r_eff);
    }

    /// The potential energy at overlap @p delta [J] (<= 0; 0 from the
    /// cutoff on): -dU/d(separation) is the attraction.
    double
    energy(double delta, double r_eff) const
    {
      const double g = delta >= 0 ? 0 : -delta;
      if (!(g < cutoff))
        return 0;
      const double gap_part = -k * r_eff * inv_span *
                              (d0 * d0 / (d0 + g) - d0 * d0 / (d0 + cutoff) - q_c2 * (cutoff - g));
      return delta > 0 ? gap_part - contact_force(r_eff) * delta : gap_part;
    }
  };
} // namespace cocoa::dem
