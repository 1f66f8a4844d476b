#include "coupling/ejecta_stage.h"

#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "coupling/ejecta_builder.h"
#include "coupling/ejecta_crater.h"
#include "coupling/ejecta_lofting.h"
#include "coupling/ejecta_settings.h"
#include "coupling/floor_stage.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace cocoa::coupling
{
  namespace
  {
    const std::string C = "Coupling/";

    /// a[k] / b[k] (0 where b[k] is 0).
    std::vector<double>
    ratios(const std::vector<double> &a, const std::vector<double> &b)
    {
      std::vector<double> r(a.size());
      for (std::size_t k = 0; k < a.size(); ++k)
        r[k] = b[k] > 0 ? a[k] / b[k] : 0.0;
      return r;
    }

    /// Momentum carried off along the impact site's normal by what escapes
    /// (faster than Dimorphos' escape speed), against DART's M V [kg m/s].
    struct EscapingMomentum
    {
      double lofted = 0, crater = 0, dart = 0;
    };

    /// Append the crater ejecta (population 1) to @p e, if it has a mass;
    /// returns their escaping momentum.
    double
    add_crater_ejecta(const EjectaStageSettings &s, const System &sys, Ejecta &e)
    {
      if (!(s.crater.mass > 0))
        return 0;
      const dispersion::Vec3 n_imp(sys.impact_direction());
      const auto             c = crater_ejecta(s.crater, sys, s.ejecta.law, s.layer.density);
      const double p = escaping_momentum_along(c.mass, c.velocity, n_imp, sys.escape_speed());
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
      std::cout << "ejecta: crater ejecta " << s.crater.mass << " kg in " << c.size()
                << " macro-particles (M(>v) ~ v^-" << 3 * s.crater.mu << ", " << s.crater.speed_min
                << "-" << s.crater.speed_max << " m/s, cone of " << s.crater.cone_half_angle_deg
                << " deg)\n";
      return p;
    }

    /// The lofted macro-particles' escaping momentum.
    double
    lofted_momentum(const Ejecta &e, const System &sys)
    {
      const dispersion::Vec3        n_imp(sys.impact_direction());
      std::vector<dispersion::Vec3> vel;
      for (const auto &v : e.velocity)
        vel.push_back({v[0], v[1], v[2]});
      return escaping_momentum_along(e.mass, vel, n_imp, sys.escape_speed());
    }

    /// ejecta.h5 (doc/exchange.md).
    void
    write_ejecta_h5(const std::string &path, const Ejecta &e, double grain_density)
    {
      AtomicFile f(path);
      {
        H5Writer            h5(f.temp());
        const std::size_t   n = e.size();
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
        h5.attribute("grain_density_kg_m3", grain_density);
        h5.attribute("source", "coupling");
        h5.attribute("frame", "Dimorphos body frame: origin at its centre, z along the spin "
                              "axis (mutual-orbit pole), x along its orbital velocity at the "
                              "impact; non-rotating");
        h5.close();
      }
      f.commit();
    }

    /// The macro-particles of ejecta.h5: the lofted ones, the crater ejecta.
    struct EjectaParticles
    {
      Ejecta           e;
      std::size_t      n_lofted = 0;
      EscapingMomentum momentum;
    };

    /// ejecta_summary.json.
    std::string
    ejecta_summary(const EjectaStageSettings &s, const System &sys, const LoftingTotals &t,
                   std::size_t n_bins, const EjectaParticles &ep)
    {
      const double total          = t.lofted;
      const double m_area         = s.layer.mass_per_area();
      const double total_regolith = 4 * M_PI * std::pow(sys.dimorphos_radius, 2) * m_area;
      const EscapingMomentum &p   = ep.momentum;
      JsonObject              j;
      j.add("lofted_mass_kg", total)
        .add("fraction_above_escape", t.above / total)
        .add("fraction_above_system_escape", t.above_system / total)
        .add("fractions_are",
             "of the lofted mass, by the DEM's launch speed relative to the surface")
        .add("escape_speed_m_s", sys.escape_speed())
        .add("system_escape_speed_m_s", sys.system_escape_speed())
        .add("regolith_mass_of_dem_bins_kg", t.shaken_regolith)
        .add("regolith_mass_of_body_kg", total_regolith)
        .add("regolith_mass_in_crater_kg", t.excavated)
        .add("regolith_mass_per_area_kg_m2", m_area)
        .add("layer_thickness_m", s.layer.thickness)
        .add("n_bins", double(n_bins))
        .add("n_bins_dem", double(t.n_run))
        .add("n_macro_particles", double(ep.e.size()))
        .add("crater_ejecta_mass_kg", s.crater.mass)
        .add("n_crater_macro_particles", double(ep.e.size() - ep.n_lofted))
        .add("momentum_lofted_escaping_kg_m_s", p.lofted)
        .add("momentum_crater_escaping_kg_m_s", p.crater)
        .add("momentum_dart_kg_m_s", p.dart)
        .add("momentum_enhancement_from_ejecta", 1 + (p.lofted + p.crater) / p.dart)
        .add("momentum_is", "sum of m (v . n) over the macro-particles faster than Dimorphos' "
                            "escape speed, n the impact site's outward normal; DART's is its M V")
        .add("max_unrecorded_rising_fraction", t.max_unrecorded)
        .add("lofted_mass_impacted_hemisphere_kg", t.hemisphere)
        .add("smallest_lofted_radius_impacted_hemisphere_m",
             t.hemisphere > 0 ? t.s_c_hemisphere / t.hemisphere : s.ejecta.law.s_min)
        .add("mass_held_by_cohesion_kg", t.held)
        .add("cohesion", s.cohesion.enabled ? "van der Waals (Scheeres et al. 2010)" : "none")
        .add("grain_radius_min_m", s.ejecta.law.s_min)
        .add("grain_radius_max_m", s.ejecta.law.s_max)
        .add("size_law", s.ejecta.law.describe())
        .add("size_index", s.ejecta.law.q_low)
        .add("grain_density_kg_m3", s.layer.density)
        .add("n_seeds_per_bin", double(s.seeds))
        .add("member_lofted_mass_kg", t.member_lofted)
        .add("member_lofted_mass_impacted_hemisphere_kg", t.member_hemisphere)
        .add("member_fraction_above_escape", ratios(t.member_above, t.member_lofted))
        .add("member_fraction_above_system_escape", ratios(t.member_above_system, t.member_lofted))
        .add("members_are", "DEM boxes per bin with packing seeds DEM/Packing/Seed + k (k = 0 "
                            "... N-1); the lofted masses above are the mean over the members, "
                            "each member's launches weighted 1/N");
      return j.str();
    }

    /// The lofting of every bin and its tables.
    Lofting
    loft_bins(const std::vector<FloorBin> &bins, const EjectaStageSettings &s, const System &sys,
              OutputDirectory &out)
    {
      Lofting l(bins.size(), std::size_t(s.seeds));
      for (std::size_t b = 0; b < bins.size(); ++b)
        loft_bin(bins[b], b, s, sys, l);
      l.table.write(out.file("lofting.csv"));
      l.members.write(out.file("lofting_members.csv"));
      l.speeds.table(l.totals.lofted).write(out.file("speed_distribution.csv"));
      if (!(l.totals.lofted > 0))
        throw RunError("No bin lofted any mass (every DEM box kept its grains, cohesion held "
                       "every size, or every bin was skipped): there is no ejecta to "
                       "disperse. See " +
                       out.path("lofting.csv") + ".");
      return l;
    }

    /// The macro-particles of the lofted mass and the crater ejecta.
    EjectaParticles
    make_particles(const Lofting &l, const EjectaStageSettings &s, const System &sys)
    {
      EjectaParticles ep;
      ep.e               = build_ejecta(l.bins, sys, s.ejecta);
      ep.momentum.lofted = lofted_momentum(ep.e, sys);
      ep.n_lofted        = ep.e.size();
      ep.momentum.crater = add_crater_ejecta(s, sys, ep.e);
      ep.momentum.dart   = sys.projectile.spacecraft_mass * sys.projectile.spacecraft_speed;
      return ep;
    }

    void
    log_totals(const LoftingTotals &t, const System &sys, std::size_t n_particles,
               const std::string &ejecta_path)
    {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "ejecta: lofted mass %.4g kg (%.3g %% of the regolith of the %zu bins run); "
                    "%.1f %% of it faster than Dimorphos' escape speed %.3g m/s, %.1f %% faster "
                    "than the binary's %.3g m/s; %zu macro-particles in %s\n",
                    t.lofted, 100 * t.lofted / t.shaken_regolith, t.n_run, 100 * t.above / t.lofted,
                    sys.escape_speed(), 100 * t.above_system / t.lofted, sys.system_escape_speed(),
                    n_particles, ejecta_path.c_str());
      std::cout << buf << std::flush;
    }

    void
    run(RunContext &ctx)
    {
      const EjectaStageSettings s = parse_ejecta_settings(ctx.parameters);
      if (!ctx.verbose)
        return; // serial: rank 0 works
      const System         &sys  = ctx.system;
      const auto            bins = read_floor_bins(s.floor_bins);
      const Lofting         l    = loft_bins(bins, s, sys, ctx.output);
      const EjectaParticles ep   = make_particles(l, s, sys);
      write_ejecta_h5(ctx.output.file("ejecta.h5"), ep.e, s.layer.density);
      write_file_atomically(ctx.output.file("ejecta_summary.json"),
                            ejecta_summary(s, sys, l.totals, bins.size(), ep));
      log_totals(l.totals, sys, ep.e.size(), ctx.output.path("ejecta.h5"));
    }
  } // namespace

  Stage
  make_ejecta_stage()
  {
    Stage s;
    s.name             = "ejecta";
    s.purpose          = "coupling dem -> dispersion: lofted mass per bin, launch-speed "
                         "distribution, ejecta.h5";
    s.parallelism      = "serial (rank 0; seconds).";
    s.declare          = declare_ejecta_settings;
    s.check_parameters = [](const Parameters &p, const System &) {
      parse_ejecta_settings(p);
    };
    s.check = [](const Parameters &p, const System &) {
      const EjectaStageSettings s = parse_ejecta_settings(p);
      if (!std::filesystem::exists(s.floor_bins))
        throw p.error(C + "Ejecta/Floor bins", "no such file; run the floor stage first.");
    };
    s.run = run;
    return s;
  }
} // namespace cocoa::coupling
