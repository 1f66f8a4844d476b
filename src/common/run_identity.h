// What a run's hash is taken over: the parameters that decide its results,
// without where it runs (the folders) or on how many threads.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cocoa
{
  /// The entries that do not decide a run's results, left out of its
  /// identity by the pipeline's stages and DEM boxes (coupling/pipeline.cc,
  /// coupling/dem_bins_stage.cc) and by the standalone apps
  /// (common/application.cc): the DEM's thread count; what to do at a
  /// signal; when the wave and the dispersion checkpoint (their results are
  /// bit for bit those of an uninterrupted run: wave.checkpoint,
  /// dispersion.checkpoint); how often progress lines are printed. (Not
  /// DEM/Checkpoint/Interval, and no Resume entry: Resume = false asks not
  /// to reuse a checkpoint.) The one list: an entry belongs here only if
  /// every result file is the same whatever its value.
  const std::vector<std::string> &
  non_physics_entries();

  /// @p text (parameters as parameters_as_text() prints them, then "# input
  /// PATH HASH" lines) with every entry listed in @p dropped left out and, in every value and input
  /// line, a path that starts with one of the folders of @p folders
  /// replaced by its placeholder ({"results/dimorphos", "<output>"}). Two runs of the same physics in
  /// other folders, on other node shapes, get the same identity, so that a
  /// resubmitted job reuses their results and checkpoints.
  std::string
  run_identity(const std::string                                      &text,
               const std::vector<std::pair<std::string, std::string>> &folders,
               const std::vector<std::string> &dropped = non_physics_entries());
} // namespace cocoa
