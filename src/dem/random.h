// The DEM's seeded random stream: the common sequential SplitMix64
// (common/splitmix64.h).
#pragma once

#include "common/splitmix64.h"

namespace cocoa::dem
{
  using Random = cocoa::SplitMix64;
} // namespace cocoa::dem
