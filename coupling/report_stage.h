// The pipeline's last step, "report": report/summary.json of a pipeline
// run (coupling/run_summary.h) and, with Pipeline/Make figures, the figures
// and index.html that tools/make_figures.py draws.
#pragma once

#include "common/application.h"

namespace cocoa::coupling
{
  Stage
  make_report_stage();
} // namespace cocoa::coupling
