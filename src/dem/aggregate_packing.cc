#include "dem/aggregate_packing.h"

#include "common/error.h"
#include "common/progress.h"
#include "dem/radius_distribution.h"
#include "dem/random.h"
#include "dem/self_gravity.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numeric>
#include <sstream>

namespace cocoa::dem
{
  namespace
  {
    constexpr double four_thirds_pi = 4.0 / 3.0 * M_PI;

    double
    ball_volume(double r)
    {
      return four_thirds_pi * r * r * r;
    }

    /// Random sequential placement of spheres of @p radii (largest first) in
    /// a ball of radius @p R0 centred at the origin.
    std::vector<Vec3>
    random_cloud(const std::vector<double> &radii, double R0, double r_max, Random &rng)
    {
      const double                            cell = 2 * r_max;
      const int                               ng   = static_cast<int>(std::ceil(2 * R0 / cell)) + 1;
      std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(ng) * ng * ng);
      auto                                    index = [&](double v) {
        return std::clamp(static_cast<int>(std::floor((v + R0) / cell)), 0, ng - 1);
      };
      std::vector<Vec3> x;
      x.reserve(radii.size());
      for (std::size_t i = 0; i < radii.size(); ++i)
        {
          const double r = radii[i], reach = R0 - r;
          bool         placed = false;
          for (int attempt = 0; attempt < 1000000 && !placed; ++attempt)
            {
              const Vec3 p{reach * (2 * rng.uniform() - 1), reach * (2 * rng.uniform() - 1),
                           reach * (2 * rng.uniform() - 1)};
              if (dot(p, p) > reach * reach)
                continue;
              const int cx = index(p.x), cy = index(p.y), cz = index(p.z);
              bool      free = true;
              for (int a = std::max(0, cx - 1); free && a <= std::min(ng - 1, cx + 1); ++a)
                for (int b = std::max(0, cy - 1); free && b <= std::min(ng - 1, cy + 1); ++b)
                  for (int d = std::max(0, cz - 1); free && d <= std::min(ng - 1, cz + 1); ++d)
                    for (const std::uint32_t j :
                         cells[(static_cast<std::size_t>(d) * ng + b) * ng + a])
                      {
                        const Vec3   e = p - x[j];
                        const double s = r + radii[j];
                        if (dot(e, e) < s * s)
                          {
                            free = false;
                            break;
                          }
                      }
              if (!free)
                continue;
              cells[(static_cast<std::size_t>(cz) * ng + cy) * ng + cx].push_back(
                static_cast<std::uint32_t>(i));
              x.push_back(p);
              placed = true;
            }
          if (!placed)
            throw RunError("Could not place grain " + std::to_string(i) + " of " +
                           std::to_string(radii.size()) +
                           " in the initial cloud: lower "
                           "'DEM/Aggregate/Packing/Cloud packing fraction'.");
        }
      return x;
    }

