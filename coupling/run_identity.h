// What a run's hash is taken over: the parameters that decide its results,
// without where it runs (the folders) or on how many threads.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cocoa::coupling
{
  /// @p text (parameters as parameters_as_text() prints them, then "# input
  /// PATH HASH" lines) with every entry listed in @p dropped left out (the
  /// thread count; what to do at a signal; when the wave and the dispersion
  /// checkpoint, which leaves their results as they are) and, in every value and input
  /// line, a path that starts with one of the folders of @p folders
  /// replaced by its placeholder ({"results/dimorphos", "<output>"}). Two runs of the same physics in
  /// other folders, on other node shapes, get the same identity, so that a
  /// resubmitted job reuses their results and checkpoints.
  std::string
  run_identity(const std::string &                                     text,
               const std::vector<std::pair<std::string, std::string>> &folders,
               const std::vector<std::string> &dropped = {"DEM/Threads",
                                                          "DEM/Checkpoint/At signal",
                                                          "Wave/Checkpoint/Interval",
                                                          "Wave/Checkpoint/At signal",
                                                          "Dispersion/Checkpoint/Interval",
                                                          "Dispersion/Checkpoint/At signal"});
} // namespace cocoa::coupling
