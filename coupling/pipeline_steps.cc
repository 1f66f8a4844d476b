#include "coupling/pipeline_steps.h"

#include "common/json.h"
#include "coupling/aggregate_source.h"
#include "coupling/dem_bins_stage.h"
#include "coupling/dem_members.h"
#include "coupling/ejecta_stage.h"
#include "coupling/floor_stage.h"
#include "coupling/parameter_tools.h"
#include "coupling/report_stage.h"
#include "dispersion/dispersion_stage.h"
#include "photometry/photometry_stage.h"
#include "wave/stage.h"

#include <filesystem>

namespace fs = std::filesystem;

namespace cocoa::coupling
{
  namespace
  {
    bool
    floor_from_aggregate(const Parameters &p)
    {
      return p.get("Coupling/Floor/Source") == "aggregate";
    }

    std::vector<std::string>
    existing(std::vector<std::string> files)
    {
      std::vector<std::string> out;
      for (auto &f : files)
        if (fs::exists(f))
          out.push_back(f);
      return out;
    }

    /// With Coupling/Floor/Source = aggregate the floor reads an aggregate
    /// run's receivers, and the wave stage is not run.
    Step
    wave_step()
    {
      return {"wave", wave::make_stage, nullptr, nullptr, [](const Parameters &p) {
                return !floor_from_aggregate(p);
              }};
    }

    Step
    floor_step()
    {
      return {"floor", make_floor_stage,
              [](ParameterHandler &h, const Parameters &p, const std::string &root, bool) {
                if (!floor_from_aggregate(p))
                  set_entry(h, "Coupling/Floor/Surface history", root + "/wave/surface_history.h5");
              },
              [](const std::string &root, const Parameters &p) {
                if (!floor_from_aggregate(p))
                  return std::vector<std::string>{root + "/wave/surface_history.h5"};
                const AggregateRun a(p.get("Coupling/Floor/Aggregate/Run"));
                return std::vector<std::string>{a.history, a.system};
              }};
    }

    Step
    dem_step()
    {
      return {"dem", make_dem_bins_stage,
              [](ParameterHandler &h, const Parameters &, const std::string &root, bool) {
                set_entry(h, "Coupling/DEM/Floor bins", root + "/floor/floor_bins.csv");
              },
              [](const std::string &root, const Parameters &) {
                std::vector<std::string> f{root + "/floor/floor_bins.csv"};
                if (fs::exists(f[0]))
                  for (const auto &b : read_floor_bins(f[0]))
                    f.push_back(root + "/floor/" + b.name() + ".csv");
                return f;
              }};
    }

    Step
    ejecta_step()
    {
      return {"ejecta", make_ejecta_stage,
              [](ParameterHandler &h, const Parameters &, const std::string &root, bool) {
                set_entry(h, "Coupling/Ejecta/Floor bins", root + "/floor/floor_bins.csv");
                set_entry(h, "Coupling/Ejecta/DEM directory", root + "/dem");
              },
              [](const std::string &root, const Parameters &p) {
                std::vector<std::string> f{root + "/floor/floor_bins.csv"};
                if (fs::exists(f[0]))
                  for (const auto &b : read_floor_bins(f[0]))
                    if (b.run_dem)
                      for (int k = 0; k < seeds_per_bin(p); ++k)
                        for (const char *n : {"/launches.h5", "/final_state.h5"})
                          f.push_back(root + "/dem/" + member_folder(b.name(), k) + n);
                return existing(f);
              }};
    }

    Step
    dispersion_step()
    {
      return {"dispersion", dispersion::make_stage,
              [](ParameterHandler &h, const Parameters &, const std::string &root, bool) {
                set_entry(h, "Dispersion/Ejecta/Source", "file");
                set_entry(h, "Dispersion/Ejecta/File", root + "/ejecta/ejecta.h5");
              },
              [](const std::string &root, const Parameters &) {
                return existing({root + "/ejecta/ejecta.h5"});
              }};
    }

    /// The photometry's layer model (PHYSICS.md section 6) filled with the
    /// lofted regolith: its mass and size distribution.
    void
    layer_from_ejecta(ParameterHandler &h, const Parameters &p, const std::string &root, bool ready)
    {
      const double q = p.get_double("Coupling/Ejecta/Power-law index");
      set_entry(h, "Photometry/Layer/Minimum radius", p.get("Coupling/Ejecta/Minimum radius"));
      set_entry(h, "Photometry/Layer/Maximum radius", p.get("Coupling/Ejecta/Maximum radius"));
      set_entry(h, "Photometry/Layer/Grain density", p.get("Coupling/Regolith/Grain density"));
      set_entry(h, "Photometry/Layer/Mass distribution exponent", number_text((q - 2) / 3));
      set_entry(h, "Photometry/Layer/Size distribution", "size law");
      for (const char *k : {"Size law", "Power-law index", "Index below break", "Index above break",
                            "Break radius"})
        set_entry(h, std::string("Photometry/Layer/") + k,
                  p.get(std::string("Coupling/Ejecta/") + k));
      // The layer covers the impacted hemisphere: the mass lofted
      // there, its sizes from the smallest radius cohesion lets go
      // (mass-weighted over its bins; ejecta_summary.json).
      const std::string es = root + "/ejecta/ejecta_summary.json";
      if (ready)
        for (const auto &[k, v] : read_flat_json(es))
          {
            if (k == "lofted_mass_impacted_hemisphere_kg")
              set_entry(h, "Photometry/Layer/Total mass", v);
            else if (k == "smallest_lofted_radius_impacted_hemisphere_m")
              set_entry(h, "Photometry/Layer/Smallest lofted radius", v);
          }
    }

    Step
    photometry_step()
    {
      return {"photometry", photometry::make_stage,
              [](ParameterHandler &h, const Parameters &p, const std::string &root, bool ready) {
                set_entry(h, "Photometry/Input/States file", root + "/dispersion/states.h5");
                set_entry(h, "Photometry/Input/Heights file", root + "/dispersion/heights.csv");
                if (p.get_bool("Pipeline/Layer from the ejecta"))
                  layer_from_ejecta(h, p, root, ready);
              },
              [](const std::string &root, const Parameters &) {
                return existing({root + "/dispersion/states.h5", root + "/dispersion/heights.csv",
                                 root + "/ejecta/ejecta_summary.json"});
              }};
    }

    Step
    report_step()
    {
      return {"report", make_report_stage, nullptr,
              [](const std::string &root, const Parameters &p) {
                std::vector<std::string> f;
                for (const char *n : {"wave", "floor", "dem", "ejecta", "dispersion", "photometry"})
                  if (std::string(n) != "wave" || !floor_from_aggregate(p))
                    f.push_back(root + "/" + n + "/" + n + ".run.json");
                return existing(f);
              }};
    }
  } // namespace

  std::vector<Step>
  steps()
  {
    return {wave_step(),       floor_step(),      dem_step(),   ejecta_step(),
            dispersion_step(), photometry_step(), report_step()};
  }
} // namespace cocoa::coupling
