#include "dispersion/kepler_propagator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cocoa::dispersion
{
  void
  stumpff(double psi, double &c2, double &c3)
  {
    if (std::fabs(psi) < 0.5)
      {
        // c2 = sum (-psi)^k / (2k+2)!, c3 = sum (-psi)^k / (2k+3)!; the
        // terms fall below 1e-19 after k = 9 for |psi| < 0.5.
        double t2 = 0.5, t3 = 1.0 / 6.0;
        c2 = t2;
        c3 = t3;
        for (int k = 1; k < 12; ++k)
          {
            t2 *= -psi / ((2 * k + 1) * (2 * k + 2));
            t3 *= -psi / ((2 * k + 2) * (2 * k + 3));
            c2 += t2;
            c3 += t3;
          }
      }
    else if (psi > 0)
      {
        const double s = std::sqrt(psi);
        c2             = (1 - std::cos(s)) / psi;
        c3             = (s - std::sin(s)) / (psi * s);
      }
    else
      {
        const double s = std::sqrt(-psi);
        c2             = (std::cosh(s) - 1) / (-psi);
        c3             = (std::sinh(s) - s) / (-psi * s);
      }
  }

  double
  orbital_energy(double mu, const State &s)
  {
    return 0.5 * dot(s.v, s.v) - mu / norm(s.r);
  }

  Vec3
  eccentricity_vector(double mu, const State &s)
  {
    const double r = norm(s.r);
    return ((dot(s.v, s.v) - mu / r) * s.r - dot(s.r, s.v) * s.v) / mu;
  }

  namespace
  {
    // The steps of kepler_propagate, always inlined: compiled into it, the
    // floating-point contractions (FMA) are those of the code written inline.

    /// The orbit through the initial state: |r0| [m], sqrt(mu), r0.v0 /
    /// sqrt(mu) [m^1/2] and 1/a [1/m].
    struct Orbit
    {
      double r0, smu, sigma, alpha;
    };

    /// @p dt less whole periods of a bound orbit: the anomaly then stays
    /// within one revolution, where the Stumpff functions are accurate.
    [[gnu::always_inline]] inline double
    within_one_period(const Orbit &o, double dt)
    {
      double t = dt;
      if (o.alpha > 0)
        {
          const double period = 2 * M_PI / (o.smu * std::pow(o.alpha, 1.5));
          t -= period * std::round(t / period);
        }
      return t;
    }

    /// Initial guess of the universal anomaly after time @p t: the elliptic
    /// mean-motion estimate, or for unbound orbits the radial-distance
    /// estimate chi ~ sqrt(mu) t / r0; Laguerre's method converges from
    /// either (Conway 1986).
    [[gnu::always_inline]] inline double
    initial_anomaly(double mu, const State &s0, const Orbit &o, double t)
    {
      const double r0 = o.r0, smu = o.smu, alpha = o.alpha;
      double       chi = (alpha > 0) ? smu * t * alpha : smu * t / r0;
      if (alpha > 0 && std::fabs(alpha - 1.0 / r0) < 1e-12 / r0)
        chi = smu * t / r0;
      if (alpha < -1e-12 / r0)
        {
          // Strongly hyperbolic (crater ejecta at hundreds of m/s): the
          // radial estimate overshoots into psi = alpha chi^2 << 0, where the
          // Stumpff functions overflow; start from the hyperbolic estimate
          // instead (Vallado, Fundamentals of Astrodynamics, alg. 8).
          const double a   = 1 / alpha;
          const double sgn = t >= 0 ? 1.0 : -1.0;
          const double arg =
            -2 * mu * alpha * t / (dot(s0.r, s0.v) + sgn * std::sqrt(-mu * a) * (1 - r0 * alpha));
          if (arg > 0 && std::isfinite(arg))
            chi = sgn * std::sqrt(-a) * std::log(arg);
        }
      return chi;
    }

    /// The Laguerre step (n = 5, Conway's choice) from @p chi for F(chi) =
    /// @p F with dF/dchi = @p r and d2F/dchi2 = @p dr, replaced by a
    /// bisection of [@p lo, @p hi] (or a doubling while it is open) if it
    /// leaves the bracket.
    [[gnu::always_inline]] inline double
    laguerre_step(double chi, double F, double r, double dr, double lo, double hi)
    {
      const double n    = 5;
      const double disc = std::fabs((n - 1) * (n - 1) * r * r - n * (n - 1) * F * dr);
      const double den  = r + std::copysign(std::sqrt(disc), r);
      const double step = n * F / den;
      double       next = chi - step;
      if (!(next > lo && next < hi))
        {
          if (std::isfinite(lo) && std::isfinite(hi))
            next = 0.5 * (lo + hi);
          else if (std::isfinite(hi)) // open below: t < 0
            next = 2 * std::fmin(hi, -1.0) - 1;
          else // open above
            next = 2 * std::fmax(lo, 1.0) + 1;
        }
      return next;
    }

    /// Solves sqrt(mu) t(chi) = sqrt(mu) @p t for the universal anomaly
    /// @p chi (in: the initial guess); false if it did not converge.
    ///
    /// F(chi) = sqrt(mu) t(chi) - sqrt(mu) t grows monotonically (dF/dchi =
    /// r > 0), so its root is kept in a bracket [lo, hi]; a Laguerre step
    /// that leaves the bracket (or lands where the Stumpff functions
    /// overflow) is replaced by a bisection, or a doubling while the bracket
    /// is open. The plain iteration failed for mildly hyperbolic orbits over
    /// times of minutes (lofted dust slowed to 0.25 x its speed: the first
    /// step overshot to psi = -3.5e4 and crept back by 9.5 per step).
    [[gnu::always_inline]] inline bool
    solve_anomaly(const Orbit &o, double t, double &chi)
    {
      const double r0 = o.r0, smu = o.smu, sigma = o.sigma, alpha = o.alpha;
      const double target = smu * t;
      double       lo = t >= 0 ? 0.0 : -HUGE_VAL, hi = t >= 0 ? HUGE_VAL : 0.0;
      if (!(chi > lo && chi < hi))
        chi = smu * t / r0;
      double c2 = 0, c3 = 0, r = r0;
      double last_step = HUGE_VAL;
      for (int it = 0; it < 300; ++it)
        {
          const double psi = alpha * chi * chi;
          stumpff(psi, c2, c3);
          const double chi2 = chi * chi;
          const double u1   = chi * (1 - psi * c3);
          const double u2   = chi2 * c2;
          const double u3   = chi2 * chi * c3;
          const double u0   = 1 - psi * c2;
          const double F    = r0 * u1 + sigma * u2 + u3 - target;
          r                 = r0 * u0 + sigma * u1 + u2;          // dF/dchi
          const double dr   = sigma * u0 + (1 - alpha * r0) * u1; // d2F/dchi2
          if (!std::isfinite(F) || !std::isfinite(r) || !std::isfinite(dr))
            {
              // Beyond the range of doubles: the root lies nearer to zero.
              (chi > 0 ? hi : lo) = chi;
              chi                 = 0.5 * (lo + hi); // lo = 0 or hi = 0 is finite
              continue;
            }
          (F < 0 ? lo : hi) = chi;
          if (F == 0)
            return true;
          const double next  = laguerre_step(chi, F, r, dr, lo, hi);
          const double moved = std::fabs(next - chi);
          chi                = next;
          // Converged at round-off: the step is at the last bit, or it stopped
          // shrinking after the quadratic phase, or the bracket has closed.
          if (moved <= 4e-16 * std::fmax(std::fabs(chi), 1e-300) ||
              (it > 6 && moved >= last_step && moved < 1e-10 * std::fabs(chi)) ||
              hi - lo <= 4e-16 * std::fabs(chi))
            return true;
          last_step = moved;
        }
      return false;
    }

    [[noreturn, gnu::noinline, gnu::cold]] void
    no_convergence(double mu, const State &s0, double dt, double alpha, double chi)
    {
      std::ostringstream m;
      m.precision(17);
      m << "kepler_propagate: no convergence (mu " << mu << " m^3/s^2, r0 = (" << s0.r[0] << ", "
        << s0.r[1] << ", " << s0.r[2] << ") m, v0 = (" << s0.v[0] << ", " << s0.v[1] << ", "
        << s0.v[2] << ") m/s, dt " << dt << " s, 1/a " << alpha << " 1/m, chi " << chi << ")";
      throw std::runtime_error(m.str());
    }

    /// The state at universal anomaly @p chi: Lagrange's f and g.
    [[gnu::always_inline]] inline State
    lagrange(const State &s0, const Orbit &o, double chi)
    {
      const double r0 = o.r0, smu = o.smu, sigma = o.sigma, alpha = o.alpha;
      double       c2 = 0, c3 = 0;
      const double psi = alpha * chi * chi;
      stumpff(psi, c2, c3);
      const double chi2 = chi * chi;
      const double u1   = chi * (1 - psi * c3);
      const double u2   = chi2 * c2;
      const double u0   = 1 - psi * c2;
      const double r    = r0 * u0 + sigma * u1 + u2;
      const double f    = 1 - u2 / r0;
      const double g    = (r0 * u1 + sigma * u2) / smu;
      const double fdot = -smu * u1 / (r * r0);
      const double gdot = 1 - u2 / r;
      return {f * s0.r + g * s0.v, fdot * s0.r + gdot * s0.v};
    }
  } // namespace

  State
  kepler_propagate(double mu, const State &s0, double dt)
  {
    if (dt == 0)
      return s0;
    const double r0    = norm(s0.r);
    const double smu   = std::sqrt(mu);
    const double sigma = dot(s0.r, s0.v) / smu;         // r.v / sqrt(mu)
    const double alpha = 2 / r0 - dot(s0.v, s0.v) / mu; // 1/a
    const Orbit  o{r0, smu, sigma, alpha};
    const double t   = within_one_period(o, dt);
    double       chi = initial_anomaly(mu, s0, o, t);
    if (!solve_anomaly(o, t, chi))
      no_convergence(mu, s0, dt, alpha, chi);
    return lagrange(s0, o, chi);
  }
} // namespace cocoa::dispersion
