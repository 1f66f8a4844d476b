// A handler with the declared defaults, for the declared-defaults tests:
// System's entries and a stage's, read from a file that sets nothing.
#pragma once

#include "common/parameters.h"
#include "common/system.h"

#include <string>
#include <vector>

namespace cocoa::testing
{
  struct DeclaredHandler
  {
    ParameterHandler prm;
    ParameterSource  source;
    /// Declares System's entries, then calls each of @p declare (a
    /// stage's declarations, void(ParameterHandler &)), and reads nothing
    /// but @p overrides.
    template <class... Declare>
    explicit DeclaredHandler(const std::vector<std::string> &overrides, Declare... declare)
    {
      System::declare(prm);
      (declare(prm), ...);
      source.read(prm, "", overrides);
    }
    Parameters
    parameters() const
    {
      return Parameters(prm, source);
    }
  };
} // namespace cocoa::testing
