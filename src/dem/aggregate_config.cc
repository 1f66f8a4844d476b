#include "dem/aggregate_config.h"

#include "dem/aggregate_stiffness.h"

#include "common/constants.h"
#include "common/error.h"
#include "common/hash.h"
#include "common/hdf5_file.h"
#include "dem/box_config.h"
#include "dem/contact_law.h"

#include <omp.h>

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

  void
  declare_aggregate(ParameterHandler &prm)
  {
    using P = Patterns::Double;
    using I = Patterns::Integer;
    const std::string A = "DEM/Aggregate/";
    declare(prm, A + "Maximum overlap", "0.01", P(0, 1), "-",
            "Linear spring-dashpot law: k_n is set so that the synthetic "
            "projectile (System/Projectile) hitting the largest grain head-on "
            "at its speed, or two of the largest grains meeting at that speed, "
            "overlap at most this fraction of the smallest radius: k_n = m* "
            "v0^2 / (f r_min)^2 (m*: the larger reduced mass). 0: use "
            "'DEM/Contact/Normal stiffness' (or the 'Target P speed'). The "
            "Hertz law keeps its Young modulus (the overlap at v0 is printed).");
    declare(prm, A + "Target P speed", "0", P(0), "m/s",
            "Linear spring-dashpot law: the small-strain P speed of the packed "
            "material; k_n = rho_g d (v_p / C)^2 (rho_g the grain density, d "
            "the number-mean grain diameter of DEM/Grains, C the 'P speed "
            "prefactor'), for the grain contacts and the projectile's alike; "
            "the time steps follow from it. 0: k_n from the 'Maximum overlap' "
            "or as given. Needs 'Maximum overlap' = 0.");
    declare(prm, A + "P speed prefactor", "1.646", P(0), "-",
            "C of the relation v_p = C sqrt(k_n / (rho_g d)) of a packed "
            "aggregate. The default is the weak-probe measurement on one "
            "packing of radii 1-2.5 m with n(r) ~ r^-3.5; another packing of "
            "the same grains gave 1.08-1.99 depending on its preparation and "
            "the probe's amplitude (doc/cross_validation.md, 'Stiffness from "
            "the material'): measure the speed of a run on the run itself.");
    declare(prm, A + "Gravity/Opening angle", "0.5", P(0, 1), "-",
            "theta of the Barnes-Hut tree: a node of side s whose centre of "
            "mass is delta off its centre acts as a multipole (monopole + "
            "quadrupole) on a leaf of grains if its centre of mass is farther "
            "than s/theta + delta from the leaf's bounding box. 0: direct "
            "summation (tests only).");
    declare(prm, A + "Gravity/Leaf size", "16", I(1, 1000), "-",
            "Most grains in a leaf of the gravity tree.");
    declare(prm, A + "Gravity/Update interval", "0.01", P(0), "s",
            "Simulated time between evaluations of the self-gravity in the "
            "run (impulse multiple time stepping, Tuckerman et al. 1992: half "
            "kicks of the gravity around the contact steps; at least one step).");
    declare(prm, A + "Projectile/Initial gap", "0.01", P(0), "m",
            "The projectile starts this far (along its path) from its first "
            "contact with a grain; its first contact is at t = gap / v0.");
    declare(prm, A + "Time/End time", "2.5", P(0), "s",
            "Simulated time after the start of the run (the projectile is "
            "about gap / v0 from contact at t = 0).");
    declare(prm, A + "Time/Impact phase duration", "0.2", P(0), "s",
            "The impact phase [0, this) uses 'Impact phase time step'; the "
            "later phase the 'Later phase time step'.");
    declare(prm, A + "Time/Impact phase time step", "0", P(0), "s",
            "Step of the impact phase (0: its limit, with the projectile speed "
            "as the largest impact speed and 'DEM/Time/Steps per collision'). "
            "A step above the limit is refused.");
    declare(prm, A + "Time/Later phase time step", "0", P(0), "s",
            "Step after the impact phase (0: its limit, with 'Later phase "
            "maximum speed' and 'Later phase steps per collision').");
    declare(prm, A + "Time/Later phase maximum speed", "5", P(0), "m/s",
            "Fastest collision expected after the impact phase (sets the Hertz "
            "collision-duration limit; the linear law's contact time does not "
            "depend on speed).");
    declare(prm, A + "Time/Later phase steps per collision", "10", P(1), "-",
            "N of the later phase: its step may not exceed the shortest "
            "collision duration / N.");
    declare(prm, A + "Ballistic distance", "200", P(0), "m",
            "Grains farther than this from the centre fly without collisions "
            "(they still feel the self-gravity).");
    declare(prm, A + "Receivers/Depth", "7", P(0), "m",
            "Grains whose centre lies at most this far below the sphere of "
            "the aggregate's radius are receivers.");
    declare(prm, A + "Receivers/Sample interval", "2e-3", P(0), "s",
            "Simulated time between receiver samples (at least one step).");
    declare(prm, A + "Receivers/Rise low", "1e-4", P(0), "m/s",
            "Rise time starts when |v_r| last leaves this value.");
    declare(prm, A + "Receivers/Rise high", "1e-3", P(0), "m/s",
            "Rise time ends when |v_r| first exceeds this value.");
    declare(prm, A + "Receivers/Arrival fraction", "0.05", P(0, 1), "-",
            "Arrival: first time |v| exceeds this fraction of the grain's peak |v|.");
    declare(prm, A + "Receivers/Cross-section times", "1, 2", Patterns::Anything(), "s",
            "Times of the radial-velocity cross-sections (comma-separated).");
    declare(prm, A + "Receivers/Cross-section points", "41", I(3, 1001), "-",
            "Grid points along each axis of the cross-section, from -R to R.");
    declare(prm, A + "Receivers/Cross-section half width", "0", P(0), "m",
            "Grains whose centre lies within this distance of the section "
            "plane and inside a grid cell are averaged into it (0: the larger "
            "of half a cell and r_max).");
    const std::string K = A + "Packing/";
    declare(prm, K + "Expected packing fraction", "0.55", P(0.05, 0.74), "-",
            "The cloud holds enough grains to fill a sphere of radius R + "
            "2 r_max at this packing fraction; the grains outside R after the "
            "collapse are removed. Lower it if the collapsed cloud is smaller "
            "than R.");
    declare(prm, K + "Cloud packing fraction", "0.25", P(0.01, 0.35), "-",
            "Packing fraction of the initial cloud (random sequential "
            "placement of the grains, largest first, in a sphere).");
    declare(prm, K + "Overlap under gravity", "0.01", P(0, 1), "-",
            "Softened stiffness of the collapse: the central pressure "
            "(2 pi/3) G rho_b^2 R^2 on a grain of mean radius would overlap it "
            "this fraction of r_min.");
    declare(prm, K + "Drag", "2e-3", P(0), "1/s",
            "Global drag -gamma v while the cloud collapses.");
    declare(prm, K + "Relaxation drag", "0.02", P(0), "1/s",
            "Global drag -gamma v (and on the spins) while the stiffness is "
            "raised. It damps what the contacts hardly damp: surface grains "
            "rocking in their pockets under the weak gravity (period of order "
            "2 pi sqrt(r / g), hundreds of seconds) and slow rolling; 0.02 1/s "
            "is near critical damping for them.");
    declare(prm, K + "Stiffening factor", "10", P(1.01), "-",
            "After the collapse the stiffness (k_n or Young modulus) is raised "
            "by this factor per stage, each stage relaxed until quiet, up to "
            "the real value.");
    declare(prm, K + "Quiet threshold", "1e-3", P(0), "-",
            "The collapse and each stiffening stage end when the mean kinetic "
            "energy per grain is below this times m g r (mean mass and radius, "
            "surface gravity G M / R^2).");
    declare(prm, K + "Final threshold", "1e-6", P(0), "-",
            "The last stage, with the real law, ends when the mean kinetic "
            "energy per grain is below this times m g r (or after the 'Final "
            "relaxation time'); velocities are then zeroed.");
    declare(prm, K + "Final relaxation time", "0.5", P(0), "s",
            "Longest simulated time of the last stage (at least two crossing "
            "times); its kinetic energy is printed and stored in the packing.");
    declare(prm, K + "Maximum time", "2e4", P(0), "s",
            "Longest simulated time of each packing phase (else the run fails).");
    declare(prm, K + "Gravity update steps", "10", I(1), "-",
            "Steps between evaluations of the self-gravity while packing.");
  }

  AggregateConfig
  read_aggregate(const Parameters &p, const System &system)
  {
    const std::string D = "DEM/", A = "DEM/Aggregate/", K = "DEM/Aggregate/Packing/";
    AggregateConfig   c;
    const long        threads = p.get_integer(D + "Threads");
    c.threads   = threads == 0 ? omp_get_num_procs() : static_cast<int>(threads);
    c.r_min     = p.positive(D + "Grains/Minimum radius");
    c.r_max     = p.positive(D + "Grains/Maximum radius");
    if (c.r_max < c.r_min)
      throw p.error(D + "Grains/Maximum radius",
                    "must not be smaller than 'Minimum radius' (" +
                      p.get(D + "Grains/Minimum radius") + ").");
    c.power_law   = p.get(D + "Grains/Radius distribution") == "power law";
    c.power_index = p.get_double(D + "Grains/Power-law index");
    c.radius      = system.dimorphos_radius;
    c.mass        = system.dimorphos_mass;
    c.G           = constants::G;
    if (c.r_max > 0.2 * c.radius)
      throw p.error(D + "Grains/Maximum radius",
                    "an aggregate of radius " + std::to_string(c.radius) +
                      " m (System/Dimorphos/Radius) needs grains of at most a "
                      "fifth of it.");

    auto &k = c.contact;
    k       = read_grain_contact(p, D);
    // No walls in open space; the wall law is never used.
    k.wall_young = k.young, k.wall_poisson = k.poisson, k.wall_damping = k.damping;
    c.max_overlap = p.get_double(A + "Maximum overlap");
    c.target_p_speed    = p.get_double(A + "Target P speed");
    c.p_speed_prefactor = p.positive(A + "P speed prefactor");
    c.mean_diameter = mean_grain_diameter(c.r_min, c.r_max, c.power_law, c.power_index);
    if (c.target_p_speed > 0 && k.law != ContactLawType::linear_spring_dashpot)
      throw p.error(A + "Target P speed",
                    "sets the stiffness of the linear spring-dashpot law only "
                    "(DEM/Contact/Law = '" + p.get(D + "Contact/Law") + "'); set it to 0.");
    if (c.target_p_speed > 0 && c.max_overlap > 0)
      throw p.error(A + "Target P speed",
                    "conflicts with 'DEM/Aggregate/Maximum overlap' = " +
                      p.get(A + "Maximum overlap") +
                      " (both set k_n): set the maximum overlap to 0.");
    c.skin        = p.positive(D + "Neighbour search/Skin");
    c.safety      = p.get_double(D + "Time/Safety factor");
    c.steps_per_collision       = p.get_double(D + "Time/Steps per collision");
    c.later_steps_per_collision = p.get_double(A + "Time/Later phase steps per collision");

    c.theta            = p.get_double(A + "Gravity/Opening angle");
    c.leaf_size        = static_cast<unsigned int>(p.get_integer(A + "Gravity/Leaf size"));
    c.gravity_interval = p.non_negative(A + "Gravity/Update interval");

    c.projectile = system.projectile;
    const auto n = system.impact_direction();
    c.impact_direction = {n[0], n[1], n[2]};
    c.initial_gap      = p.non_negative(A + "Projectile/Initial gap");

    c.end_time        = p.positive(A + "Time/End time");
    c.impact_duration = p.non_negative(A + "Time/Impact phase duration");
    c.impact_dt       = p.non_negative(A + "Time/Impact phase time step");
    c.later_dt        = p.non_negative(A + "Time/Later phase time step");
    c.later_v_max     = p.positive(A + "Time/Later phase maximum speed");
    c.ballistic_distance = p.positive(A + "Ballistic distance");
    if (c.ballistic_distance <= c.radius + 2 * c.r_max)
      throw p.error(A + "Ballistic distance",
                    "must exceed the aggregate's radius plus two grain diameters (" +
                      std::to_string(c.radius + 2 * c.r_max) + " m).");

    c.receiver_depth  = p.positive(A + "Receivers/Depth");
    c.sample_interval = p.positive(A + "Receivers/Sample interval");
    c.rise_low        = p.positive(A + "Receivers/Rise low");
    c.rise_high       = p.positive(A + "Receivers/Rise high");
    if (c.rise_high <= c.rise_low)
      throw p.error(A + "Receivers/Rise high", "must exceed Rise low.");
    c.arrival_fraction = p.get_double(A + "Receivers/Arrival fraction");
    c.section_times = p.non_negative_doubles(A + "Receivers/Cross-section times");
    c.section_points = static_cast<unsigned int>(p.get_integer(A + "Receivers/Cross-section points"));
    c.section_half_width = p.non_negative(A + "Receivers/Cross-section half width");
    c.snapshot_interval  = p.non_negative(D + "Output/Snapshot interval");
    c.progress_interval  = p.positive(D + "Output/Progress interval");
    c.checkpoint_interval = p.non_negative(D + "Checkpoint/Interval");
    c.resume              = p.get_bool(D + "Checkpoint/Resume");
    c.checkpoint_at_signal = p.get_bool(D + "Checkpoint/At signal");

    auto &g             = c.packing;
    g.seed              = static_cast<unsigned long>(p.get_integer(D + "Packing/Seed"));
    g.file              = p.get(D + "Packing/File");
    g.only              = p.get_bool(D + "Packing/Stop after packing");
    g.expected_fraction = p.get_double(K + "Expected packing fraction");
    g.cloud_fraction    = p.get_double(K + "Cloud packing fraction");
    if (g.cloud_fraction >= g.expected_fraction)
      throw p.error(K + "Cloud packing fraction",
                    "the initial cloud must be looser than the expected packing "
                    "fraction (" + p.get(K + "Expected packing fraction") + ").");
    g.gravity_overlap = p.positive(K + "Overlap under gravity");
    g.drag            = p.non_negative(K + "Drag");
    g.relaxation_drag = p.non_negative(K + "Relaxation drag");
    g.stiffening      = p.get_double(K + "Stiffening factor");
    g.threshold       = p.positive(K + "Quiet threshold");
    g.final_threshold = p.positive(K + "Final threshold");
    g.max_time        = p.positive(K + "Maximum time");
    g.final_time      = p.non_negative(K + "Final relaxation time");
    g.gravity_steps   = static_cast<unsigned int>(p.get_integer(K + "Gravity update steps"));

    // The steps are checked before any work, with the density of the packing
    // to be reused or, if it is still to be made, the expected density
    // (checked again once the packing exists).
    double rho = c.expected_density();
    if (!g.file.empty() && std::filesystem::exists(g.file))
      {
        H5Reader h5(g.file);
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

    std::string key;
    for (const char *e :
         {"DEM/Grains/Minimum radius", "DEM/Grains/Maximum radius",
          "DEM/Grains/Radius distribution", "DEM/Grains/Power-law index",
          "DEM/Contact/Law", "DEM/Contact/Young modulus", "DEM/Contact/Poisson ratio",
          "DEM/Contact/Damping constant", "DEM/Contact/Normal stiffness",
          "DEM/Contact/Restitution coefficient", "DEM/Contact/Stiffness ratio",
          "DEM/Contact/Friction coefficient", "DEM/Contact/Tangential damping ratio",
          "DEM/Contact/Rolling friction coefficient", "DEM/Contact/Rotation",
          "DEM/Neighbour search/Skin", "DEM/Time/Safety factor",
          "DEM/Time/Steps per collision", "DEM/Packing/Seed",
          "DEM/Aggregate/Maximum overlap", "DEM/Aggregate/Gravity/Opening angle",
          "DEM/Aggregate/Gravity/Leaf size", "System/Dimorphos/Radius",
          "System/Dimorphos/Mass"})
      key += std::string(e) + "=" + p.get(e) + "\n";
    // The projectile sets k_n (maximum overlap) and the last packing stage's
    // step unless k_n comes from the target P speed.
    if (c.target_p_speed > 0)
      for (const char *e : {"DEM/Aggregate/Target P speed", "DEM/Aggregate/P speed prefactor"})
        key += std::string(e) + "=" + p.get(e) + "\n";
    else
      for (const char *e :
           {"System/Projectile/Spacecraft mass", "System/Projectile/Spacecraft speed",
            "System/Projectile/Kinetic energy fraction", "System/Projectile/Restitution coefficient",
            "System/Projectile/Momentum enhancement factor", "System/Projectile/Density"})
        key += std::string(e) + "=" + p.get(e) + "\n";
    for (const char *e : {"Expected packing fraction", "Cloud packing fraction",
                          "Overlap under gravity", "Drag", "Relaxation drag", "Stiffening factor",
                          "Quiet threshold", "Final threshold", "Final relaxation time", "Maximum time",
                          "Gravity update steps"})
      key += K + e + "=" + p.get(K + e) + "\n";
    c.packing_hash = hash_string("aggregate\n" + key);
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
        const double m_eff =
          std::max(reduced(projectile.mass, m_big), reduced(m_big, m_big));
        const double d = max_overlap * r_min;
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
          const auto law = HertzViscoelastic::from_materials(k.young, k.poisson, k.young,
                                                             k.poisson, k.damping);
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
    checked_step(double dt, const TimeStepLimit &l, const char *phase, double v,
                 double n, double safety)
    {
      if (dt == 0)
        return l.limit;
      if (dt > l.limit)
        {
          std::ostringstream os;
          os << "the " << phase << " step " << dt << " s exceeds its stability limit "
             << l.limit << " s (Rayleigh time " << l.rayleigh << " s x safety factor "
             << safety << ", shortest collision " << l.collision << " s / " << n
             << " steps, at impact speed " << v << " m/s).";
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
