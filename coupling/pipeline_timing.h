// pipeline_timing.csv in a pipeline's output directory: the wall time of
// the last run of each stage (a skipped stage keeps its time).
#pragma once

#include <string>

namespace cocoa::coupling
{
  /// Record @p step's wall time [s] in @p dir/pipeline_timing.csv (rank 0).
  void
  record_time(const std::string &dir, const std::string &step, double seconds);

  /// "wave 1 min 2 s, floor 0.3 s, ..." of @p dir/pipeline_timing.csv
  /// ("" if it does not exist).
  std::string
  stage_times(const std::string &dir);
} // namespace cocoa::coupling
