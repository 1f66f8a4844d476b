#include "coupling/aggregate_source.h"

#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace cocoa::coupling
{
  namespace
  {
    const std::string rerun = "run cocoa-dem with 'DEM/Mode = aggregate' into that folder, or "
                              "point 'Coupling/Floor/Aggregate/Run' at the folder of such a run";

    std::string
    number(double x)
    {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.10g", x);
      return buf;
    }

    double
    member(const std::vector<std::pair<std::string, std::string>> &m, const std::string &key,
           const std::string &path)
    {
      for (const auto &[k, v] : m)
        if (k == key)
          try
            {
              return std::stod(v);
            }
          catch (const std::exception &)
            {
              break;
            }
      throw InputError("'" + path + "' has no number '" + key +
                       "' (the system.json a cocoa stage writes beside its results); " + rerun +
                       ".");
    }

    /// system.json's body against the pipeline's.
    void
    check_body(const std::string &path, const BodyToMatch &body)
    {
      const auto m = read_flat_json(path);
      const struct
      {
        const char *key, *what, *entry;
        double      want;
      } items[] = {
        {"dimorphos_radius_m", "Dimorphos' radius", "System/Dimorphos/Radius", body.radius_m},
        {"dimorphos_mass_kg", "Dimorphos' mass", "System/Dimorphos/Mass", body.mass_kg},
        {"momentum_kg_m_s", "the momentum delivered by the projectile", "System/Projectile",
         body.momentum_kg_m_s},
      };
      for (const auto &i : items)
        {
          const double got = member(m, i.key, path);
          if (!(std::abs(got - i.want) <= 1e-6 * std::abs(i.want)))
            throw InputError("The aggregate run '" + path + "' was made for another body: " +
                             i.what + " " + number(got) + " (" + i.key +
                             ") where the pipeline has " + number(i.want) + " ('" + i.entry +
                             "'). Rerun the aggregate with the pipeline's System section, or "
                             "give the pipeline the aggregate's.");
        }
    }
  } // namespace

  AggregateRun::AggregateRun(const std::string &f)
    : folder(f)
    , history(f + "/surface_history.h5")
    , system(f + "/system.json")
  {}

  AggregateReceivers
  check_aggregate_run(const AggregateRun &run, const BodyToMatch &body)
  {
    namespace fs = std::filesystem;
    if (!fs::is_directory(run.folder))
      throw InputError("The aggregate run folder '" + run.folder + "' does not exist; " + rerun +
                       ".");
    for (const std::string &f : {run.history, run.system})
      if (!fs::exists(f))
        throw InputError("'" + f + "' is missing: '" + run.folder +
                         "' is not a complete aggregate run; " + rerun + ".");
    const H5Reader    h5(run.history);
    const std::string stage = h5.has_attribute("stage") ? h5.string_attribute("stage") : "";
    if (stage != "dem")
      throw InputError("'" + run.history +
                       "' was not written by the DEM aggregate (its root "
                       "attribute 'stage' is '" +
                       stage + "', not 'dem'); " + rerun + ".");
    for (const char *d : {"time", "receivers/theta_deg", "receivers/depth", "radial/velocity",
                          "radial/displacement"})
      if (!h5.has(d))
        throw InputError("'" + run.history + "' has no dataset '" + d +
                         "' (doc/exchange.md, wave -> coupling: the aggregate's receivers); " +
                         rerun + ".");
    AggregateReceivers r;
    r.theta_deg = h5.read("receivers/theta_deg", 1).data;
    r.depth     = h5.read("receivers/depth", 1).data;
    if (r.theta_deg.empty())
      throw InputError("'" + run.history +
                       "' has no receivers (no grain lay within "
                       "'DEM/Aggregate/Receivers/Depth' of the surface); rerun the aggregate "
                       "with a larger receiver depth.");
    if (r.depth.size() != r.theta_deg.size())
      throw InputError("'" + run.history + "': receivers/depth has " +
                       std::to_string(r.depth.size()) + " values, receivers/theta_deg " +
                       std::to_string(r.theta_deg.size()) + "; " + rerun + ".");
    const std::vector<double> t = h5.read("time", 1).data;
    r.end_time_s                = t.empty() ? 0.0 : t.back();
    check_body(run.system, body);
    return r;
  }
} // namespace cocoa::coupling
