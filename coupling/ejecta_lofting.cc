#include "coupling/ejecta_lofting.h"

#include "common/error.h"
#include "coupling/crater_zone.h"
#include "coupling/dem_members.h"
#include "coupling/parameter_tools.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace cocoa::coupling
{
  void
  SpeedHistogram::add(const EnsembleLaunches &ens, double density, double lofted_mass)
  {
    for (std::size_t j = 0; j < ens.launches.size(); ++j)
      {
        const auto  &v  = ens.launches.velocity[j];
        const double sp = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        double       m  = density * 4.0 / 3.0 * M_PI * std::pow(ens.launches.radius[j], 3);
        if (!ens.launch_scale.empty())
          m *= ens.launch_scale[j];
        const int k = int(std::floor(n_bins * std::log(sp / lo) / std::log(hi / lo)));
        mass[std::clamp(k, 0, n_bins - 1)] += lofted_mass * m / ens.weight_total;
      }
  }

  CsvWriter
  SpeedHistogram::table(double total) const
  {
    CsvWriter dist({"speed_low_m_s", "speed_high_m_s", "mass_kg", "mass_fraction"});
    for (int k = 0; k < n_bins; ++k)
      dist.row({lo * std::pow(hi / lo, double(k) / n_bins),
                lo * std::pow(hi / lo, double(k + 1) / n_bins), mass[k],
                total > 0 ? mass[k] / total : 0.0});
    return dist;
  }

  Lofting::Lofting(std::size_t n_bins, std::size_t n_members)
    : launches(n_bins)
    , bins(n_bins)
    , table({"theta_deg",
             "area_m2",
             "regolith_mass_kg",
             "ran_dem",
             "n_grains",
             "n_glued",
             "n_launched",
             "fraction_lofted",
             "lofted_mass_kg",
             "speed_p10_m_s",
             "speed_p50_m_s",
             "speed_p90_m_s",
             "elevation_p10_deg",
             "elevation_p50_deg",
             "elevation_p90_deg",
             "fraction_above_escape",
             "fraction_above_system_escape",
             "unrecorded_rising_fraction",
             "cohesion_radius_m",
             "mass_fraction_above_cohesion_radius",
             "impacted_hemisphere_share",
             "crater_fraction"})
    , members({"theta_deg", "member", "n_launched", "fraction_lofted", "lofted_mass_kg",
               "speed_p50_m_s", "fraction_above_escape", "fraction_above_system_escape"})
  {
    totals.member_lofted.assign(n_members, 0.0);
    totals.member_hemisphere.assign(n_members, 0.0);
    totals.member_above.assign(n_members, 0.0);
    totals.member_above_system.assign(n_members, 0.0);
  }

  namespace
  {
    /// Share of the band [lo, hi] deg (uniform in area) with theta < 90 deg:
    /// the impacted hemisphere that the layer model of PHYSICS.md section 6
    /// describes.
    double
    impacted_share(double lo_deg, double hi_deg)
    {
      return cap_area_fraction(lo_deg, hi_deg, 90);
    }

    /// A bin without DEM boxes: its row, a line of the log.
    void
    skip_bin(const FloorBin &fb, double M_reg, Lofting &l)
    {
      const double share = impacted_share(fb.lo_deg, fb.hi_deg);
      l.table.row(
        {fb.theta_deg, fb.area_m2, M_reg, 0,   NAN, NAN, 0,   0,   0,   NAN,   NAN,
         NAN,          NAN,        NAN,   NAN, NAN, NAN, NAN, NAN, NAN, share, fb.crater_fraction});
      std::cout << "ejecta: theta " << fb.theta_deg << " deg: skipped ("
                << (fb.crater_fraction >= 1 - 1e-12 ? "inside the crater: excavated, not shaken" :
                                                      "floor too weak to loft anything")
                << "), no lofted mass\n";
    }

    /// The launches and statistics of each member's box of a bin.
    struct Members
    {
      std::vector<DemLaunches>      launches;
      std::vector<LaunchStatistics> stats;
    };

    Members
    read_members(const FloorBin &fb, const EjectaStageSettings &s, const System &sys)
    {
      Members m;
      for (int k = 0; k < s.seeds; ++k)
        {
          const std::string d = s.dem_directory + "/" + member_folder(fb.name(), k);
          m.launches.push_back(DemLaunches::read(d + "/launches.h5"));
          m.stats.push_back(launch_statistics(
            m.launches.back(), DemBed::read(d + "/final_state.h5"), sys.escape_speed(),
            sys.system_escape_speed(), 0.01 * fb.peak_velocity, fb.final_velocity));
        }
      return m;
    }

    void
    check_density(const LaunchStatistics &st, const FloorBin &fb, const EjectaStageSettings &s)
    {
      if (std::abs(st.density / s.layer.density - 1) > 1e-6)
        throw InputError("The DEM box of '" + s.dem_directory + "/" + fb.name() +
                         "' has grains of density " + std::to_string(st.density) +
                         " kg/m^3, the regolith (Coupling/"
                         "Regolith/Grain density) " +
                         std::to_string(s.layer.density) +
                         ": set DEM/Grains/Density to the regolith's and rerun the DEM.");
    }

    /// What cohesion and the DEM make of a bin's regolith.
    struct BinLofting
    {
      double M_reg    = 0; ///< regolith outside the crater [kg]
      double s_c      = 0; ///< smallest lofted radius [m]
      double f_free   = 0; ///< mass fraction of the sizes above s_c
      double M_lofted = 0; ///< [kg]
      double share    = 0; ///< of the band in the impacted hemisphere
    };

    /// Each member's row of lofting_members.csv and whole-body sums.
    void
    add_members(const FloorBin &fb, const Members &m, const BinLofting &b, Lofting &l)
    {
      LoftingTotals &t = l.totals;
      for (std::size_t k = 0; k < m.stats.size(); ++k)
        {
          const LaunchStatistics &st = m.stats[k];
          const double            Mk = st.fraction * b.M_reg * b.f_free;
          t.member_lofted[k] += Mk;
          t.member_hemisphere[k] += b.share * Mk;
          t.member_above[k] += st.fraction_above_escape * Mk;
          t.member_above_system[k] += st.fraction_above_system_escape * Mk;
          l.members.row({fb.theta_deg, double(k), double(st.n_launched), st.fraction, Mk,
                         st.speed_p50, st.fraction_above_escape, st.fraction_above_system_escape});
        }
    }

    void
    add_to_totals(const LaunchStatistics &st, const BinLofting &b, const dispersion::SizeLaw &law,
                  LoftingTotals &t)
    {
      t.lofted += b.M_lofted;
      t.held += st.fraction * b.M_reg * (1 - b.f_free);
      t.hemisphere += b.share * b.M_lofted;
      t.s_c_hemisphere += b.share * b.M_lofted * std::clamp(b.s_c, law.s_min, law.s_max);
      t.above += st.fraction_above_escape * b.M_lofted;
      t.above_system += st.fraction_above_system_escape * b.M_lofted;
      t.max_unrecorded = std::max(t.max_unrecorded, st.unrecorded_rising_fraction);
    }

    void
    log_bin(const FloorBin &fb, const LaunchStatistics &st, const Members &m, const BinLofting &b)
    {
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    "ejecta: theta %5.1f deg: %zu of %zu free grains launched (%.1f %% of the "
                    "bed's mass) -> %.4g kg of %.4g kg of regolith; launch speed %.3g "
                    "(%.3g-%.3g) m/s, elevation %.0f deg; cohesion holds grains < %.3g m "
                    "(%.3g %% of the mass)\n",
                    fb.theta_deg, st.n_launched, st.n_grains - st.n_glued, 100 * st.fraction,
                    b.M_lofted, b.M_reg, st.speed_p50, st.speed_p10, st.speed_p90, st.elevation_p50,
                    b.s_c, 100 * (1 - b.f_free));
      std::cout << buf;
      if (m.stats.size() <= 1)
        return;
      std::string line = "ejecta: theta " + number_text(fb.theta_deg) + " deg, the " +
                         std::to_string(m.stats.size()) + " members' lofted fractions:";
      char f[32];
      for (const auto &ms : m.stats)
        {
          std::snprintf(f, sizeof f, " %.4g", ms.fraction);
          line += f;
        }
      std::snprintf(f, sizeof f, " (mean %.4g)\n", st.fraction);
      std::cout << line << f;
    }
  } // namespace

  void
  loft_bin(const FloorBin &fb, std::size_t index, const EjectaStageSettings &s, const System &sys,
           Lofting &l)
  {
    // The regolith outside the crater (inside, it is excavated).
    const double m_area = s.layer.mass_per_area();
    BinLofting   b;
    b.M_reg = fb.area_m2 * m_area * (1 - fb.crater_fraction);
    l.totals.excavated += fb.area_m2 * m_area * fb.crater_fraction;
    if (!fb.run_dem)
      return skip_bin(fb, b.M_reg, l);
    ++l.totals.n_run;
    l.totals.shaken_regolith += b.M_reg;
    Members m                   = read_members(fb, s, sys);
    l.launches[index]           = std::make_unique<EnsembleLaunches>(combine_members(
                std::move(m.launches), m.stats, sys.escape_speed(), sys.system_escape_speed()));
    const EnsembleLaunches &ens = *l.launches[index];
    const LaunchStatistics &st  = ens.statistics;
    check_density(st, fb, s);
    // Cohesion: the grains below s_c stay; the DEM's lofted fraction
    // applies to the others' mass.
    b.s_c =
      s.cohesion.smallest_lofted_radius(s.layer.density, fb.peak_inward_acceleration - fb.gravity);
    b.f_free      = s.ejecta.law.mass_fraction_above(b.s_c);
    b.M_lofted    = st.fraction * b.M_reg * b.f_free;
    b.share       = impacted_share(fb.lo_deg, fb.hi_deg);
    l.bins[index] = {fb.lo_deg,  fb.hi_deg,     b.M_lofted, fb.window_start - fb.delay,
                     st.density, &ens.launches, b.s_c,      &ens.launch_scale};
    add_members(fb, m, b, l);
    add_to_totals(st, b, s.ejecta.law, l.totals);
    l.speeds.add(ens, st.density, b.M_lofted);
    const double n_grains = double(st.n_grains), n_glued = double(st.n_glued),
                 n_launched = double(st.n_launched);
    l.table.row({fb.theta_deg,
                 fb.area_m2,
                 b.M_reg,
                 1,
                 n_grains,
                 n_glued,
                 n_launched,
                 st.fraction,
                 b.M_lofted,
                 st.speed_p10,
                 st.speed_p50,
                 st.speed_p90,
                 st.elevation_p10,
                 st.elevation_p50,
                 st.elevation_p90,
                 st.fraction_above_escape,
                 st.fraction_above_system_escape,
                 st.unrecorded_rising_fraction,
                 b.s_c,
                 b.f_free,
                 b.share,
                 fb.crater_fraction});
    log_bin(fb, st, m, b);
  }
} // namespace cocoa::coupling
