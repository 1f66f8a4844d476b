// A 15th-order Gauss-Radau integrator with adaptive steps for
// velocity-independent forces, after Everhart (1985) and IAS15 (Rein &
// Spiegel 2015): the acceleration over a step is a polynomial of degree 7 in
// time, fitted at the 8 Gauss-Radau nodes by predictor-corrector iteration;
// the step size follows from the size of its last coefficient.
//
// The node spacings and every coefficient table are computed here from
// their definitions (roots of Legendre polynomials, products of node
// differences), not typed in.
#pragma once

#include "dispersion/vec3.h"

#include <array>
#include <cmath>
#include <stdexcept>

namespace cocoa::dispersion
{
  /// The Gauss-Radau nodes on [0, 1] with h[0] = 0, and the conversions
  /// between Newton divided differences g and monomial coefficients b of the
  /// acceleration polynomial a(tau) = a0 + sum_k b_k tau^(k+1).
  struct RadauTables
  {
    std::array<double, 8> h;
    /// b_k = sum_{j >= k} c[k][j] g_j and g_k = sum_{j >= k} d[k][j] b_j.
    double c[7][7];
    double d[7][7];
    /// sum_n |w_n| of b6 = sum_n w_n a(h_n): how much b6 amplifies noise.
    double noise_gain;

    /// Computed once (thread-safe static initialisation).
    static const RadauTables &
    get();
  };

  /// The polynomial of one accepted step: dense output anywhere in it.
  template <class Env>
  struct RadauStep
  {
    double              t0 = 0, dt = 0;
    Vec3                x0, v0, a0;
    std::array<Vec3, 7> b;
    std::array<Vec3, 8> node_x;         ///< positions at the nodes
    std::array<Env, 8>  node_env;       ///< environments at the nodes
    double              noise      = 0; ///< last corrector change of b6
    int                 iterations = 0; ///< corrector iterations taken

    /// Position at time t0 + tau dt, 0 <= tau <= 1.
    Vec3
    position(double tau) const
    {
      Vec3 s;
      for (int k = 6; k >= 0; --k)
        s = tau * (s + b[k] / double((k + 2) * (k + 3)));
      const double h = tau * dt;
      return x0 + h * v0 + (h * h) * (0.5 * a0 + s);
    }
    /// Velocity at time t0 + tau dt.
    Vec3
    velocity(double tau) const
    {
      Vec3 s;
      for (int k = 6; k >= 0; --k)
        s = tau * (s + b[k] / double(k + 2));
      return v0 + (tau * dt) * (a0 + s);
    }
  };

  struct RadauSettings
  {
    double tolerance = 1e-9; ///< epsilon of IAS15's step criterion
    /// Relative round-off of the force evaluation. b6 = sum_n w_n a(h_n)
    /// (the 7th divided difference) turns it into a floor of
    /// force_precision * sum_n |w_n| (about 1.2e4) relative to |a|, below
    /// which b6 is noise: radiation pressure in a penumbra carries ~1e-13.
    double force_precision = 1e-13;
    double safety          = 0.25; ///< reject if the new step < safety * old
    int    max_iterations  = 12;   ///< predictor-corrector iterations
    /// [s]: a step this short is accepted whatever its error estimate (as
    /// REBOUND's min_dt), so that a discontinuity in the force (a shadow
    /// boundary at a body's surface) cannot stall the integration.
    double min_step = 1e-3;
  };

  /// Integrates one particle. Force must provide
  ///   Env environment(double t) const;
  ///   Vec3 acceleration(const Env &, const Vec3 &x, double &scale) const;
  /// where scale is the sum of the magnitudes of the terms that make up the
  /// acceleration: the step criterion is relative to it, so that terms that
  /// nearly cancel (the Sun's tide against radiation pressure) do not
  /// demand a relative precision the force's round-off cannot give.
  template <class Force, class Env>
  class GaussRadau
  {
  public:
    explicit GaussRadau(const RadauSettings &s = {})
      : set(s)
      , tab(RadauTables::get())
    {}

