// The spread of the DEM-derived numbers over an ensemble of packing seeds
// (coupling/dem_members.h): per-member values, their standard deviation,
// and the propagation of the members' lofted masses to the optical depths
// and the brightening, which the later stages compute once, for the
// ensemble (doc/dem.md, "Ensembles"). Pure functions.
#pragma once

#include "common/json.h"

#include <string>
#include <vector>

namespace cocoa::coupling
{
  struct Spread
  {
    double      mean = 0, std = 0, min = 0, max = 0;
    std::size_t n = 0;
  };

  /// Mean, sample standard deviation (n - 1 in the denominator; 0 for one
  /// value), minimum and maximum of @p x (InputError if empty).
  Spread
  spread_of(const std::vector<double> &x);

  /// The brightening @p delta_mag (< 0: brighter) with the dust's flux
  /// multiplied by @p flux_ratio: -2.5 log10(1 + (10^(-0.4 dm) - 1) r).
  double
  scaled_brightening(double delta_mag, double flux_ratio);

  /// {"value": @p value, "std", "min", "max", "members", "method"}: the
  /// ensemble's @p value and the spread of @p members.
  JsonObject
  spread_json(double value, const std::vector<double> &members, const std::string &method);

  /// @p value * @p ratios[k] for each k.
  std::vector<double>
  scaled(double value, const std::vector<double> &ratios);
} // namespace cocoa::coupling
