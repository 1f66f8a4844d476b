// Contact laws: the normal force of two touching spheres (or a sphere and a
// wall) and the stiffness of the tangential spring.
//
// A law is a small value type with one inline function
//   normal(delta, delta_dot, R, m_eff) -> {fn, kt, eta_n}
// (normal force, possibly negative before the no-attraction clamp, the
// tangential spring stiffness, and the normal damping coefficient that the
// tangential damping is scaled from). The force loops are templated on the
// law, so the inner loop never branches on the model; `ContactLawType` names
// the law in the .prm and `with_contact_law` dispatches once.
#pragma once

#include <cmath>
#include <string>

namespace cocoa::dem
{
  struct NormalResult
  {
    double fn;    ///< normal force [N] (clamped to >= 0 by the caller)
    double kt;    ///< tangential stiffness [N/m]
    double eta_n; ///< normal damping coefficient [kg/s]
  };

  /// Viscoelastic Hertz (Brilliantov et al. 1996; PHYSICS.md section 4):
  ///   F_n = (2 Y sqrt(R) / (3 (1 - nu^2))) (xi^(3/2) + A sqrt(xi) dxi/dt)
  /// with the Mindlin tangential stiffness k_t = 8 G* sqrt(R xi).
  /// For two different materials 2Y/(3(1-nu^2)) becomes (4/3) E* with
  /// 1/E* = (1-nu1^2)/Y1 + (1-nu2^2)/Y2.
  struct HertzViscoelastic
  {
    static constexpr bool uses_mass = false; ///< normal() ignores m_eff
    double k_hertz;  ///< (4/3) E* [Pa]
    double damping;  ///< A [s]
    double k_mindlin; ///< 8 G* [Pa], 1/G* = 2(2-nu1)(1+nu1)/Y1 + 2(2-nu2)(1+nu2)/Y2

    /// Two materials (Y1, nu1) and (Y2, nu2) with damping constant A.
    static HertzViscoelastic
    from_materials(double Y1, double nu1, double Y2, double nu2, double A)
    {
      const double e_star = 1 / ((1 - nu1 * nu1) / Y1 + (1 - nu2 * nu2) / Y2);
      const double g_star =
        1 / (2 * (2 - nu1) * (1 + nu1) / Y1 + 2 * (2 - nu2) * (1 + nu2) / Y2);
      return {4.0 / 3.0 * e_star, A, 8 * g_star};
    }

    NormalResult
    normal(double delta, double delta_dot, double R, double /*m_eff*/) const
    {
      const double a   = std::sqrt(R * delta); // contact radius
      const double k   = k_hertz * a;
      const double eta = k * damping;
      return {k * delta + eta * delta_dot, k_mindlin * a, eta};
    }
  };

  /// Linear spring-dashpot: F_n = max(0, k_n xi + eta dxi/dt) with
  /// eta = 2 zeta sqrt(m_eff k_n); k_t = ratio k_n. Because the force may not
  /// attract, the contact ends when k_n xi + eta dxi/dt = 0, before xi = 0,
  /// and the restitution is not the classic exp(-pi zeta / sqrt(1 - zeta^2))
  /// (Schwager & Poeschel 2007). zeta is chosen so that the restitution of
  /// this truncated law is e, for every impact speed and mass.
  struct LinearSpringDashpot
  {
    static constexpr bool uses_mass = true;
    double k_n;          ///< [N/m]
    double zeta_factor;  ///< 2 zeta sqrt(k_n) [sqrt(N/m)]
    double k_t;          ///< [N/m]

    /// Restitution of the truncated law for damping ratio zeta < 1
    /// (x = (v/w) e^(-b t) sin(w t), w0 = 1: the contact ends where
    /// x + 2 zeta x' = 0).
    static double
    truncated_restitution(double zeta)
    {
      const double b = zeta, w = std::sqrt(1 - zeta * zeta);
      const double c = (b - 1 / (2 * b)) / w; // cot(w t_end)
      const double p = std::atan2(1.0, c);    // w t_end in (0, pi)
      return -std::exp(-b * p / w) * (std::cos(p) - b / w * std::sin(p));
    }

    /// Damping ratio with truncated restitution e (bisection; the smallest
    /// restitution reachable with zeta < 1 is about 0.135).
    static double
    zeta_for(double e)
    {
      double lo = 1e-9, hi = 1 - 1e-9;
      for (int k = 0; k < 200; ++k)
        {
          const double mid = 0.5 * (lo + hi);
          (truncated_restitution(mid) > e ? lo : hi) = mid;
        }
      return 0.5 * (lo + hi);
    }

    static LinearSpringDashpot
    from_restitution(double k_n, double restitution, double kt_ratio)
    {
      const double zeta = zeta_for(restitution);
      return {k_n, 2 * zeta * std::sqrt(k_n), kt_ratio * k_n};
    }

    NormalResult
    normal(double delta, double delta_dot, double /*R*/, double m_eff) const
    {
      const double eta = zeta_factor * std::sqrt(m_eff);
      return {k_n * delta + eta * delta_dot, k_t, eta};
    }
  };

  enum class ContactLawType
  {
    hertz_viscoelastic,
    linear_spring_dashpot
  };
} // namespace cocoa::dem
