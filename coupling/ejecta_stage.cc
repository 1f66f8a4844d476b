#include "coupling/ejecta_stage.h"

#include "common/csv.h"
#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "coupling/crater_zone.h"
#include "coupling/dem_ensemble.h"
#include "coupling/dem_launches.h"
#include "coupling/dem_members.h"
#include "coupling/ejecta_builder.h"
#include "coupling/ejecta_cohesion.h"
#include "coupling/ejecta_crater.h"
#include "coupling/floor_stage.h"
#include "coupling/parameter_tools.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace cocoa::coupling
{
  namespace
  {
    const std::string C = "Coupling/";

    struct Settings
    {
      std::string    floor_bins, dem_directory;
      RegolithLayer  layer;
      EjectaSettings ejecta;
      Cohesion       cohesion;
      CraterEjecta   crater;
      int            seeds = 1; ///< DEM boxes per bin (coupling/dem_members.h)
    };

    /// Share of the band [lo, hi] deg (uniform in area) with theta < 90 deg:
    /// the impacted hemisphere that the layer model of PHYSICS.md section 6
    /// describes.
    double
    impacted_share(double lo_deg, double hi_deg)
    {
      return cap_area_fraction(lo_deg, hi_deg, 90);
    }

    void
    declare(ParameterHandler &prm)
    {
      using namespace Patterns;
      cocoa::declare(prm, C + "Ejecta/Floor bins", "results/floor/floor_bins.csv", Anything(),
                     "path", "floor_bins.csv of the floor stage (the pipeline sets it).");
      cocoa::declare(prm, C + "Ejecta/DEM directory", "results/dem", Anything(), "path",
                     "Folder holding one DEM run per bin, named as the floor tables "
                     "(the pipeline sets it).");
      cocoa::declare(prm, C + "Regolith/Layer thickness", "0.1", Double(0), "m",
                     "Thickness of the loose regolith layer over the shaken surface "
                     "(PHYSICS.md section 4).");
      cocoa::declare(prm, C + "Regolith/Grain density", "3000", Double(0), "kg/m^3",
                     "Density of the regolith grains (also the DEM boxes' grain density).");
      cocoa::declare(prm, C + "Regolith/Porosity", "0.5", Double(0, 1), "-",
                     "Porosity of the regolith layer: its mass per area is thickness x "
                     "grain density x (1 - porosity).");
      cocoa::declare(prm, C + "Ejecta/Number of macro-particles", "4000", Integer(1), "-",
                     "Target number of macro-particles of ejecta.h5, shared over the bins "
                     "in proportion to their lofted mass.");
      cocoa::declare(prm, C + "Ejecta/Minimum per bin", "20", Integer(1), "-",
                     "At least this many macro-particles for every bin that lofts mass.");
      cocoa::declare(prm, C + "Ejecta/Minimum radius", "1e-6", Double(0), "m",
                     "Smallest grain radius of the lofted regolith (PHYSICS.md section 5).");
      cocoa::declare(prm, C + "Ejecta/Maximum radius", "1e-2", Double(0), "m",
                     "Largest grain radius of the lofted regolith.");
      dispersion::declare_size_law(prm, C + "Ejecta", -3.5);
      cocoa::declare(prm, C + "Cohesion/Enabled", "true", Bool(), "-",
                     "Van der Waals cohesion holds the grains smaller than s_c on the floor "
                     "(F_c = A S^2 s / (48 Omega^2) against m (a_in - g), a_in the bin's peak "
                     "inward floor acceleration; Scheeres et al. 2010): they are not lofted. "
                     "The launch velocities of the others do not depend on size.");
      cocoa::declare(prm, C + "Cohesion/Hamaker constant", "4.3e-20", Double(0), "J",
                     "A of the van der Waals force (lunar regolith, Perko et al. 2001, as used "
                     "by Scheeres et al. 2010).");
      cocoa::declare(prm, C + "Cohesion/Cleanliness", "0.1", Double(0, 1), "-",
                     "Cleanliness ratio S (1: clean surfaces in vacuum; adsorbed layers lower "
                     "it; Perko et al. 2001). 0.1 is assumed here, not measured for Dimorphos.");
      cocoa::declare(prm, C + "Cohesion/Interatomic distance", "1.5e-10", Double(0), "m",
                     "Omega, the gap between clean surfaces in contact.");
      const std::string K = C + "Crater ejecta/";
      cocoa::declare(prm, K + "Mass", "0", Double(0), "kg",
                     "Mass of the crater ejecta, a population of its own (population 1 of "
                     "ejecta.h5) propagated with the lofted dust; 0: none.");
      cocoa::declare(prm, K + "Number of macro-particles", "2000", Integer(1), "-",
                     "Macro-particles of the crater ejecta.");
      cocoa::declare(prm, K + "Minimum speed", "0.1", Double(0), "m/s",
                     "Slowest crater ejecta (from the rim).");
      cocoa::declare(prm, K + "Maximum speed", "500", Double(0), "m/s",
                     "Fastest crater ejecta counted (near the impact point).");
      cocoa::declare(prm, K + "Scaling exponent mu", "0.4", Double(0, 1), "-",
                     "mu of the crater scaling M(>v) ~ v^(-3 mu) (Housen & Holsapple 2011: "
                     "0.41 for sand, weakly cemented targets).");
      cocoa::declare(prm, K + "Cone half-angle", "62.5", Double(0, 90), "deg",
                     "Half-angle of the ejecta cone about the impact site's normal (DART: "
                     "opening angle 125 +/- 10 deg, Li et al. 2023).");
      declare_crater_radius(prm); // launch points lie within the crater
      declare_seeds_per_bin(prm); // the members to combine
      cocoa::declare(prm, K + "Seed", "20220927", Integer(0), "-",
                     "Seed of the crater ejecta's macro-particles.");
      cocoa::declare(prm, C + "Ejecta/Seed", "20220926", Integer(0), "-",
                     "Seed of the launch points, azimuths and sizes of the macro-particles.");
      cocoa::declare(prm, C + "Ejecta/Include surface rotation", "true", Bool(), "-",
                     "Add the surface's velocity omega x r of Dimorphos' synchronous rotation "
                     "(at most 0.012 m/s) to the launch velocities (ejecta.h5 is "
                     "non-rotating).");
    }

    Settings
    parse(const Parameters &p)
    {
      Settings s;
      s.floor_bins          = p.get(C + "Ejecta/Floor bins");
      s.dem_directory       = p.get(C + "Ejecta/DEM directory");
      s.layer.thickness     = p.positive(C + "Regolith/Layer thickness");
      s.layer.density       = p.positive(C + "Regolith/Grain density");
      s.layer.porosity      = p.in_open_interval(C + "Regolith/Porosity", 0, 1, "a porosity");
      s.ejecta.n_particles  = p.get_integer(C + "Ejecta/Number of macro-particles");
      s.ejecta.min_per_bin  = p.get_integer(C + "Ejecta/Minimum per bin");
      const double lo = p.positive(C + "Ejecta/Minimum radius");
      const double hi = p.positive(C + "Ejecta/Maximum radius");
      if (hi < lo)
        throw p.error(C + "Ejecta/Maximum radius", "must not be below 'Minimum radius'.");
      s.ejecta.law = dispersion::parse_size_law(p, C + "Ejecta", lo, hi);
      s.cohesion.enabled     = p.get_bool(C + "Cohesion/Enabled");
      s.cohesion.hamaker     = p.positive(C + "Cohesion/Hamaker constant");
      s.cohesion.cleanliness = p.get_double(C + "Cohesion/Cleanliness");
      if (!(s.cohesion.cleanliness > 0 && s.cohesion.cleanliness <= 1))
        throw p.error(C + "Cohesion/Cleanliness", "a cleanliness ratio must lie in (0, 1].");
      s.cohesion.interatomic_distance = p.positive(C + "Cohesion/Interatomic distance");
      const std::string K = C + "Crater ejecta/";
      s.crater.mass        = p.non_negative(K + "Mass");
      s.crater.n_particles = p.get_integer(K + "Number of macro-particles");
      s.crater.speed_min   = p.positive(K + "Minimum speed");
      s.crater.speed_max   = p.positive(K + "Maximum speed");
      if (!(s.crater.speed_max > s.crater.speed_min))
        throw p.error(K + "Maximum speed", "must exceed the minimum speed.");
      s.crater.mu                  = p.in_open_interval(K + "Scaling exponent mu", 0, 1, "mu");
      s.crater.cone_half_angle_deg = p.in_open_interval(K + "Cone half-angle", 0, 90, "a half-angle");
      s.crater.source_radius       = crater_radius(p);
      s.crater.seed                = p.get_integer(K + "Seed");
      s.ejecta.seed             = p.get_integer(C + "Ejecta/Seed");
      s.ejecta.surface_rotation = p.get_bool(C + "Ejecta/Include surface rotation");
      s.seeds                      = seeds_per_bin(p);
      return s;
    }

    /// a[k] / b[k] (0 where b[k] is 0).
    std::vector<double>
    ratios(const std::vector<double> &a, const std::vector<double> &b)
    {
      std::vector<double> r(a.size());
      for (std::size_t k = 0; k < a.size(); ++k)
        r[k] = b[k] > 0 ? a[k] / b[k] : 0.0;
      return r;
    }

    void
    run(RunContext &ctx)
    {
      const Settings s = parse(ctx.parameters);
      if (!ctx.verbose)
        return; // serial: rank 0 works
      std::ostream &      log  = std::cout;
      const System &      sys  = ctx.system;
      const auto          bins = read_floor_bins(s.floor_bins);
      const double        m_area = s.layer.mass_per_area();
      std::vector<std::unique_ptr<EnsembleLaunches>> launches(bins.size());
      std::vector<BinEjecta> in(bins.size());
      CsvWriter lofting({"theta_deg", "area_m2", "regolith_mass_kg", "ran_dem", "n_grains",
                         "n_glued", "n_launched", "fraction_lofted", "lofted_mass_kg",
                         "speed_p10_m_s", "speed_p50_m_s", "speed_p90_m_s", "elevation_p10_deg",
                         "elevation_p50_deg", "elevation_p90_deg", "fraction_above_escape",
                         "fraction_above_system_escape", "unrecorded_rising_fraction",
                         "cohesion_radius_m", "mass_fraction_above_cohesion_radius",
                         "impacted_hemisphere_share", "crater_fraction"});
      // Speed distribution over the body: mass per log-spaced speed bin.
      const int           nh = 60;
      const double        h_lo = 1e-4, h_hi = 10;
      std::vector<double> hist(nh, 0.0);
      double total = 0, shaken_regolith = 0, above = 0, above_sys = 0, max_unrecorded = 0;
      double excavated = 0; // regolith inside the crater [kg]
      double total_hemisphere = 0, held = 0, s_c_hemisphere = 0; // [kg], [kg], [kg m]
      std::size_t n_run = 0;
      // Each member's whole-body numbers (exact per member: no dispersion
      // needed): lofted mass, over the impacted hemisphere, above escape.
      const std::size_t   N = std::size_t(s.seeds);
      std::vector<double> member_total(N, 0.0), member_hemisphere(N, 0.0), member_above(N, 0.0),
        member_above_sys(N, 0.0);
      CsvWriter members({"theta_deg", "member", "n_launched", "fraction_lofted", "lofted_mass_kg",
                         "speed_p50_m_s", "fraction_above_escape", "fraction_above_system_escape"});
      for (std::size_t b = 0; b < bins.size(); ++b)
        {
          const FloorBin &fb = bins[b];
          // The regolith outside the crater (inside, it is excavated).
          const double M_reg = fb.area_m2 * m_area * (1 - fb.crater_fraction);
          excavated += fb.area_m2 * m_area * fb.crater_fraction;
          if (!fb.run_dem)
            {
              lofting.row({fb.theta_deg, fb.area_m2, M_reg, 0, NAN, NAN, 0, 0, 0, NAN, NAN, NAN,
                           NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN,
                           impacted_share(fb.lo_deg, fb.hi_deg), fb.crater_fraction});
              log << "ejecta: theta " << fb.theta_deg << " deg: skipped ("
                  << (fb.crater_fraction >= 1 - 1e-12 ? "inside the crater: excavated, not shaken"
                                                      : "floor too weak to loft anything")
                  << "), no lofted mass\n";
              continue;
            }
          ++n_run;
          shaken_regolith += M_reg;
          const std::string dir = s.dem_directory + "/" + fb.name();
          std::vector<DemLaunches>      member_launches;
          std::vector<LaunchStatistics> member_stats;
          for (std::size_t k = 0; k < N; ++k)
            {
              const std::string d = s.dem_directory + "/" + member_folder(fb.name(), int(k));
              member_launches.push_back(DemLaunches::read(d + "/launches.h5"));
              member_stats.push_back(launch_statistics(
                member_launches.back(), DemBed::read(d + "/final_state.h5"), sys.escape_speed(),
                sys.system_escape_speed(), 0.01 * fb.peak_velocity, fb.final_velocity));
            }
          launches[b] = std::make_unique<EnsembleLaunches>(
            combine_members(std::move(member_launches), member_stats, sys.escape_speed(),
                            sys.system_escape_speed()));
          const LaunchStatistics &st = launches[b]->statistics;
          if (std::abs(st.density / s.layer.density - 1) > 1e-6)
            throw InputError("The DEM box of '" + dir + "' has grains of density " +
                             std::to_string(st.density) + " kg/m^3, the regolith (Coupling/"
                             "Regolith/Grain density) " + std::to_string(s.layer.density) +
                             ": set DEM/Grains/Density to the regolith's and rerun the DEM.");
          // Cohesion: the grains below s_c stay; the DEM's lofted fraction
          // applies to the others' mass.
          const double s_c = s.cohesion.smallest_lofted_radius(
            s.layer.density, fb.peak_inward_acceleration - fb.gravity);
          const double f_free   = s.ejecta.law.mass_fraction_above(s_c);
          const double M_lofted = st.fraction * M_reg * f_free;
          const double share    = impacted_share(fb.lo_deg, fb.hi_deg);
          in[b]                 = {fb.lo_deg,  fb.hi_deg,
                                   M_lofted,   fb.window_start - fb.delay,
                                   st.density, &launches[b]->launches,
                                   s_c,        &launches[b]->launch_scale};
          for (std::size_t k = 0; k < N; ++k)
            {
              const LaunchStatistics &m  = member_stats[k];
              const double            Mk = m.fraction * M_reg * f_free;
              member_total[k] += Mk;
              member_hemisphere[k] += share * Mk;
              member_above[k] += m.fraction_above_escape * Mk;
              member_above_sys[k] += m.fraction_above_system_escape * Mk;
              members.row({fb.theta_deg, double(k), double(m.n_launched), m.fraction, Mk,
                           m.speed_p50, m.fraction_above_escape, m.fraction_above_system_escape});
            }
          total += M_lofted;
          held += st.fraction * M_reg * (1 - f_free);
          total_hemisphere += share * M_lofted;
          s_c_hemisphere += share * M_lofted * std::clamp(s_c, s.ejecta.law.s_min, s.ejecta.law.s_max);
          above += st.fraction_above_escape * M_lofted;
          above_sys += st.fraction_above_system_escape * M_lofted;
          max_unrecorded = std::max(max_unrecorded, st.unrecorded_rising_fraction);
          const EnsembleLaunches &ens = *launches[b];
          for (std::size_t j = 0; j < ens.launches.size(); ++j)
            {
              const auto  &v  = ens.launches.velocity[j];
              const double sp = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
              double       m  = st.density * 4.0 / 3.0 * M_PI * std::pow(ens.launches.radius[j], 3);
              if (!ens.launch_scale.empty())
                m *= ens.launch_scale[j];
              const int k = int(std::floor(nh * std::log(sp / h_lo) / std::log(h_hi / h_lo)));
              hist[std::clamp(k, 0, nh - 1)] += M_lofted * m / ens.weight_total;
            }
          lofting.row({fb.theta_deg, fb.area_m2, M_reg, 1, double(st.n_grains), double(st.n_glued),
                       double(st.n_launched), st.fraction, M_lofted, st.speed_p10, st.speed_p50,
                       st.speed_p90, st.elevation_p10, st.elevation_p50, st.elevation_p90,
                       st.fraction_above_escape, st.fraction_above_system_escape,
                       st.unrecorded_rising_fraction, s_c, f_free, share, fb.crater_fraction});
          char buf[300];
          std::snprintf(buf, sizeof buf,
                        "ejecta: theta %5.1f deg: %zu of %zu free grains launched (%.1f %% of the "
                        "bed's mass) -> %.4g kg of %.4g kg of regolith; launch speed %.3g "
                        "(%.3g-%.3g) m/s, elevation %.0f deg; cohesion holds grains < %.3g m "
                        "(%.3g %% of the mass)\n",
                        fb.theta_deg, st.n_launched, st.n_grains - st.n_glued, 100 * st.fraction,
                        M_lofted, M_reg, st.speed_p50, st.speed_p10, st.speed_p90, st.elevation_p50,
                        s_c, 100 * (1 - f_free));
          log << buf;
          if (N > 1)
            {
              std::string line = "ejecta: theta " + number_text(fb.theta_deg) + " deg, the " +
                                 std::to_string(N) + " members' lofted fractions:";
              char f[32];
              for (const auto &m : member_stats)
                {
                  std::snprintf(f, sizeof f, " %.4g", m.fraction);
                  line += f;
                }
              std::snprintf(f, sizeof f, " (mean %.4g)\n", st.fraction);
              log << line << f;
            }
        }
      lofting.write(ctx.output.file("lofting.csv"));
      members.write(ctx.output.file("lofting_members.csv"));
      CsvWriter dist({"speed_low_m_s", "speed_high_m_s", "mass_kg", "mass_fraction"});
      for (int k = 0; k < nh; ++k)
        dist.row({h_lo * std::pow(h_hi / h_lo, double(k) / nh),
                  h_lo * std::pow(h_hi / h_lo, double(k + 1) / nh), hist[k],
                  total > 0 ? hist[k] / total : 0.0});
      dist.write(ctx.output.file("speed_distribution.csv"));

      if (!(total > 0))
        throw RunError("No bin lofted any mass (every DEM box kept its grains, cohesion held "
                       "every size, or every bin was skipped): there is no ejecta to "
                       "disperse. See " +
                       ctx.output.path("lofting.csv") + ".");
      Ejecta e = build_ejecta(in, sys, s.ejecta);
      // Momentum carried off along the impact site's normal by what escapes
      // (faster than Dimorphos' escape speed), against DART's M V.
      const dispersion::Vec3 n_imp(sys.impact_direction());
      std::vector<dispersion::Vec3> vel;
      for (const auto &v : e.velocity)
        vel.push_back({v[0], v[1], v[2]});
      const double p_lofted = escaping_momentum_along(e.mass, vel, n_imp, sys.escape_speed());
      double       p_crater = 0;
      const std::size_t n_lofted_particles = e.size();
      if (s.crater.mass > 0)
        {
          const auto c = crater_ejecta(s.crater, sys, s.ejecta.law, s.layer.density);
          p_crater     = escaping_momentum_along(c.mass, c.velocity, n_imp, sys.escape_speed());
          for (std::size_t i = 0; i < c.size(); ++i)
            {
              e.mass.push_back(c.mass[i]);
              e.radius.push_back(c.radius[i]);
              e.launch_time.push_back(c.launch_time[i]);
              e.position.push_back({{c.position[i].x, c.position[i].y, c.position[i].z}});
              e.velocity.push_back({{c.velocity[i].x, c.velocity[i].y, c.velocity[i].z}});
              e.bin.push_back(-1);
              e.population.push_back(1);
            }
          log << "ejecta: crater ejecta " << s.crater.mass << " kg in " << c.size()
              << " macro-particles (M(>v) ~ v^-" << 3 * s.crater.mu << ", " << s.crater.speed_min
              << "-" << s.crater.speed_max << " m/s, cone of " << s.crater.cone_half_angle_deg
              << " deg)\n";
        }
      const double p_dart = sys.projectile.spacecraft_mass * sys.projectile.spacecraft_speed;
      {
        AtomicFile f(ctx.output.file("ejecta.h5"));
        {
          H5Writer          h5(f.temp());
          const std::size_t n = e.size();
          std::vector<double> p(3 * n), v(3 * n);
          for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k)
              p[3 * i + k] = e.position[i][k], v[3 * i + k] = e.velocity[i][k];
          h5.write("mass_kg", e.mass, "kg");
          h5.write("radius_m", e.radius, "m");
          h5.write("position_m", p, {n, 3}, "m");
          h5.write("velocity_m_s", v, {n, 3}, "m/s");
          h5.write("launch_time_s", e.launch_time, "s");
          h5.write("bin", e.bin, "-");
          h5.write("population", e.population, "-");
          h5.attribute("grain_density_kg_m3", s.layer.density);
          h5.attribute("source", "coupling");
          h5.attribute("frame", "Dimorphos body frame: origin at its centre, z along the spin "
                                "axis (mutual-orbit pole), x along its orbital velocity at the "
                                "impact; non-rotating");
          h5.close();
        }
        f.commit();
      }
      const double total_regolith = 4 * M_PI * std::pow(sys.dimorphos_radius, 2) * m_area;
      JsonObject   j;
      j.add("lofted_mass_kg", total)
        .add("fraction_above_escape", above / total)
        .add("fraction_above_system_escape", above_sys / total)
        .add("fractions_are",
             "of the lofted mass, by the DEM's launch speed relative to the surface")
        .add("escape_speed_m_s", sys.escape_speed())
        .add("system_escape_speed_m_s", sys.system_escape_speed())
        .add("regolith_mass_of_dem_bins_kg", shaken_regolith)
        .add("regolith_mass_of_body_kg", total_regolith)
        .add("regolith_mass_in_crater_kg", excavated)
        .add("regolith_mass_per_area_kg_m2", m_area)
        .add("layer_thickness_m", s.layer.thickness)
        .add("n_bins", double(bins.size()))
        .add("n_bins_dem", double(n_run))
        .add("n_macro_particles", double(e.size()))
        .add("crater_ejecta_mass_kg", s.crater.mass)
        .add("n_crater_macro_particles", double(e.size() - n_lofted_particles))
        .add("momentum_lofted_escaping_kg_m_s", p_lofted)
        .add("momentum_crater_escaping_kg_m_s", p_crater)
        .add("momentum_dart_kg_m_s", p_dart)
        .add("momentum_enhancement_from_ejecta", 1 + (p_lofted + p_crater) / p_dart)
        .add("momentum_is", "sum of m (v . n) over the macro-particles faster than Dimorphos' "
                            "escape speed, n the impact site's outward normal; DART's is its M V")
        .add("max_unrecorded_rising_fraction", max_unrecorded)
        .add("lofted_mass_impacted_hemisphere_kg", total_hemisphere)
        .add("smallest_lofted_radius_impacted_hemisphere_m",
             total_hemisphere > 0 ? s_c_hemisphere / total_hemisphere : s.ejecta.law.s_min)
        .add("mass_held_by_cohesion_kg", held)
        .add("cohesion", s.cohesion.enabled ? "van der Waals (Scheeres et al. 2010)" : "none")
        .add("grain_radius_min_m", s.ejecta.law.s_min)
        .add("grain_radius_max_m", s.ejecta.law.s_max)
        .add("size_law", s.ejecta.law.describe())
        .add("size_index", s.ejecta.law.q_low)
        .add("grain_density_kg_m3", s.layer.density)
        .add("n_seeds_per_bin", double(N))
        .add("member_lofted_mass_kg", member_total)
        .add("member_lofted_mass_impacted_hemisphere_kg", member_hemisphere)
        .add("member_fraction_above_escape", ratios(member_above, member_total))
        .add("member_fraction_above_system_escape", ratios(member_above_sys, member_total))
        .add("members_are", "DEM boxes per bin with packing seeds DEM/Packing/Seed + k (k = 0 "
                            "... N-1); the lofted masses above are the mean over the members, "
                            "each member's launches weighted 1/N");
      write_file_atomically(ctx.output.file("ejecta_summary.json"), j.str());
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "ejecta: lofted mass %.4g kg (%.3g %% of the regolith of the %zu bins run); "
                    "%.1f %% of it faster than Dimorphos' escape speed %.3g m/s, %.1f %% faster "
                    "than the binary's %.3g m/s; %zu macro-particles in %s\n",
                    total, 100 * total / shaken_regolith, n_run, 100 * above / total,
                    sys.escape_speed(), 100 * above_sys / total, sys.system_escape_speed(),
                    e.size(), ctx.output.path("ejecta.h5").c_str());
      log << buf << std::flush;
    }
  } // namespace

  Stage
  make_ejecta_stage()
  {
    Stage s;
    s.name        = "ejecta";
    s.purpose     = "coupling dem -> dispersion: lofted mass per bin, launch-speed "
                    "distribution, ejecta.h5";
    s.parallelism = "serial (rank 0; seconds).";
    s.declare     = declare;
    s.check_parameters = [](const Parameters &p, const System &) { parse(p); };
    s.check = [](const Parameters &p, const System &) {
      const Settings s = parse(p);
      if (!std::filesystem::exists(s.floor_bins))
        throw p.error(C + "Ejecta/Floor bins", "no such file; run the floor stage first.");
    };
    s.run = run;
    return s;
  }
} // namespace cocoa::coupling
