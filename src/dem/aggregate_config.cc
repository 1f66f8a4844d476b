#include "dem/aggregate_config.h"

#include "dem/aggregate_stiffness.h"

#include "common/constants.h"
#include "common/error.h"
#include "common/hash.h"
#include "common/hdf5_file.h"
#include "dem/box_config.h"
#include "dem/contact_law.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace cocoa::dem
{
  namespace
  {
    double
    sphere_mass(double rho, double r)
    {
      return rho * 4.0 / 3.0 * M_PI * r * r * r;
    }
    double
    reduced(double a, double b)
    {
      return a * b / (a + b);
    }
  } // namespace

  namespace
  {
    const std::string D = "DEM/", A = "DEM/Aggregate/", K = "DEM/Aggregate/Packing/";

    void
    bind_stiffness(ParameterBinding &b, AggregateConfig &c)
    {
      b.number(A + "Maximum overlap", c.max_overlap, closed(0, 1), "-",
               "Linear spring-dashpot law: k_n is set so that the synthetic "
               "projectile (System/Projectile) hitting the largest grain head-on "
               "at its speed, or two of the largest grains meeting at that speed, "
               "overlap at most this fraction of the smallest radius: k_n = m* "
               "v0^2 / (f r_min)^2 (m*: the larger reduced mass). 0: use "
               "'DEM/Contact/Normal stiffness' (or the 'Target P speed'). The "
               "Hertz law keeps its Young modulus (the overlap at v0 is printed).");
      b.number(A + "Target P speed", c.target_p_speed, closed(0), "m/s",
               "Linear spring-dashpot law: the small-strain P speed of the packed "
               "material; k_n = rho_g d (v_p / C)^2 (rho_g the grain density, d "
               "the number-mean grain diameter of DEM/Grains, C the 'P speed "
               "prefactor'), for the grain contacts and the projectile's alike; "
               "the time steps follow from it. 0: k_n from the 'Maximum overlap' "
               "or as given. Needs 'Maximum overlap' = 0.");
      b.number(A + "P speed prefactor", c.p_speed_prefactor, positive(), "-",
               "C of the relation v_p = C sqrt(k_n / (rho_g d)) of a packed "
               "aggregate. The default is the weak-probe measurement on one "
               "packing of radii 1-2.5 m with n(r) ~ r^-3.5; another packing of "
               "the same grains gave 1.08-1.99 depending on its preparation and "
               "the probe's amplitude (doc/cross_validation.md, 'Stiffness from "
               "the material'): measure the speed of a run on the run itself.");
    }

    void
    bind_gravity(ParameterBinding &b, AggregateConfig &c)
    {
      b.number(A + "Gravity/Opening angle", c.theta, closed(0, 1), "-",
               "theta of the Barnes-Hut tree: a node of side s whose centre of "
               "mass is delta off its centre acts as a multipole (monopole + "
               "quadrupole) on a leaf of grains if its centre of mass is farther "
               "than s/theta + delta from the leaf's bounding box. 0: direct "
               "summation (tests only).");
      b.integer(A + "Gravity/Leaf size", c.leaf_size, Patterns::Integer(1, 1000), "-",
                "Most grains in a leaf of the gravity tree.");
      b.number(A + "Gravity/Update interval", c.gravity_interval, non_negative(), "s",
               "Simulated time between evaluations of the self-gravity in the "
               "run (impulse multiple time stepping, Tuckerman et al. 1992: half "
               "kicks of the gravity around the contact steps; at least one step).");
      b.number(A + "Projectile/Initial gap", c.initial_gap, non_negative(), "m",
               "The projectile starts this far (along its path) from its first "
               "contact with a grain; its first contact is at t = gap / v0.");
      b.number(A + "Ballistic distance", c.ballistic_distance, positive(), "m",
               "Grains farther than this from the centre fly without collisions "
               "(they still feel the self-gravity).");
    }

    void
    bind_time(ParameterBinding &b, AggregateConfig &c)
    {
      const std::string T = A + "Time/";
      b.number(T + "End time", c.end_time, positive(), "s",
               "Simulated time after the start of the run (the projectile is "
               "about gap / v0 from contact at t = 0).");
      b.number(T + "Impact phase duration", c.impact_duration, non_negative(), "s",
               "The impact phase [0, this) uses 'Impact phase time step'; the "
               "later phase the 'Later phase time step'.");
      b.number(T + "Impact phase time step", c.impact_dt, non_negative(), "s",
               "Step of the impact phase (0: its limit, with the projectile speed "
               "as the largest impact speed and 'DEM/Time/Steps per collision'). "
               "A step above the limit is refused.");
      b.number(T + "Later phase time step", c.later_dt, non_negative(), "s",
               "Step after the impact phase (0: its limit, with 'Later phase "
               "maximum speed' and 'Later phase steps per collision').");
      b.number(T + "Later phase maximum speed", c.later_v_max, positive(), "m/s",
               "Fastest collision expected after the impact phase (sets the Hertz "
               "collision-duration limit; the linear law's contact time does not "
               "depend on speed).");
      b.number(T + "Later phase steps per collision", c.later_steps_per_collision, closed(1), "-",
               "N of the later phase: its step may not exceed the shortest "
               "collision duration / N.");
    }

    void
    bind_receivers(ParameterBinding &b, AggregateConfig &c)
    {
      const std::string R = A + "Receivers/";
      b.number(R + "Depth", c.receiver_depth, positive(), "m",
               "Grains whose centre lies at most this far below the sphere of "
               "the aggregate's radius are receivers.");
      b.number(R + "Sample interval", c.sample_interval, positive(), "s",
               "Simulated time between receiver samples (at least one step).");
      b.number(R + "Rise low", c.rise_low, positive(), "m/s",
               "Rise time starts when |v_r| last leaves this value.");
      b.number(R + "Rise high", c.rise_high, positive(), "m/s",
               "Rise time ends when |v_r| first exceeds this value.");
      b.number(R + "Arrival fraction", c.arrival_fraction, closed(0, 1), "-",
               "Arrival: first time |v| exceeds this fraction of the grain's peak |v|.");
      b.numbers(R + "Cross-section times", c.section_times, non_negative(), "s",
                "Times of the radial-velocity cross-sections (comma-separated).");
      b.integer(R + "Cross-section points", c.section_points, Patterns::Integer(3, 1001), "-",
                "Grid points along each axis of the cross-section, from -R to R.");
      b.number(R + "Cross-section half width", c.section_half_width, non_negative(), "m",
               "Grains whose centre lies within this distance of the section "
               "plane and inside a grid cell are averaged into it (0: the larger "
               "of half a cell and r_max).");
    }

    void
    bind_cloud(ParameterBinding &b, AggregatePackingSettings &g)
    {
      b.number(K + "Expected packing fraction", g.expected_fraction, closed(0.05, 0.74), "-",
               "The cloud holds enough grains to fill a sphere of radius R + "
               "2 r_max at this packing fraction; the grains outside R after the "
               "collapse are removed. Lower it if the collapsed cloud is smaller "
               "than R.");
      b.number(K + "Cloud packing fraction", g.cloud_fraction, closed(0.01, 0.35), "-",
               "Packing fraction of the initial cloud (random sequential "
               "placement of the grains, largest first, in a sphere).");
      b.number(K + "Overlap under gravity", g.gravity_overlap, positive_at_most(1), "-",
               "Softened stiffness of the collapse: the central pressure "
               "(2 pi/3) G rho_b^2 R^2 on a grain of mean radius would overlap it "
               "this fraction of r_min.");
      b.number(K + "Drag", g.drag, non_negative(), "1/s",
               "Global drag -gamma v while the cloud collapses.");
      b.number(K + "Relaxation drag", g.relaxation_drag, non_negative(), "1/s",
               "Global drag -gamma v (and on the spins) while the stiffness is "
               "raised. It damps what the contacts hardly damp: surface grains "
               "rocking in their pockets under the weak gravity (period of order "
               "2 pi sqrt(r / g), hundreds of seconds) and slow rolling; 0.02 1/s "
               "is near critical damping for them.");
      b.number(K + "Stiffening factor", g.stiffening, closed(1.01), "-",
               "After the collapse the stiffness (k_n or Young modulus) is raised "
               "by this factor per stage, each stage relaxed until quiet, up to "
               "the real value.");
    }

    void
    bind_relaxation(ParameterBinding &b, AggregatePackingSettings &g)
    {
      b.number(K + "Quiet threshold", g.threshold, positive(), "-",
               "The collapse and each stiffening stage end when the mean kinetic "
               "energy per grain is below this times m g r (mean mass and radius, "
               "surface gravity G M / R^2).");
      b.number(K + "Final threshold", g.final_threshold, positive(), "-",
               "The last stage, with the real law, ends when the mean kinetic "
               "energy per grain is below this times m g r (or after the 'Final "
               "relaxation time'); velocities are then zeroed.");
      b.number(K + "Final relaxation time", g.final_time, non_negative(), "s",
               "Longest simulated time of the last stage (at least two crossing "
               "times); its kinetic energy is printed and stored in the packing.");
      b.number(K + "Maximum time", g.max_time, positive(), "s",
               "Longest simulated time of each packing phase (else the run fails).");
      b.integer(K + "Gravity update steps", g.gravity_steps, Patterns::Integer(1), "-",
                "Steps between evaluations of the self-gravity while packing.");
    }

    /// The checks that involve more than one entry (or the System section).
    void
    check_aggregate(const Parameters &p, const AggregateConfig &c)
    {
      if (c.r_max < c.r_min)
        throw p.error(D + "Grains/Maximum radius", "must not be smaller than 'Minimum radius' (" +
                                                     p.get(D + "Grains/Minimum radius") + ").");
      if (c.r_max > 0.2 * c.radius)
        throw p.error(D + "Grains/Maximum radius",
                      "an aggregate of radius " + std::to_string(c.radius) +
                        " m (System/Dimorphos/Radius) needs grains of at most a "
                        "fifth of it.");
      if (c.target_p_speed > 0 && c.contact.law != ContactLawType::linear_spring_dashpot)
        throw p.error(A + "Target P speed",
                      "sets the stiffness of the linear spring-dashpot law only "
                      "(DEM/Contact/Law = '" +
                        p.get(D + "Contact/Law") + "'); set it to 0.");
      if (c.target_p_speed > 0 && c.max_overlap > 0)
        throw p.error(A + "Target P speed", "conflicts with 'DEM/Aggregate/Maximum overlap' = " +
                                              p.get(A + "Maximum overlap") +
                                              " (both set k_n): set the maximum overlap to 0.");
      if (c.ballistic_distance <= c.radius + 2 * c.r_max)
        throw p.error(A + "Ballistic distance",
                      "must exceed the aggregate's radius plus two grain diameters (" +
                        std::to_string(c.radius + 2 * c.r_max) + " m).");
      if (c.rise_high <= c.rise_low)
        throw p.error(A + "Receivers/Rise high", "must exceed Rise low.");
      if (c.packing.cloud_fraction >= c.packing.expected_fraction)
        throw p.error(K + "Cloud packing fraction",
                      "the initial cloud must be looser than the expected packing "
                      "fraction (" +
                        p.get(K + "Expected packing fraction") + ").");
    }

    /// The steps are checked before any work, with the density of the
    /// packing to be reused or, if it is still to be made, the expected
    /// density (checked again once the packing exists).
    void
    check_steps(const Parameters &p, const AggregateConfig &c)
    {
      double rho = c.expected_density();
      if (!c.packing.file.empty() && std::filesystem::exists(c.packing.file))
        {
          H5Reader h5(c.packing.file);
          if (h5.has_attribute("grain_density_kg_m3"))
            rho = h5.number_attribute("grain_density_kg_m3");
        }
      try
        {
          (void)c.impact_step(rho);
        }
      catch (const RunError &e)
        {
          throw p.error(A + "Time/Impact phase time step", e.what());
        }
      try
        {
          (void)c.later_step(rho);
        }
      catch (const RunError &e)
        {
          throw p.error(A + "Time/Later phase time step", e.what());
        }
    }

    std::string
    packing_hash(const Parameters &p, const AggregateConfig &c)
    {
      std::string key;
      for (const char *e : {"DEM/Grains/Minimum radius",
                            "DEM/Grains/Maximum radius",
                            "DEM/Grains/Radius distribution",
                            "DEM/Grains/Power-law index",
                            "DEM/Contact/Law",
                            "DEM/Contact/Young modulus",
                            "DEM/Contact/Poisson ratio",
                            "DEM/Contact/Damping constant",
                            "DEM/Contact/Normal stiffness",
                            "DEM/Contact/Restitution coefficient",
                            "DEM/Contact/Stiffness ratio",
                            "DEM/Contact/Friction coefficient",
                            "DEM/Contact/Tangential damping ratio",
                            "DEM/Contact/Rolling friction coefficient",
                            "DEM/Contact/Rotation",
                            "DEM/Neighbour search/Skin",
                            "DEM/Time/Safety factor",
                            "DEM/Time/Steps per collision",
                            "DEM/Packing/Seed",
                            "DEM/Aggregate/Maximum overlap",
                            "DEM/Aggregate/Gravity/Opening angle",
                            "DEM/Aggregate/Gravity/Leaf size",
                            "System/Dimorphos/Radius",
                            "System/Dimorphos/Mass"})
        key += std::string(e) + "=" + p.get(e) + "\n";
      // The projectile sets k_n (maximum overlap) and the last packing
      // stage's step unless k_n comes from the target P speed.
      if (c.target_p_speed > 0)
        for (const char *e : {"DEM/Aggregate/Target P speed", "DEM/Aggregate/P speed prefactor"})
          key += std::string(e) + "=" + p.get(e) + "\n";
      else
        for (const char *e :
             {"System/Projectile/Spacecraft mass", "System/Projectile/Spacecraft speed",
              "System/Projectile/Kinetic energy fraction",
              "System/Projectile/Restitution coefficient",
              "System/Projectile/Momentum enhancement factor", "System/Projectile/Density"})
          key += std::string(e) + "=" + p.get(e) + "\n";
      for (const char *e :
           {"Expected packing fraction", "Cloud packing fraction", "Overlap under gravity", "Drag",
            "Relaxation drag", "Stiffening factor", "Quiet threshold", "Final threshold",
            "Final relaxation time", "Maximum time", "Gravity update steps"})
        key += K + e + "=" + p.get(K + e) + "\n";
      return hash_string("aggregate\n" + key);
    }
  } // namespace

  void
  bind_aggregate(ParameterBinding &b, AggregateConfig &c)
  {
    bind_stiffness(b, c);
    bind_gravity(b, c);
    bind_time(b, c);
    bind_receivers(b, c);
    bind_cloud(b, c.packing);
    bind_relaxation(b, c.packing);
  }

  void
  bind_aggregate_shared(ParameterBinding &b, AggregateConfig &c)
  {
    bind_shared(b, {c.requested_threads, c.r_min, c.r_max, c.power_law, c.power_index, c.contact,
                    c.skin, c.safety, c.steps_per_collision, c.packing.seed, c.packing.file,
                    c.packing.only, c.snapshot_interval, c.progress_interval, c.checkpoint_interval,
                    c.resume, c.checkpoint_at_signal});
  }

  void
  declare_aggregate(ParameterHandler &prm)
  {
    ParameterBinding b(prm);
    AggregateConfig  defaults;
    bind_aggregate(b, defaults);
  }

  AggregateConfig
  read_aggregate(const Parameters &p, const System &system)
  {
    AggregateConfig  c;
    ParameterBinding b(p);
    bind_aggregate_shared(b, c);
    bind_aggregate(b, c);
    c.threads = resolved_threads(c.requested_threads);
    c.radius  = system.dimorphos_radius;
    c.mass    = system.dimorphos_mass;
    c.G       = constants::G;
    // No walls in open space; the wall law is never used.
    auto &k      = c.contact;
    k.wall_young = k.young, k.wall_poisson = k.poisson, k.wall_damping = k.damping;
    c.mean_diameter    = mean_grain_diameter(c.r_min, c.r_max, c.power_law, c.power_index);
    c.projectile       = system.projectile;
    const auto n       = system.impact_direction();
    c.impact_direction = {n[0], n[1], n[2]};
    check_aggregate(p, c);
    check_steps(p, c);
    c.packing_hash = packing_hash(p, c);
    return c;
  }

  double
  AggregateConfig::expected_density() const
  {
    return mass / (packing.expected_fraction * 4.0 / 3.0 * M_PI * radius * radius * radius);
  }

  ContactSettings
  AggregateConfig::contacts_for(double rho) const
  {
    ContactSettings k = contact;
    if (k.law == ContactLawType::linear_spring_dashpot && target_p_speed > 0)
      k.normal_stiffness =
        stiffness_for_p_speed(target_p_speed, rho, mean_diameter, p_speed_prefactor);
    else if (k.law == ContactLawType::linear_spring_dashpot && max_overlap > 0)
      {
        const double m_big = sphere_mass(rho, r_max);
        const double m_eff = std::max(reduced(projectile.mass, m_big), reduced(m_big, m_big));
        const double d     = max_overlap * r_min;
        k.normal_stiffness = m_eff * projectile.speed * projectile.speed / (d * d);
      }
    return k;
  }

  double
  AggregateConfig::projectile_overlap(double rho) const
  {
    const ContactSettings k = contacts_for(rho);
    if (k.law != ContactLawType::linear_spring_dashpot)
      return 0;
    const double m = reduced(projectile.mass, sphere_mass(rho, r_max));
    return projectile.speed * std::sqrt(m / k.normal_stiffness);
  }

  namespace
  {
    /// The grains' limit, and the projectile hitting the smallest grain.
    TimeStepLimit
    with_projectile(const ContactSettings &k, double r_min, double rho, const Projectile &pj,
                    double v, double safety, double n)
    {
      TimeStepLimit l   = time_step_limit(k, r_min, rho, v, safety, n);
      const double  m   = reduced(pj.mass, sphere_mass(rho, r_min));
      double        t_p = 0;
      if (k.law == ContactLawType::linear_spring_dashpot)
        t_p = M_PI * std::sqrt(m / k.normal_stiffness);
      else
        {
          const auto law =
            HertzViscoelastic::from_materials(k.young, k.poisson, k.young, k.poisson, k.damping);
          t_p = hertz_contact_duration(law.k_hertz * std::sqrt(reduced(pj.radius, r_min)), m, v);
        }
      l.collision = std::min(l.collision, t_p);
      l.limit     = std::min(l.limit, t_p / n);
      return l;
    }
  } // namespace

  TimeStepLimit
  AggregateConfig::impact_limit(double rho) const
  {
    return with_projectile(contacts_for(rho), r_min, rho, projectile, projectile.speed, safety,
                           steps_per_collision);
  }

  TimeStepLimit
  AggregateConfig::later_limit(double rho) const
  {
    return with_projectile(contacts_for(rho), r_min, rho, projectile, later_v_max, safety,
                           later_steps_per_collision);
  }

  namespace
  {
    double
    checked_step(double dt, const TimeStepLimit &l, const char *phase, double v, double n,
                 double safety)
    {
      if (dt == 0)
        return l.limit;
      if (dt > l.limit)
        {
          std::ostringstream os;
          os << "the " << phase << " step " << dt << " s exceeds its stability limit " << l.limit
             << " s (Rayleigh time " << l.rayleigh << " s x safety factor " << safety
             << ", shortest collision " << l.collision << " s / " << n << " steps, at impact speed "
             << v << " m/s).";
          throw RunError(os.str());
        }
      return dt;
    }
  } // namespace

  double
  AggregateConfig::impact_step(double rho) const
  {
    return checked_step(impact_dt, impact_limit(rho), "impact-phase", projectile.speed,
                        steps_per_collision, safety);
  }

  double
  AggregateConfig::later_step(double rho) const
  {
    return checked_step(later_dt, later_limit(rho), "later-phase", later_v_max,
                        later_steps_per_collision, safety);
  }
} // namespace cocoa::dem
