#include "dispersion/late_phase.h"

#include "common/constants.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cocoa::dispersion
{
  double
  binary_hill_radius(double r, double GM_system, double GM_sun)
  {
    return r * std::cbrt(GM_system / (3 * GM_sun));
  }

  namespace
  {
    using Integrator = GaussRadau<ForceModel, Environment>;

    Vec3
    nan3()
    {
      return {NAN, NAN, NAN};
    }

    /// Removed at @p when for @p why (a collision, the step limit): the
    /// output times from @p k on get that status and NaN states.
    void
    finish_removed(ParticleTrack &tr, std::size_t &k, LateStatus why, double when)
    {
      tr.fate     = why;
      tr.end_time = when;
      for (; k < tr.status.size(); ++k)
        {
          tr.status[k] = int(why);
          tr.r[k]      = nan3();
          tr.v[k]      = nan3();
        }
    }

    /// One attempted step; an integrator failure is rethrown with the
    /// particle's state.
    bool
    attempt_step(Integrator &integ, const ForceModel &force, double &t, Vec3 &x, Vec3 &v,
                 double &dt, RadauStep<Environment> &rec, double t_launch, double beta)
    {
      try
        {
          return integ.step(force, t, x, v, dt, rec);
        }
      catch (const std::runtime_error &e)
        {
          char buf[400];
          std::snprintf(buf, sizeof buf,
                        "%s at t = %.9g s (launched at %.6g s), x = (%.6g, %.6g, "
                        "%.6g) m, v = (%.6g, %.6g, %.6g) m/s, beta = %.3g, dt = %.3g s",
                        e.what(), t, t_launch, x.x, x.y, x.z, v.x, v.y, v.z, beta, dt);
          throw std::runtime_error(buf);
        }
    }

    /// The body the step @p rec (ending at @p t, @p x) entered: 1
    /// Dimorphos, 2 Didymos, 0 none. The first node (or the end) inside a
    /// body, then the time of contact @p t_hit by bisection on the dense
    /// output.
    int
    contact(const ForceModel &force, const BinaryEphemeris &eph,
            const RadauStep<Environment> &rec, double t, const Vec3 &x, double &t_hit)
    {
      int    hit    = 0;
      double tau_in = 1, tau_out = 0;
      for (int n = 1; n < 8 && !hit; ++n)
        {
          hit = force.inside_body(rec.node_env[n], rec.node_x[n]);
          if (hit)
            tau_in = RadauTables::get().h[n];
          else
            tau_out = RadauTables::get().h[n];
        }
      if (!hit)
        {
          hit    = force.inside_body(force.environment(t), x);
          tau_in = 1;
        }
      t_hit = t;
      if (hit)
        {
          auto gap = [&](double tau) {
            const double tt = rec.t0 + tau * rec.dt;
            const Vec3   c  = hit == 1 ? eph.dimorphos(tt).r : eph.didymos(tt).r;
            const double Rb = hit == 1 ? eph.R_dimorphos : eph.R_didymos;
            return norm(rec.position(tau) - c) - Rb;
          };
          for (int it = 0; it < 60 && tau_in - tau_out > 1e-14; ++it)
            {
              const double mid = 0.5 * (tau_in + tau_out);
              (gap(mid) < 0 ? tau_in : tau_out) = mid;
            }
          t_hit = rec.t0 + tau_in * rec.dt;
        }
      return hit;
    }

    /// Far outside the Hill sphere (at @p t, @p x, @p v): heliocentric
    /// Kepler motion with the reduced solar gravity to the output times
    /// from @p k on. False (nothing done) while the particle is inside the
    /// switch distance.
    bool
    switch_to_heliocentric(const BinaryEphemeris &eph, const LatePhaseSettings &set,
                           const ForceModel &force, double beta, double t, const Vec3 &x,
                           const Vec3 &v, std::size_t &k, ParticleTrack &tr)
    {
      const double GM_sys = eph.GM_didymos + eph.GM_dimorphos;
      const auto & times  = set.output_times;
      const State  B      = eph.barycentre(t);
      const double rH     = binary_hill_radius(norm(B.r), GM_sys, force.GM_sun);
      if (!(norm(x) > set.switch_hill_radii * rH))
        return false;
      const double beta_eff = set.forces.radiation_pressure ? beta : 0.0;
      const double mu       = force.GM_sun * (1 - beta_eff);
      const State  h0{B.r + x, B.v + v};
      tr.fate     = LateStatus::heliocentric;
      tr.end_time = t;
      for (; k < times.size(); ++k)
        {
          const State h  = kepler_propagate(mu, h0, times[k] - t);
          const State Bk = eph.barycentre(times[k]);
          tr.status[k]   = int(LateStatus::heliocentric);
          tr.r[k]        = h.r - Bk.r;
          tr.v[k]        = h.v - Bk.v;
        }
      return true;
    }
  } // namespace

  ParticleTrack
  integrate_particle(const BinaryEphemeris &  eph,
                     const LatePhaseSettings &set,
                     double                   beta,
                     const State &            s0,
                     double                   t_launch)
  {
    const auto &     times = set.output_times;
    const std::size_t nt   = times.size();
    ParticleTrack    tr;
    tr.status.assign(nt, int(LateStatus::not_launched));
    tr.r.assign(nt, s0.r);
    tr.v.assign(nt, s0.v);
    const ForceModel force(eph, set.forces, beta);
    const bool       may_switch =
      set.forces.solar_gravity && std::isfinite(set.switch_hill_radii);

    std::size_t k = 0;
    while (k < nt && times[k] < t_launch)
      ++k; // not launched yet at these times
    if (k == nt)
      return tr;
    const double t_end = times.back();

    Integrator      integ(set.radau);
    RadauStep<Environment> rec;
    double          t = t_launch;
    Vec3            x = s0.r, v = s0.v;
    // First trial step: a small fraction of the local dynamical time.
    const Vec3   rd = x - eph.dimorphos(t).r;
    const double dt0 =
      0.01 * std::sqrt(std::pow(std::fmax(norm(rd), eph.R_dimorphos), 3) / eph.GM_dimorphos);
    double dt = std::fmin(dt0, std::fmax(t_end - t, 1.0));

    while (k < nt)
      {
        if (times[k] == t)
          {
            tr.status[k] = int(LateStatus::near_binary);
            tr.r[k]      = x;
            tr.v[k]      = v;
            ++k;
            continue;
          }
        if (tr.steps >= set.max_steps)
          {
            finish_removed(tr, k, LateStatus::stopped, t);
            return tr;
          }
        // Do not step far past the last output time.
        dt = std::fmin(dt, std::fmax(t_end - t, set.radau.min_step));
        if (!attempt_step(integ, force, t, x, v, dt, rec, t_launch, beta))
          {
            ++tr.rejected;
            continue;
          }
        ++tr.steps;
        tr.forced = integ.forced_steps;
        double    t_hit = t;
        const int hit   = contact(force, eph, rec, t, x, t_hit);
        // Outputs inside the step (before a collision) by dense output.
        const double t_stop = hit ? t_hit : t;
        while (k < nt && times[k] <= t_stop)
          {
            const double tau = (times[k] - rec.t0) / rec.dt;
            tr.status[k]     = int(LateStatus::near_binary);
            tr.r[k]          = rec.position(tau);
            tr.v[k]          = rec.velocity(tau);
            ++k;
          }
        if (hit)
          {
            finish_removed(tr, k, hit == 1 ? LateStatus::hit_dimorphos : LateStatus::hit_didymos,
                           t_hit);
            return tr;
          }
        if (may_switch && k < nt &&
            switch_to_heliocentric(eph, set, force, beta, t, x, v, k, tr))
          return tr;
      }
    tr.fate     = LateStatus::near_binary;
    tr.end_time = t;
    return tr;
  }

  void
  LatePhase::declare(ParameterHandler &prm)
  {
    using namespace Patterns;
    const std::string l = "Dispersion/Late phase/";
    cocoa::declare(prm, l + "Enabled", "true", Bool(), "-",
                   "Integrate the particles in the binary with the Sun and "
                   "radiation pressure (states.h5 late/).");
    cocoa::declare(prm, l + "Output times",
                   "3600, 7200, 10800, 14400, 21600, 28800, 43200, 57600, 86400, "
                   "129600, 172800, 259200, 345600, 432000, 604800, 864000, 1209600, "
                   "1555200, 1814400, 2160000, 2592000",
                   List(Double()), "s",
                   "Times after the impact at which the late states are "
                   "written (default: +1 h to +30 d).");
    cocoa::declare(prm, l + "Body gravity", "true", Bool(), "-",
                   "Attraction of Didymos and Dimorphos (point masses).");
    cocoa::declare(prm, l + "Solar gravity", "true", Bool(), "-",
                   "The Sun's tide in the barycentric frame. Off: no switch "
                   "to heliocentric motion either.");
    cocoa::declare(prm, l + "Radiation pressure", "true", Bool(), "-",
                   "Solar radiation pressure, beta = C_pr Q_pr / (2 rho s).");
    cocoa::declare(prm, l + "Shadows", "true", Bool(), "-",
                   "No radiation pressure in the bodies' shadows (umbra and "
                   "penumbra from the Sun's angular size).");
    cocoa::declare(prm, l + "Shadow edge width", "2", Double(), "m",
                   "Smallest width of the smooth shadow edge (the penumbra "
                   "is widened to it near the bodies, where it is thinner; "
                   "the impulse of a crossing is unchanged). A sharp edge "
                   "would stall the high-order integrator.");
    cocoa::declare(prm, l + "Radiation pressure constant", "1.19e-3", Double(),
                   "kg/m^2", "C_pr of beta = C_pr Q_pr / (2 rho s) (PHYSICS.md "
                             "section 5).");
    cocoa::declare(prm, l + "Radiation pressure efficiency", "1", Double(), "-",
                   "Q_pr, about 1 for grains much larger than the wavelength.");
    cocoa::declare(prm, l + "Tolerance", "1e-9", Double(), "-",
                   "Step-size criterion of the Gauss-Radau integrator (IAS15's "
                   "epsilon): the relative size of the last term of the "
                   "acceleration polynomial.");
    cocoa::declare(prm, l + "Switch distance", "30", Double(), "Hill radii",
                   "Distance from the barycentre, in Hill radii of the binary "
                   "about the Sun, beyond which a particle moves on a "
                   "heliocentric Kepler orbit with reduced solar gravity "
                   "(body gravity and shadows neglected there).");
    cocoa::declare(prm, l + "Maximum steps per particle", "2000000", Integer(1),
                   "-", "Safety limit; a particle that reaches it is reported "
                        "as stopped.");
  }

  LatePhase
  LatePhase::from_parameters(const Parameters &p)
  {
    const std::string l = "Dispersion/Late phase/";
    LatePhase         ph;
    ph.enabled = p.get_bool(l + "Enabled");
    auto &s    = ph.settings;
    s.output_times = p.get_doubles(l + "Output times");
    if (ph.enabled && s.output_times.empty())
      throw p.error(l + "Output times", "give at least one output time.");
    for (std::size_t i = 0; i < s.output_times.size(); ++i)
      if (!(s.output_times[i] >= 0) || (i > 0 && !(s.output_times[i] > s.output_times[i - 1])))
        throw p.error(l + "Output times",
                      "output times must be non-negative and increasing.");
    s.forces.body_gravity       = p.get_bool(l + "Body gravity");
    s.forces.solar_gravity      = p.get_bool(l + "Solar gravity");
    s.forces.radiation_pressure = p.get_bool(l + "Radiation pressure");
    s.forces.shadows            = p.get_bool(l + "Shadows");
    s.forces.shadow_edge_width  = p.positive(l + "Shadow edge width");
    s.C_pr = p.non_negative(l + "Radiation pressure constant");
    s.Q_pr = p.non_negative(l + "Radiation pressure efficiency");
    s.radau.tolerance = p.get_double(l + "Tolerance");
    if (!(s.radau.tolerance > 0 && s.radau.tolerance < 1e-2))
      throw p.error(l + "Tolerance", "the tolerance must be in (0, 1e-2).");
    s.switch_hill_radii = p.get_double(l + "Switch distance");
    if (!(s.switch_hill_radii >= 3))
      throw p.error(l + "Switch distance",
                    "the switch must be well outside the Hill sphere: at least 3 "
                    "Hill radii.");
    s.max_steps = p.get_integer(l + "Maximum steps per particle");
    return ph;
  }
} // namespace cocoa::dispersion
