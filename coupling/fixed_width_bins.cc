#include "coupling/fixed_width_bins.h"

#include "common/error.h"

#include <cmath>
#include <cstdio>

namespace cocoa::coupling
{
  namespace
  {
    std::size_t
    bin_count(double width)
    {
      return static_cast<std::size_t>(std::lround(180.0 / width));
    }

    std::string
    number(double x)
    {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", x);
      return buf;
    }
  } // namespace

  bool
  divides_half_circle(double width)
  {
    if (!(width > 0) || width > 180)
      return false;
    const double n = 180.0 / width;
    return std::abs(n - std::round(n)) < 1e-9 * n;
  }

  std::vector<ThetaBin>
  fixed_width_bins(const std::vector<double> &theta_deg, const std::vector<double> &depth,
                   double max_depth, double width, double radius, const std::string &path)
  {
    if (!divides_half_circle(width))
      throw InputError("fixed_width_bins: the bin width " + number(width) +
                       " deg does not divide 180 deg.");
    const std::size_t     n = bin_count(width);
    std::vector<ThetaBin> bins(n);
    for (std::size_t b = 0; b < n; ++b)
      {
        ThetaBin &bin = bins[b];
        bin.lo_deg    = b * width;
        bin.hi_deg    = b + 1 == n ? 180.0 : (b + 1) * width;
        bin.theta_deg = 0.5 * (bin.lo_deg + bin.hi_deg);
        bin.area_m2   = 2 * M_PI * radius * radius *
                      (std::cos(bin.lo_deg * M_PI / 180) - std::cos(bin.hi_deg * M_PI / 180));
      }
    for (std::size_t r = 0; r < theta_deg.size(); ++r)
      {
        if (!(depth[r] <= max_depth))
          continue;
        const double      t = std::min(std::max(theta_deg[r], 0.0), 180.0);
        const std::size_t b = std::min(n - 1, static_cast<std::size_t>(t / width));
        bins[b].receivers.push_back(r);
      }
    std::size_t used = 0;
    for (const ThetaBin &bin : bins)
      used += bin.receivers.size();
    for (const ThetaBin &bin : bins)
      if (bin.receivers.empty())
        throw InputError("'" + path + "': no receiver at most " + number(max_depth) +
                         " m deep has its theta in the bin " + number(bin.lo_deg) + "-" +
                         number(bin.hi_deg) + " deg (" + std::to_string(used) + " of " +
                         std::to_string(theta_deg.size()) +
                         " receivers are that shallow); every band of the surface needs one: "
                         "widen 'Coupling/Floor/Aggregate/Bin width', raise "
                         "'Coupling/Floor/Aggregate/Receiver depth' (at most the aggregate's "
                         "'DEM/Aggregate/Receivers/Depth') or run a finer aggregate.");
    return bins;
  }
} // namespace cocoa::coupling
