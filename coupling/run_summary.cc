#include "coupling/run_summary.h"

#include "common/csv.h"
#include "common/error.h"
#include "common/json.h"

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
    const auto &      dm = lc.column("delta_mag");
    const auto &      dd = lc.column("days_after_impact");
    for (std::size_t k = 0; k < dm.size(); ++k)
      if (dm[k] < peak)
        peak = dm[k], peak_day = dd[k];
    double los_imp = NAN, los_disk = NAN;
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
    return j.str();
  }

  std::string
  summary_text(const std::string &path)
  {
    const auto         m = flat(path);
    auto               x = [&](const char *k) { return number(m, k, path); };
    std::ostringstream os;
    char               label[64], buf[700];
    std::snprintf(label, sizeof label, "optical depth at +%g s", x("snapshot_time_s"));
    std::snprintf(buf, sizeof buf,
                  "  lofted mass                      %.4g kg\n"
                  "  fraction above escape speed      %.3g %% (Dimorphos' %.3g m/s; "
                  "%.3g %% above the binary's)\n"
                  "  %-32s %.4g (layer model over the impacted "
                  "hemisphere; LICIACube's view through the grains: %.4g impacted, %.4g disk)\n"
                  "  peak brightening                 %.3f mag at +%.3g d\n",
                  x("lofted_mass_kg"), 100 * x("fraction_above_escape"), x("escape_speed_m_s"),
                  100 * x("fraction_above_system_escape"), label,
                  x("optical_depth_layer"), x("optical_depth_line_of_sight_impacted"),
                  x("optical_depth_line_of_sight_disk"), x("peak_brightening_mag"),
                  x("peak_brightening_days"));
    os << buf;
    return os.str();
  }
} // namespace cocoa::coupling
