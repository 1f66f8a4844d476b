#include "coupling/run_summary.h"

#include "common/csv.h"
#include "common/error.h"
#include "common/json.h"
#include "coupling/ensemble_spread.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

namespace cocoa::coupling
{
  namespace
  {
    std::map<std::string, std::string>
    flat(const std::string &path)
    {
      std::map<std::string, std::string> m;
      for (const auto &[k, v] : read_flat_json(path))
        m[k] = v;
      return m;
    }
    double
    number(const std::map<std::string, std::string> &m, const std::string &key,
           const std::string &path)
    {
      const auto it = m.find(key);
      if (it == m.end())
        throw InputError("'" + path + "' has no entry '" + key + "'.");
      return it->second == "null" ? NAN : std::stod(it->second);
    }
    /// Linear interpolation of column y at x of a table sorted by column xs.
    double
    at(const CsvTable &t, const std::string &xs, const std::string &y, double x)
    {
      const auto &a = t.column(xs);
      const auto &b = t.column(y);
      for (std::size_t k = 0; k + 1 < a.size(); ++k)
        if (a[k] <= x && x <= a[k + 1])
          return b[k] + (b[k + 1] - b[k]) * (x - a[k]) / (a[k + 1] - a[k]);
      return NAN;
    }

    /// The line-of-sight optical depths' macro-particle sampling errors
    /// (impacted, disk) at @p t of line_of_sight.csv under @p root (NaN if
    /// the file or the columns are absent: an older photometry).
    std::pair<double, double>
    sampling_errors(const std::string &root, double t)
    {
      const std::string los = root + "/photometry/line_of_sight.csv";
      if (!std::filesystem::exists(los))
        return {NAN, NAN};
      const CsvTable l(los);
      if (!l.has("sampling_error_tau_impacted"))
        return {NAN, NAN};
      for (std::size_t k = 0; k < l.rows(); ++k)
        if (std::abs(l.column("time_s")[k] - t) < 1e-6)
          return {l.column("sampling_error_tau_impacted")[k],
                  l.column("sampling_error_tau_disk")[k]};
      return {NAN, NAN};
    }

    std::vector<double>
    numbers(const nlohmann::ordered_json &j, const std::string &key, const std::string &path)
    {
      if (!j.contains(key) || !j[key].is_array())
        throw InputError("'" + path + "' has no array '" + key + "'.");
      return j[key].get<std::vector<double>>();
    }

    /// a[k] / b (b > 0), else NaN.
    std::vector<double>
    ratios_to(const std::vector<double> &a, double b)
    {
      std::vector<double> r;
      for (double x : a)
        r.push_back(b > 0 ? x / b : NAN);
      return r;
    }

    /// The spread of the DEM-derived numbers over the members of an
    /// ensemble of packing seeds (ejecta_summary.json's member_* arrays).
    /// The lofted masses and fractions are each member's own; the later
    /// stages ran once, on the ensemble, so the optical depths and the
    /// brightening of member k are propagated from its lofted mass
    /// (doc/dem.md, "Ensembles").
    JsonObject
    uncertainty(const std::string &es, const JsonObject &nominal, double los_err_imp,
                double los_err_disk)
    {
      const auto   e  = read_json(es);
      const auto  &v  = nominal.json();
      const double L  = v["lofted_mass_kg"].get<double>();
      const double H  = e["lofted_mass_impacted_hemisphere_kg"].get<double>();
      const double C  = e["crater_ejecta_mass_kg"].get<double>();
      const auto   Lk = numbers(e, "member_lofted_mass_kg", es);
      const auto   rL = ratios_to(Lk, L);
      const auto   rH = ratios_to(numbers(e, "member_lofted_mass_impacted_hemisphere_kg", es), H);
      std::vector<double> rF, dm;
      for (double x : Lk)
        rF.push_back(L + C > 0 ? (x + C) / (L + C) : NAN);
      const double peak = v["peak_brightening_mag"].get<double>();
      for (double r : rF)
        dm.push_back(scaled_brightening(peak, r));
      const std::string exact = "each member's own (exact: no dispersion needed)";
      const std::string by_mass =
        "propagated: the ensemble's value times the member's lofted mass over the ensemble's";
      JsonObject u;
      u.add("n_seeds_per_bin", double(Lk.size()))
        .add("spread_is", "std: sample standard deviation over the members (one packing seed "
                          "per bin each, DEM/Packing/Seed + k), the spread of a single-seed "
                          "run; the standard error of the value (the members' mean) is std / "
                          "sqrt(n_seeds_per_bin)")
        .add("lofted_mass_kg", spread_json(L, Lk, exact))
        .add("fraction_above_escape",
             spread_json(v["fraction_above_escape"].get<double>(),
                         numbers(e, "member_fraction_above_escape", es), exact))
        .add("fraction_above_system_escape",
             spread_json(v["fraction_above_system_escape"].get<double>(),
                         numbers(e, "member_fraction_above_system_escape", es), exact))
        .add("optical_depth_layer",
             spread_json(v["optical_depth_layer"].get<double>(),
                         scaled(v["optical_depth_layer"].get<double>(), rH),
                         by_mass + " over the impacted hemisphere (the layer's heights and sizes "
                                   "those of the ensemble)"));
      for (const char *w : {"impacted", "disk"})
        {
          const std::string k   = std::string("optical_depth_line_of_sight_") + w;
          const double      tau = v[k].is_number() ? v[k].get<double>() : NAN;
          u.add(k, spread_json(tau, scaled(tau, rL),
                               by_mass + " (the grains' paths those of the ensemble's "
                                         "macro-particles)"));
        }
      u.add("optical_depth_line_of_sight_impacted_sampling_error", los_err_imp)
        .add("optical_depth_line_of_sight_disk_sampling_error", los_err_disk)
        .add("peak_brightening_mag",
             spread_json(peak, dm,
                         "propagated: the dust's flux at the peak times (member's lofted mass "
                         "+ crater ejecta mass) / (ensemble's + crater ejecta mass), i.e. flux "
                         "proportional to dust mass at the ensemble's paths and sizes"));
      return u;
    }
  } // namespace

