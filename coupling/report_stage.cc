#include "coupling/report_stage.h"

#include "common/data_directory.h"
#include "common/error.h"
#include "coupling/run_summary.h"

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace fs = std::filesystem;

namespace cocoa::coupling
{
  namespace
  {
    void
    declare(ParameterHandler &prm)
    {
      cocoa::declare(prm, "Pipeline/Make figures", "true", Patterns::Bool(), "-",
                     "Draw the figures and write report/index.html (tools/make_figures.py, "
                     "Python 3 with numpy, matplotlib and h5py) after the stages have run; "
                     "report/summary.json is written in any case.");
      cocoa::declare(prm, "Pipeline/Python", "/usr/bin/python3", Patterns::Anything(), "path",
                     "Python interpreter with numpy, matplotlib and h5py (Debian's).");
    }

    void
    check(const Parameters &p, const System &)
    {
      if (p.get_bool("Pipeline/Make figures") && !fs::exists(p.get("Pipeline/Python")))
        throw p.error("Pipeline/Python", "no such interpreter; run tools/setup.");
      if (p.get_bool("Pipeline/Make figures") &&
          !fs::exists(data_directory() + "/tools/make_figures.py"))
        throw p.error("Pipeline/Make figures",
                      "tools/make_figures.py is missing from cocoa's data folder '" +
                        data_directory() + "'; reinstall cocoa.");
    }

    void
    run(RunContext &ctx)
    {
      if (!ctx.verbose)
        return;
      const std::string root = fs::path(ctx.output.directory()).parent_path().string();
      write_file_atomically(ctx.output.file("summary.json"), summary_json(root));
      if (!ctx.parameters.get_bool("Pipeline/Make figures"))
        return;
      const std::string cmd = "'" + ctx.parameters.get("Pipeline/Python") + "' '" +
                              data_directory() + "/tools/make_figures.py' '" + root + "'";
      std::cout << "report: " << cmd << std::endl;
      if (std::system(cmd.c_str()) != 0)
        throw RunError("Drawing the figures failed (see the messages above); the results "
                       "themselves are complete in " +
                       root +
                       ". Check Pipeline/Python (numpy, matplotlib, h5py: run tools/setup).");
    }
  } // namespace

  Stage
  make_report_stage()
  {
    return {"report",
            "summary.json, the figures and index.html of a pipeline run",
            "serial (rank 0).",
            declare,
            check,
            nullptr,
            run};
  }
} // namespace cocoa::coupling
