#include "coupling/surface_history.h"

#include "common/error.h"
#include "common/hdf5_file.h"

#include <algorithm>
#include <cmath>

namespace cocoa::coupling
{
  std::vector<double>
  SurfaceHistory::velocity_history(std::size_t r) const
  {
    std::vector<double> v(nt);
    for (std::size_t k = 0; k < nt; ++k)
      v[k] = vr(k, r);
    return v;
  }

  SurfaceHistory
  SurfaceHistory::read(const std::string &path)
  {
    const H5Reader h5(path);
    SurfaceHistory s;
    s.path = path;
    auto bad = [&](const std::string &dataset, const std::string &why) {
      return InputError(
        "'" + path + "', dataset '" + dataset + "': " + why +
        " (doc/exchange.md, wave -> coupling; rerun the stage that wrote it: the wave "
        "stage, or the DEM aggregate with Coupling/Floor/Source = aggregate).");
    };
    const Array t = h5.read("time", 1);
    s.nt          = t.size();
    if (s.nt < 3)
      throw bad("time", "fewer than 3 samples");
    s.time = t.data;
    for (std::size_t k = 0; k < s.nt; ++k)
      {
        if (!std::isfinite(s.time[k]))
          throw bad("time", "sample " + std::to_string(k) + " is not finite");
        if (k > 0 && !(s.time[k] > s.time[k - 1]))
          throw bad("time", "times must increase strictly (sample " + std::to_string(k) + ")");
      }
    const Array th = h5.read("receivers/theta_deg", 1);
    s.nr           = th.size();
    if (s.nr == 0)
      throw bad("receivers/theta_deg", "no receivers");
    auto vector_of = [&](const std::string &name) {
      const Array a = h5.read(name, 1);
      if (a.size() != s.nr)
        throw bad(name, "has " + std::to_string(a.size()) + " values; receivers/theta_deg has " +
                          std::to_string(s.nr));
      return a.data;
    };
    s.theta_deg   = th.data;
    s.azimuth_deg = vector_of("receivers/azimuth_deg");
    s.depth       = vector_of("receivers/depth");
    for (std::size_t r = 0; r < s.nr; ++r)
      {
        if (!(s.theta_deg[r] >= -1e-9 && s.theta_deg[r] <= 180 + 1e-9))
          throw bad("receivers/theta_deg", "value " + std::to_string(s.theta_deg[r]) +
                                             " of receiver " + std::to_string(r) +
                                             " is outside 0..180");
        if (!(s.depth[r] >= 0) || !std::isfinite(s.depth[r]))
          throw bad("receivers/depth", "receiver " + std::to_string(r) + " has a negative or non-finite depth");
      }
    auto matrix_of = [&](const std::string &name) {
      const Array a = h5.read(name, 2);
      if (a.shape[0] != s.nt || a.shape[1] != s.nr)
        throw bad(name, "has shape " + std::to_string(a.shape[0]) + " x " +
                          std::to_string(a.shape[1]) + "; expected " + std::to_string(s.nt) +
                          " x " + std::to_string(s.nr) + " (time x receivers)");
      for (std::size_t i = 0; i < a.data.size(); ++i)
        if (!std::isfinite(a.data[i]))
          throw bad(name, "sample " + std::to_string(i / s.nr) + " of receiver " +
                            std::to_string(i % s.nr) + " is not finite");
      return a.data;
    };
    s.radial_velocity     = matrix_of("radial/velocity");
    s.radial_displacement = matrix_of("radial/displacement");
    return s;
  }

  std::vector<ThetaBin>
  make_bins(const SurfaceHistory &h, double max_depth, unsigned int stride, double radius)
  {
    if (stride == 0)
      throw InputError("make_bins: the ring stride must be at least 1.");
    std::vector<double> rings = h.theta_deg;
    std::sort(rings.begin(), rings.end());
    rings.erase(std::unique(rings.begin(), rings.end(),
                            [](double a, double b) { return std::abs(a - b) < 1e-6; }),
                rings.end());
    std::vector<double> chosen;
    for (std::size_t i = 0; i < rings.size(); i += stride)
      chosen.push_back(rings[i]);
    std::vector<ThetaBin> bins(chosen.size());
    for (std::size_t b = 0; b < chosen.size(); ++b)
      {
        ThetaBin &bin = bins[b];
        bin.theta_deg = chosen[b];
        bin.lo_deg    = b == 0 ? 0.0 : 0.5 * (chosen[b - 1] + chosen[b]);
        bin.hi_deg    = b + 1 == chosen.size() ? 180.0 : 0.5 * (chosen[b] + chosen[b + 1]);
        bin.area_m2   = 2 * M_PI * radius * radius *
                      (std::cos(bin.lo_deg * M_PI / 180) - std::cos(bin.hi_deg * M_PI / 180));
        for (std::size_t r = 0; r < h.nr; ++r)
          if (std::abs(h.theta_deg[r] - bin.theta_deg) < 1e-6 && h.depth[r] <= max_depth)
            bin.receivers.push_back(r);
        if (bin.receivers.empty())
          throw InputError("'" + h.path + "': no receiver of the ring at theta = " +
                           std::to_string(bin.theta_deg) + " deg is at most " +
                           std::to_string(max_depth) +
                           " m deep; raise 'Coupling/Floor/Receiver depth'.");
      }
    return bins;
  }
} // namespace cocoa::coupling