  std::string
  summary_json(const std::string &root, double t_snap)
  {
    const std::string es = root + "/ejecta/ejecta_summary.json";
    const auto        e  = flat(es);
    const std::string fs = root + "/floor/floor_summary.json";
    const auto        f  = flat(fs);
    // The floor motion from a DEM aggregate (Coupling/Floor/Source =
    // aggregate): no wave stage ran; its numbers come from the floor stage.
    const auto        src       = f.find("source");
    const bool        aggregate = src != f.end() && src->second == "aggregate";
    const std::string ws        = root + "/wave/wave_summary.json";
    const auto        w         = aggregate ? std::map<std::string, std::string>() : flat(ws);
    const CsvTable    od(root + "/photometry/optical_depth.csv");
    const CsvTable    lc(root + "/photometry/lightcurve.csv");
    double            peak = 0, peak_day = NAN;
    const auto       &dm = lc.column("delta_mag");
    const auto       &dd = lc.column("days_after_impact");
    for (std::size_t k = 0; k < dm.size(); ++k)
      if (dm[k] < peak)
        peak = dm[k], peak_day = dd[k];
    double            los_imp = NAN, los_disk = NAN;
    const std::string los = root + "/photometry/line_of_sight.csv";
    if (std::filesystem::exists(los))
      {
        const CsvTable l(los);
        for (std::size_t k = 0; k < l.rows(); ++k)
          if (std::abs(l.column("time_s")[k] - t_snap) < 1e-6)
            {
              los_imp  = l.column("mean_tau_impacted")[k];
              los_disk = l.column("mean_tau_disk")[k];
            }
      }
    const double tau = at(od, "time_s", "tau", t_snap);
    JsonObject   j;
    j.add("lofted_mass_kg", number(e, "lofted_mass_kg", es))
      .add("fraction_above_escape", number(e, "fraction_above_escape", es))
      .add("fraction_above_system_escape", number(e, "fraction_above_system_escape", es))
      .add("escape_speed_m_s", number(e, "escape_speed_m_s", es))
      .add("snapshot_time_s", t_snap)
      .add("optical_depth_layer", tau)
      .add("transmission_layer", std::exp(-tau))
      .add("optical_depth_line_of_sight_impacted", los_imp)
      .add("optical_depth_line_of_sight_disk", los_disk)
      .add("peak_brightening_mag", peak)
      .add("peak_brightening_days", peak_day)
      .add("max_peak_vr_m_s",
           aggregate ? number(f, "max_peak_vr_m_s", fs) : number(w, "max_peak_vr_m_s", ws))
      .add("shaken_area_m2", aggregate ? NAN : number(w, "shaken_area_m2", ws))
      .add("wave_end_time_s",
           aggregate ? number(f, "record_end_s", fs) : number(w, "end_time_s", ws))
      .add("n_bins", number(f, "n_bins", fs))
      .add("n_bins_dem", number(f, "n_bins_run", fs))
      .add("n_bins_truncated", number(f, "n_bins_truncated", fs))
      .add("n_macro_particles", number(e, "n_macro_particles", es));
    if (aggregate)
      j.add("floor_source", "aggregate").add("aggregate_run", f.at("aggregate_run"));
    // An ensemble of packing seeds per bin: the spread of its numbers (an
    // ensemble of one keeps the summary's members as they were).
    const auto seeds = e.find("n_seeds_per_bin");
    if (seeds != e.end() && std::stod(seeds->second) > 1)
      {
        const auto err = sampling_errors(root, t_snap);
        j.add("uncertainty", uncertainty(es, j, err.first, err.second));
      }
    return j.str();
  }