    /// Steps taken at the minimum step size whatever their error.
    unsigned long forced_steps = 0;

    /// Forget the predictor and compensation (a new particle).
    void
    reset()
    {
      forced_steps    = 0;
      have_prediction = false;
      cx = cv = Vec3{};
      ct      = 0;
    }

    /// Try a step of size @p dt from (@p t, @p x, @p v). If accepted, advance
    /// them, fill @p rec and return true; @p dt becomes the next step. If
    /// rejected, leave the state alone, shrink @p dt and return false.
    bool
    step(const Force &f, double &t, Vec3 &x, Vec3 &v, double &dt, RadauStep<Env> &rec)
    {
      if (!(std::fabs(dt) >= set.min_step))
        dt = std::copysign(set.min_step, dt);
      double     scale  = 0;
      const Vec3 a0     = start(f, t, x, v, dt, rec, scale);
      double     max_a  = scale;
      rec.noise         = correct(f, a0, rec, scale, max_a);
      double     next   = next_step(rec.b, max_a, dt);
      const bool forced = std::fabs(dt) <= set.min_step;
      if (forced)
        ++forced_steps;
      if (std::fabs(next) < set.safety * std::fabs(dt) && !forced)
        {
          reject(rec.b, next, dt);
          return false;
        }
      next = std::fmin(std::fabs(next), std::fabs(dt) / set.safety);
      next = std::fmax(next, set.min_step) * (dt < 0 ? -1 : 1);
      advance(rec.b, a0, dt, t, x, v);
      predict(rec.b, next / dt);
      dt = next;
      return true;
    }

  private:
    // The parts of step, always inlined: compiled into it, the
    // floating-point contractions (FMA) are those of the code written inline.

    /// The step's start in @p rec (its time, step, state, the environments
    /// at the nodes, the first node); returns a0, its force scale in
    /// @p scale.
    [[gnu::always_inline]] inline Vec3
    start(const Force &f, double t, const Vec3 &x, const Vec3 &v, double dt, RadauStep<Env> &rec,
          double &scale)
    {
      const auto &h = tab.h;
      rec.t0        = t;
      rec.dt        = dt;
      rec.x0        = x;
      rec.v0        = v;
      for (int n = 0; n < 8; ++n)
        rec.node_env[n] = f.environment(t + h[n] * dt);
      const Vec3 a0 = f.acceleration(rec.node_env[0], x, scale);
      rec.a0        = a0;
      rec.node_x[0] = x;
      return a0;
    }

    /// Predictor-corrector iterations of rec.b from the prediction (or
    /// zero); @p max_a the largest force scale met. Returns the last change
    /// of b6, its round-off floor.
    [[gnu::always_inline]] inline double
    correct(const Force &f, const Vec3 &a0, RadauStep<Env> &rec, double &scale, double &max_a)
    {
      const auto          &h = tab.h;
      std::array<Vec3, 7> &b = rec.b;
      std::array<Vec3, 7>  g;
      if (have_prediction)
        b = predicted;
      else
        b.fill(Vec3{});
      for (int k = 0; k < 7; ++k)
        {
          g[k] = Vec3{};
          for (int j = k; j < 7; ++j)
            g[k] += tab.d[k][j] * b[j];
        }

      double last_err = HUGE_VAL;
      double noise    = 0; // last change of b6: its round-off floor
      for (int it = 0; it < set.max_iterations; ++it)
        {
          const Vec3 b6_old = b[6];
          for (int n = 1; n < 8; ++n)
            {
              rec.node_x[n] = rec.position(h[n]);
              const Vec3 an = f.acceleration(rec.node_env[n], rec.node_x[n], scale);
              max_a         = std::fmax(max_a, scale);
              // Newton divided difference g_{n-1} from a(h_n).
              Vec3 q = (an - a0) / h[n];
              for (int j = 0; j < n - 1; ++j)
                q = (q - g[j]) / (h[n] - h[j + 1]);
              const Vec3 dg = q - g[n - 1];
              g[n - 1]      = q;
              for (int k = 0; k < n; ++k)
                b[k] += tab.c[k][n - 1] * dg;
            }
          noise            = max_abs(b[6] - b6_old);
          rec.iterations   = it + 1;
          const double err = noise / max_a;
          if (!(err > 1e-16) || (it > 1 && err >= last_err))
            break;
          last_err = err;
        }
      return noise;
    }