    /// Remove the rigid-body motion of the grains (the velocity of the
    /// centre of mass and the rigid rotation omega = I^-1 L about it): the
    /// contacts cannot damp it and the tree's small force errors feed it, so
    /// the relaxation would otherwise wait for the global drag. Returns the
    /// kinetic energy removed [J].
    double
    remove_rigid_motion(Particles &p)
    {
      double M = 0;
      Vec3   mx, mv;
      for (std::size_t i = 0; i < p.size(); ++i)
        {
          M += p.mass[i];
          mx += p.mass[i] * Vec3{p.xr[i].x, p.xr[i].y, p.xr[i].z};
          mv += p.mass[i] * p.v[i];
        }
      if (!(M > 0))
        return 0;
      const Vec3 c = (1 / M) * mx, vc = (1 / M) * mv;
      Vec3       L;
      double     I[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
      for (std::size_t i = 0; i < p.size(); ++i)
        {
          const Vec3   r{p.xr[i].x - c.x, p.xr[i].y - c.y, p.xr[i].z - c.z};
          const double m = p.mass[i], r2 = dot(r, r);
          L += m * cross(r, p.v[i] - vc);
          const double q[3] = {r.x, r.y, r.z};
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
              I[a][b] += m * ((a == b ? r2 : 0.0) - q[a] * q[b]);
        }
      // omega = I^-1 L by Cramer's rule (I is positive definite for three
      // or more grains not on a line).
      auto det3 = [](const double A[3][3]) {
        return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
               A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
      };
      const double det = det3(I);
      Vec3         omega;
      if (det > 0)
        {
          const double l[3] = {L.x, L.y, L.z};
          double       w[3];
          for (int col = 0; col < 3; ++col)
            {
              double A[3][3];
              for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                  A[a][b] = b == col ? l[a] : I[a][b];
              w[col] = det3(A) / det;
            }
          omega = {w[0], w[1], w[2]};
        }
      const double e0 = p.kinetic_energy();
      for (std::size_t i = 0; i < p.size(); ++i)
        {
          const Vec3 r{p.xr[i].x - c.x, p.xr[i].y - c.y, p.xr[i].z - c.z};
          p.v[i] -= vc + cross(omega, r);
        }
      return std::max(0.0, e0 - p.kinetic_energy());
    }

    /// Run @p sim with gravity until at least @p min_time has passed and the
    /// mean kinetic energy per grain is below @p quiet [J]; the rigid-body
    /// motion is removed after every chunk of steps. After @p max_time: a
    /// RunError, or (@p stop_at_max) the end of the phase.
    double
    settle(Simulation &sim, SelfGravity &gravity, unsigned long k, double quiet, double min_time,
           double max_time, const std::string &phase, bool verbose, bool stop_at_max = false)
    {
      const double        t0    = sim.time();
      const auto          n     = static_cast<double>(sim.grains().size());
      const unsigned long chunk = 20 * k;
      Progress            progress("packing: " + phase, 0, verbose, 10.0);
      while (true)
        {
          gravity.advance_smooth(sim, chunk, k);
          const double       rigid = remove_rigid_motion(sim.grains());
          const double       e     = sim.grains().kinetic_energy() / n;
          std::ostringstream os;
          os << "mean kinetic energy per grain " << e << " J (quiet below " << quiet << " after "
             << min_time << " s; rigid motion removed " << rigid / n << " J)";
          progress.update(sim.step(), sim.time() - t0, os.str());
          if (sim.time() - t0 >= min_time && e < quiet)
            break;
          if (!std::isfinite(e))
            throw RunError("The aggregate's packing became unstable during " + phase +
                           " (non-finite kinetic energy).");
          if (sim.time() - t0 > max_time && stop_at_max)
            {
              if (verbose)
                std::cout << "packing: " << phase << " ended after " << sim.time() - t0 << " s ("
                          << os.str() << ")" << std::endl;
              break;
            }
          if (sim.time() - t0 > max_time)
            throw RunError(
              "The aggregate's packing did not become quiet during " + phase +
              " within 'DEM/Aggregate/Packing/Maximum time' = " + std::to_string(max_time) +
              " s (" + os.str() + "). Raise the drag or the maximum time.");
        }
      return sim.time() - t0;
    }

    /// The contact law scaled in stiffness by @p factor (k_n, or the Young
    /// modulus of the Hertz law).
    ContactSettings
    scaled(const ContactSettings &c, double factor)
    {
      ContactSettings s = c;
      s.normal_stiffness *= factor;
      s.young *= factor;
      s.wall_young *= factor;
      return s;
    }

    /// 1. Radii, largest first, until the grains would fill a sphere of
    /// radius R + 2 r_max at the expected packing fraction; @p volume: theirs
    /// [m^3].
    std::vector<double>
    draw_radii(const AggregateConfig &c, Random &rng, double &volume)
    {
      const double target = c.packing.expected_fraction * ball_volume(c.radius + 2 * c.r_max);
      std::vector<double> radii;
      volume = 0;
      while (volume < target)
        {
          radii.push_back(draw_radius(c.r_min, c.r_max, c.power_law, c.power_index, rng));
          volume += ball_volume(radii.back());
          if (radii.size() > 50000000)
            throw RunError("The aggregate would need more than 5e7 grains: use larger radii.");
        }
      std::sort(radii.begin(), radii.end(), std::greater<double>());
      return radii;
    }

    /// The collapse's soft contacts, step and drag.
    struct Collapse
    {
      SimulationSettings s;
      double             soft_factor = 1; ///< stiffness of the collapse / real
      TimeStepLimit      lim;
    };

    /// 3. The contacts softened so that the central pressure of the body
    /// would overlap a grain of mean radius @p r_mean by `Overlap under
    /// gravity` r_min (@p real0: the real law at the cloud's density
    /// @p rho_cloud); the step for the fall of a cloud of radius @p R0 and
    /// grain volume @p volume.
    Collapse
    collapse_settings(const AggregateConfig &c, const ContactSettings &real0, double r_mean,
                      double rho_cloud, double volume, double R0)
    {
      const double R     = c.radius;
      const double rho_b = c.mass / ball_volume(R);
      const double p_c   = 2 * M_PI / 3 * c.G * rho_b * rho_b * R * R;
      const double force = p_c * M_PI * r_mean * r_mean;
      const double delta = c.packing.gravity_overlap * c.r_min;
      Collapse     k;
      if (real0.law == ContactLawType::linear_spring_dashpot)
        k.soft_factor = std::min(1.0, force / delta / real0.normal_stiffness);
      else
        {
          const double e_star = 3 * force / (4 * std::sqrt(0.5 * r_mean) * std::pow(delta, 1.5));
          k.soft_factor =
            std::min(1.0, 2 * (1 - real0.poisson * real0.poisson) * e_star / real0.young);
        }
      const double v_fall  = std::sqrt(2 * c.G * rho_cloud * volume / R0);
      k.s.domain.open      = true;
      k.s.contact          = scaled(real0, k.soft_factor);
      k.s.gravity          = {0, 0, 0};
      k.s.drag             = c.packing.drag;
      k.s.skin             = c.skin;
      k.s.threads          = c.threads;
      k.s.ballistic_height = std::numeric_limits<double>::infinity();
      k.lim  = time_step_limit(k.s.contact, c.r_min, rho_cloud, std::max(v_fall, 1e-3), c.safety,
                               c.steps_per_collision);
      k.s.dt = k.lim.limit;
      return k;
    }

    /// 4. What is left of the collapsed cloud inside the sphere of radius R
    /// about its centre of mass, centred, with its springs.
    struct Carved
    {
      Particles                  body;
      std::vector<std::uint32_t> spring_ids;
      std::vector<Vec3>          springs;
      double                     rho    = 0; ///< grain density M / grain volume [kg/m^3]
      double                     volume = 0; ///< grain volume [m^3]
    };

    /// RunError if the collapsed @p cloud (centre of mass @p centre) is
    /// smaller than the aggregate; returns the grains wholly inside R and
    /// their volume.
    std::vector<std::uint32_t>
    inside(const AggregateConfig &c, const Particles &cloud, const Vec3 &centre, double &kept_v,
           bool verbose)
    {
      std::vector<std::uint32_t> keep;
      const double               R       = c.radius;
      double                     inner_v = 0, shell_v = 0;
      kept_v            = 0;
      const double r_in = R - 3 * c.r_max, r_out = R - c.r_max;
      for (std::size_t i = 0; i < cloud.size(); ++i)
        {
          const Vec3   d{cloud.xr[i].x - centre.x, cloud.xr[i].y - centre.y,
                       cloud.xr[i].z - centre.z};
          const double dist = norm(d), vol = ball_volume(cloud.xr[i].r);
          if (dist < r_in)
            inner_v += vol;
          else if (dist < r_out)
            shell_v += vol;
          if (dist + cloud.xr[i].r <= R)
            {
              keep.push_back(static_cast<std::uint32_t>(i));
              kept_v += vol;
            }
        }
      const double phi_inner = inner_v / ball_volume(r_in);
      const double phi_shell = shell_v / (ball_volume(r_out) - ball_volume(r_in));
      if (verbose)
        std::cout << "packing: collapsed: packing fraction " << phi_inner << " inside " << r_in
                  << " m, " << phi_shell << " in the shell to " << r_out << " m" << std::endl;
      if (phi_shell < 0.95 * phi_inner)
        throw RunError("The collapsed cloud is smaller than the aggregate (packing fraction " +
                       std::to_string(phi_shell) + " just inside R against " +
                       std::to_string(phi_inner) +
                       " deeper): lower "
                       "'DEM/Aggregate/Packing/Expected packing fraction'.");
      std::sort(keep.begin(), keep.end(),
                [&](std::uint32_t a, std::uint32_t b) { return cloud.id[a] < cloud.id[b]; });
      return keep;
    }

    Carved
    carve(const AggregateConfig &c, const Simulation &sim, bool verbose)
    {
      const Particles                 &cloud = sim.grains();
      const AggregateProperties        a0    = aggregate_properties(cloud, c.radius);
      Carved                           k;
      const std::vector<std::uint32_t> keep = inside(c, cloud, a0.centre, k.volume, verbose);
      k.rho                                 = c.density(k.volume);
      k.body.set_wall_count(0);
      std::vector<std::uint32_t> new_id(cloud.size(), std::numeric_limits<std::uint32_t>::max());
      for (std::size_t q = 0; q < keep.size(); ++q)
        {
          const std::uint32_t i = keep[q];
          k.body.add(
            {cloud.xr[i].x - a0.centre.x, cloud.xr[i].y - a0.centre.y, cloud.xr[i].z - a0.centre.z},
            cloud.xr[i].r, k.rho);
          k.body.v.back()     = cloud.v[i];
          k.body.w.back()     = cloud.w[i];
          new_id[cloud.id[i]] = static_cast<std::uint32_t>(q);
        }
      std::vector<std::uint32_t> ids;
      std::vector<Vec3>          springs;
      sim.neighbours().springs_by_id(cloud, ids, springs);
      for (std::size_t q = 0; q < springs.size(); ++q)
        {
          const std::uint32_t a = new_id[ids[2 * q]], b = new_id[ids[2 * q + 1]];
          if (a == std::numeric_limits<std::uint32_t>::max() ||
              b == std::numeric_limits<std::uint32_t>::max())
            continue;
          k.spring_ids.push_back(a), k.spring_ids.push_back(b);
          k.springs.push_back(springs[q]);
        }
      if (verbose)
        std::cout << "packing: carved " << keep.size() << " of " << cloud.size()
                  << " grains; grain density " << k.rho << " kg/m^3 (M / grain volume)"
                  << std::endl;
      return k;
    }

    /// 5. The stiffness of @p sim raised from @p factor (relative to the
    /// real law @p real at the final density @p rho) by `Stiffening factor`
    /// per stage, each relaxed (settle, quiet below the threshold times
    /// @p m_mean g_surface r_mean [J]); returns the number of stages, their
    /// time added to @p time.
    int
    stiffen(const AggregateConfig &c, Simulation &sim, SelfGravity &gravity, SimulationSettings s,
            const ContactSettings &real, double factor, double rho, double m_mean, double g_surface,
            double r_mean, double &time, bool verbose)
    {
      const AggregatePackingSettings &k     = c.packing;
      int                             stage = 0;
      while (true)
        {
          const bool last         = factor >= 1;
          s.contact               = scaled(real, std::min(factor, 1.0));
          const TimeStepLimit lim = time_step_limit(s.contact, c.r_min, rho, c.projectile.speed,
                                                    c.safety, c.steps_per_collision);
          // With k_n from the target P speed the packing does not depend on
          // the projectile: its last stage takes the grains' own step, so a
          // probe of another impulse reuses it (issue 17).
          s.dt = last && c.target_p_speed <= 0 ? c.impact_step(rho) : lim.limit;
          sim.reconfigure(s);
          const double       t_cross = c.radius / r_mean * lim.collision;
          std::ostringstream name;
          name << "stage " << stage << " (stiffness x " << std::min(factor, 1.0) << ", step "
               << s.dt << " s)";
          const double q = (last ? k.final_threshold : k.threshold) * m_mean * g_surface * r_mean;
          time += settle(sim, gravity, k.gravity_steps, q, 2 * t_cross,
                         last ? std::max(2 * t_cross, k.final_time) : k.max_time, name.str(),
                         verbose, last);
          ++stage;
          if (last)
            return stage;
          factor *= k.stiffening;
        }
    }
  } // namespace