  std::string
  summary_text(const std::string &path)
  {
    const auto m = flat(path);
    auto       x = [&](const char *k) {
      return number(m, k, path);
    };
    // "value unit" or "value +- std unit (N seeds)" with the ensemble's spread.
    const auto   j     = read_json(path);
    const bool   ens   = j.contains("uncertainty");
    const double seeds = ens ? j["uncertainty"]["n_seeds_per_bin"].get<double>() : 1;
    auto         pm = [&](const char *k, const char *fmt, double scale, const std::string &unit) {
      char v[64], sd[64] = "", n[32] = "";
      std::snprintf(v, sizeof v, fmt, scale * x(k));
      if (ens && j["uncertainty"].contains(k))
        {
          std::snprintf(sd, sizeof sd, " +- %.2g",
                                scale * j["uncertainty"][k]["std"].get<double>());
          std::snprintf(n, sizeof n, " (%g seeds)", seeds);
        }
      return std::string(v) + sd + unit + n;
    };
    const std::string root = std::filesystem::path(path).parent_path().parent_path().string();
    const auto        err  = sampling_errors(root, x("snapshot_time_s"));
    char              sampling[160] = "";
    if (std::isfinite(err.first))
      std::snprintf(sampling, sizeof sampling,
                    "  %-32s +- %.2g impacted, +- %.2g disk (bootstrap over the macro-particles)\n",
                    "line-of-sight sampling error", err.first, err.second);
    std::ostringstream os;
    char               label[64], buf[900];
    std::snprintf(label, sizeof label, "optical depth at +%g s", x("snapshot_time_s"));
    std::snprintf(buf, sizeof buf,
                  "  lofted mass                      %s\n"
                  "  fraction above escape speed      %s (Dimorphos' %.3g m/s; "
                  "%s above the binary's)\n"
                  "  %-32s %s (layer model over the impacted "
                  "hemisphere; LICIACube's view through the grains: %s impacted, %s disk)\n"
                  "%s"
                  "  peak brightening                 %s at +%.3g d\n",
                  pm("lofted_mass_kg", "%.4g", 1, " kg").c_str(),
                  pm("fraction_above_escape", "%.3g", 100, " %").c_str(), x("escape_speed_m_s"),
                  pm("fraction_above_system_escape", "%.3g", 100, " %").c_str(), label,
                  pm("optical_depth_layer", "%.4g", 1, "").c_str(),
                  pm("optical_depth_line_of_sight_impacted", "%.4g", 1, "").c_str(),
                  pm("optical_depth_line_of_sight_disk", "%.4g", 1, "").c_str(), sampling,
                  pm("peak_brightening_mag", "%.3f", 1, " mag").c_str(),
                  x("peak_brightening_days"));
    os << buf;
    const char *los = "optical_depth_line_of_sight_impacted";
    if (ens && std::isfinite(err.first) && j["uncertainty"][los]["std"].is_number() &&
        err.first > j["uncertainty"][los]["std"].get<double>())
      {
        const double r = err.first / j["uncertainty"][los]["std"].get<double>();
        std::snprintf(buf, sizeof buf,
                      "  (the line-of-sight sampling error is %.2g times the seeds' propagated "
                      "spread: about %.2g times as many macro-particles, Coupling/Ejecta/Number "
                      "of macro-particles, would bring it below that spread, which may be "
                      "too small: see below)\n",
                      r, r * r);
        os << buf;
      }
    if (ens)
      os << "  (spread over the DEM's packing seeds: the sample standard deviation of the "
            "members; the optical depths and the brightening propagated from each member's "
            "lofted mass, the later stages run once on the ensemble: summary.json, "
            "'uncertainty'; an approximation: on the nominal the line-of-sight optical "
            "depth's propagated spread was 7 times smaller than that of the members' own "
            "pipelines, the brightening's 2.5 times larger, doc/dem.md)\n";
    return os.str();
  }
} // namespace cocoa::coupling