    /// The next step size after @p dt from IAS15's criterion: the size of
    /// the last term relative to the force scale @p max_a. When it is below
    /// what the force's round-off alone produces (relative precision times
    /// the noise gain of b6), the truncation error cannot be resolved and
    /// the step is not shortened for it.
    [[gnu::always_inline]] inline double
    next_step(const std::array<Vec3, 7> &b, double max_a, double dt) const
    {
      const bool   noisy = max_abs(b[6]) < set.force_precision * tab.noise_gain * max_a;
      const double rel   = (max_a > 0 && !noisy) ? max_abs(b[6]) / max_a : 0.0;
      double       next;
      if (rel > 0 && std::isfinite(rel))
        next = dt * std::pow(set.tolerance / rel, 1.0 / 7.0);
      else
        next = dt / set.safety;
      if (!std::isfinite(next))
        next = dt * set.safety;
      return next;
    }

    /// Rejected: the next attempt, of step @p next, starts from the rescaled
    /// polynomial.
    [[gnu::always_inline]] inline void
    reject(const std::array<Vec3, 7> &b, double next, double &dt)
    {
      const double r = next / dt;
      double       p = r;
      for (int k = 0; k < 7; ++k, p *= r)
        predicted[k] = p * b[k];
      have_prediction = true;
      dt              = next;
    }

    /// Advances (@p t, @p x, @p v) by @p dt with compensated summation.
    [[gnu::always_inline]] inline void
    advance(const std::array<Vec3, 7> &b, const Vec3 &a0, double dt, double &t, Vec3 &x, Vec3 &v)
    {
      Vec3 sx, sv;
      for (int k = 6; k >= 0; --k)
        {
          sx = sx + b[k] / double((k + 2) * (k + 3));
          sv = sv + b[k] / double(k + 2);
        }
      const Vec3 dx = dt * v + (dt * dt) * (0.5 * a0 + sx);
      const Vec3 dv = dt * (a0 + sv);
      kahan(x, dx, cx);
      kahan(v, dv, cv);
      {
        const double y  = dt - ct;
        const double tn = t + y;
        ct              = (tn - t) - y;
        t               = tn;
      }
    }

    /// Predicts the next polynomial, of step r dt: a(1 + r s) re-expanded
    /// in s.
    [[gnu::always_inline]] inline void
    predict(const std::array<Vec3, 7> &b, double r)
    {
      for (int k = 0; k < 7; ++k)
        {
          Vec3 sum;
          for (int j = k; j < 7; ++j)
            sum += binomial(j + 1, k + 1) * b[j];
          predicted[k] = std::pow(r, k + 1) * sum;
        }
      have_prediction = true;
    }

    static void
    kahan(Vec3 &sum, const Vec3 &add, Vec3 &comp)
    {
      for (int i = 0; i < 3; ++i)
        {
          const double y = add[i] - comp[i];
          const double s = sum[i] + y;
          comp[i]        = (s - sum[i]) - y;
          sum[i]         = s;
        }
    }
    static double
    binomial(int n, int k)
    {
      double r = 1;
      for (int i = 1; i <= k; ++i)
        r = r * (n - k + i) / i;
      return r;
    }

    RadauSettings       set;
    const RadauTables  &tab;
    std::array<Vec3, 7> predicted;
    bool                have_prediction = false;
    Vec3                cx, cv;
    double              ct = 0;
  };
} // namespace cocoa::dispersion
