#include "coupling/ensemble_spread.h"

#include "common/error.h"

#include <algorithm>
#include <cmath>

namespace cocoa::coupling
{
  Spread
  spread_of(const std::vector<double> &x)
  {
    if (x.empty())
      throw InputError("spread_of: no members.");
    Spread s;
    s.n = x.size();
    for (double v : x)
      s.mean += v / double(s.n);
    double ss = 0;
    for (double v : x)
      ss += (v - s.mean) * (v - s.mean);
    s.std = s.n > 1 ? std::sqrt(ss / double(s.n - 1)) : 0.0;
    s.min = *std::min_element(x.begin(), x.end());
    s.max = *std::max_element(x.begin(), x.end());
    return s;
  }

  double
  scaled_brightening(double delta_mag, double r)
  {
    return -2.5 * std::log10(1 + (std::pow(10, -0.4 * delta_mag) - 1) * r);
  }

  JsonObject
  spread_json(double value, const std::vector<double> &members, const std::string &method)
  {
    const Spread s = spread_of(members);
    JsonObject   j;
    j.add("value", value)
      .add("std", s.std)
      .add("min", s.min)
      .add("max", s.max)
      .add("members", members)
      .add("method", method);
    return j;
  }

  std::vector<double>
  scaled(double value, const std::vector<double> &ratios)
  {
    std::vector<double> out;
    for (double r : ratios)
      out.push_back(value * r);
    return out;
  }
} // namespace cocoa::coupling