  AggregateProperties
  aggregate_properties(const Particles &p, double radius)
  {
    AggregateProperties a;
    a.n       = p.size();
    double mx = 0, my = 0, mz = 0, v = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        a.mass += p.mass[i];
        mx += p.mass[i] * p.xr[i].x, my += p.mass[i] * p.xr[i].y, mz += p.mass[i] * p.xr[i].z;
        v += ball_volume(p.xr[i].r);
      }
    a.centre  = {mx / a.mass, my / a.mass, mz / a.mass};
    double i2 = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        const Vec3 d{p.xr[i].x - a.centre.x, p.xr[i].y - a.centre.y, p.xr[i].z - a.centre.z};
        a.outer_radius = std::max(a.outer_radius, norm(d) + p.xr[i].r);
        i2 += p.mass[i] * dot(d, d);
      }
    a.gyration_radius  = std::sqrt(5.0 / 3.0 * i2 / a.mass);
    a.packing_fraction = v / ball_volume(radius);
    return a;
  }

  namespace
  {
    /// 2. The loose cloud: @p radii placed at random in a ball of radius
    /// @p R0 (random_cloud), at the density @p rho_cloud; @p r_mean: their
    /// mean radius [m].
    Particles
    loose_cloud(const AggregateConfig &c, const std::vector<double> &radii, double R0,
                double rho_cloud, Random &rng, double &r_mean, bool verbose)
    {
      const auto pos = random_cloud(radii, R0, c.r_max, rng);
      Particles  grains;
      grains.set_wall_count(0);
      double r_sum = 0;
      for (std::size_t i = 0; i < radii.size(); ++i)
        {
          grains.add(pos[i], radii[i], rho_cloud);
          r_sum += radii[i];
        }
      r_mean = r_sum / radii.size();
      if (verbose)
        std::cout << "packing: " << radii.size() << " grains, radii " << c.r_min << "-" << c.r_max
                  << " m (mean " << r_mean << " m), in a cloud of radius " << R0
                  << " m (packing fraction " << c.packing.cloud_fraction << "), density "
                  << rho_cloud << " kg/m^3 until carved" << std::endl;
      return grains;
    }

    /// 6. The grains of @p sim at rest (velocities, forces zeroed) with the
    /// centre of mass at the origin, and their springs, into @p out; their
    /// properties and energies before the zeroing.
    struct AtRest
    {
      AggregateProperties a;
      double              e_kin, e_pot; ///< [J]
    };

    AtRest
    at_rest(Simulation &sim, SelfGravity &gravity, double R, Packing &out)
    {
      Particles &p = sim.grains();
      AtRest     r;
      r.e_kin = p.kinetic_energy();
      r.e_pot = gravity.potential_energy(p);
      r.a     = aggregate_properties(p, R);
      for (std::size_t i = 0; i < p.size(); ++i)
        {
          p.xr[i].x -= r.a.centre.x, p.xr[i].y -= r.a.centre.y, p.xr[i].z -= r.a.centre.z;
          p.v[i] = p.w[i] = p.f[i] = p.t[i] = Vec3{};
        }
      p.field.clear();
      sim.neighbours().springs_by_id(p, out.spring_ids, out.springs);
      out.grains = p;
      return r;
    }

    /// 6. The packing's properties in @p out.info, and their log line.
    void
    record(Packing &out, const AtRest &rest, const ContactSettings &real, double soft_factor,
           double n0, int stage, const SelfGravity &gravity, bool verbose)
    {
      const AggregateProperties &a = rest.a;
      out.info                     = {{"n_cloud", n0},
                                      {"n_grains", double(a.n)},
                                      {"mass_kg", a.mass},
                                      {"outer_radius_m", a.outer_radius},
                                      {"gyration_radius_m", a.gyration_radius},
                                      {"packing_fraction", a.packing_fraction},
                                      {"normal_stiffness_n_m", real.normal_stiffness},
                                      {"young_modulus_pa", real.young},
                                      {"collapse_stiffness_factor", soft_factor},
                                      {"stages", double(stage)},
                                      {"kinetic_energy_j", rest.e_kin},
                                      {"potential_energy_j", rest.e_pot},
                                      {"gravity_evaluations", double(gravity.evaluations())}};
      if (verbose)
        std::cout << "packing: aggregate of " << a.n << " grains, mass " << a.mass
                  << " kg, outer radius " << a.outer_radius << " m, gyration radius x sqrt(5/3) "
                  << a.gyration_radius << " m, packing fraction " << a.packing_fraction
                  << "; kinetic energy " << rest.e_kin << " J before zeroing, potential energy "
                  << rest.e_pot << " J; " << out.steps << " steps, " << gravity.evaluations()
                  << " gravity evaluations" << std::endl;
    }
  } // namespace

  Packing
  make_aggregate_packing(const AggregateConfig &c, bool verbose)
  {
    std::ostream                   &log = std::cout;
    const AggregatePackingSettings &k   = c.packing;
    const double                    R   = c.radius;
    Random                          rng(k.seed * 0x2545F4914F6CDD1DULL + 7);
    double                          volume = 0;
    const std::vector<double>       radii  = draw_radii(c, rng, volume);

    const double R0        = std::cbrt(volume / (k.cloud_fraction * four_thirds_pi));
    const double rho_cloud = c.expected_density();
    double       r_mean    = 0;
    Particles    grains    = loose_cloud(c, radii, R0, rho_cloud, rng, r_mean, verbose);
    const double n0        = static_cast<double>(radii.size());

    // 3. Collapse with soft contacts.
    const ContactSettings real0     = c.contacts_for(rho_cloud);
    Collapse              collapse  = collapse_settings(c, real0, r_mean, rho_cloud, volume, R0);
    const double          g_surface = c.G * c.mass / (R * R);
    const double          t_ff    = std::sqrt(3 * M_PI / (32 * c.G * rho_cloud * k.cloud_fraction));
    const double          m_mean0 = rho_cloud * volume / n0;
    if (verbose)
      log << "packing: collapse with stiffness x " << collapse.soft_factor << " ("
          << collapse.lim.describe() << "), step " << collapse.s.dt << " s, drag " << k.drag
          << " 1/s, gravity every " << k.gravity_steps << " steps (tree, theta = " << c.theta
          << "); at least the cloud's free-fall time " << t_ff << " s" << std::endl;
    auto        sim = std::make_unique<Simulation>(std::move(grains), collapse.s, nullptr);
    SelfGravity gravity(c.G, c.theta, c.leaf_size);
    Packing     out;
    out.deposition_time =
      settle(*sim, gravity, k.gravity_steps, k.threshold * m_mean0 * g_surface * r_mean, t_ff,
             k.max_time, "collapse", verbose);
    unsigned long steps = sim->step();

    // 4. Carve the sphere of radius R about the centre of mass.
    Carved carved = carve(c, *sim, verbose);

    // 5. Raise the stiffness stage by stage to the real law: from the same
    // soft stiffness as in the collapse, relative to the real law at the
    // final density.
    const double          rho    = carved.rho;
    const ContactSettings real   = c.contacts_for(rho);
    const double          m_mean = rho * carved.volume / carved.body.size();
    const double          factor = real.law == ContactLawType::linear_spring_dashpot ?
                                     collapse.soft_factor * real0.normal_stiffness / real.normal_stiffness :
                                     collapse.soft_factor;
    SimulationSettings    s      = collapse.s;
    s.contact                    = scaled(real, factor);
    s.drag                       = k.relaxation_drag;
    sim                          = std::make_unique<Simulation>(std::move(carved.body), s, nullptr);
    sim->neighbours().set_pending_springs(carved.spring_ids, carved.springs);
    const int stage = stiffen(c, *sim, gravity, s, real, factor, rho, m_mean, g_surface, r_mean,
                              out.relaxation_time, verbose);
    steps += sim->step();

    // 6. At rest, centred.
    const AtRest rest = at_rest(*sim, gravity, R, out);
    out.hash          = c.packing_hash;
    out.density       = rho;
    out.steps         = steps;
    record(out, rest, real, collapse.soft_factor, n0, stage, gravity, verbose);
    return out;
  }
} // namespace cocoa::dem
