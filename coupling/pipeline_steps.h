// The steps of the pipeline (`cocoa FILE.prm`): wave, floor, dem, ejecta,
// dispersion, photometry and report, each a stage run in its own subfolder
// of the output directory, with the inputs it takes from the earlier ones
// (doc/pipeline.md).
#pragma once

#include "common/application.h"

#include <functional>
#include <string>
#include <vector>

namespace cocoa::coupling
{
  /// A step of the pipeline: a stage run in its own subfolder of the
  /// output directory.
  struct Step
  {
    std::string            name;
    std::function<Stage()> make;
    /// Set the stage's inputs (outputs of earlier steps under root);
    /// @p ready is false in the check before any work, when they may not
    /// exist yet.
    std::function<void(ParameterHandler &, const Parameters &pipeline, const std::string &root,
                       bool ready)>
      connect = nullptr;
    /// The files this step reads (earlier steps' outputs, or the aggregate
    /// run the floor reads): their contents' hashes enter this step's input
    /// hash.
    std::function<std::vector<std::string>(const std::string &root, const Parameters &pipeline)>
      inputs = nullptr;
    /// Whether the run needs this step (empty: always); a step not needed
    /// is not run and later steps do not read it.
    std::function<bool(const Parameters &pipeline)> needed = nullptr;
  };

  /// The steps in the order they run.
  std::vector<Step>
  steps();
} // namespace cocoa::coupling
