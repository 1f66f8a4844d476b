// The System of the declared defaults (a .prm that sets nothing), for the
// tests that need Dimorphos, Didymos and the heliocentric orbit as cocoa's
// runs see them by default.
#pragma once

#include "common/parameters.h"
#include "common/system.h"

namespace cocoa::testing
{
  /// System::from_parameters of a handler that declares System's entries
  /// and reads nothing.
  inline System
  default_system()
  {
    ParameterHandler prm;
    System::declare(prm);
    ParameterSource src;
    src.read(prm, "", {});
    return System::from_parameters(Parameters(prm, src));
  }
} // namespace cocoa::testing
