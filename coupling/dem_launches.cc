#include "coupling/dem_launches.h"

#include "common/error.h"
#include "common/hdf5_file.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cocoa::coupling
{
  namespace
  {
    InputError
    bad(const std::string &path, const std::string &what, const std::string &why)
    {
      return InputError("'" + path + "', " + what + ": " + why +
                        " (doc/exchange.md, dem -> coupling; rerun the DEM of this bin).");
    }

    std::vector<Vector>
    rows3(const H5Reader &h5, const std::string &path, const std::string &name, std::size_t n)
    {
      const Array a = h5.read(name, 2);
      if (a.shape[0] != n || a.shape[1] != 3)
        throw bad(path, "dataset '" + name + "'",
                  "has shape " + std::to_string(a.shape[0]) + " x " + std::to_string(a.shape[1]) +
                    "; expected " + std::to_string(n) + " x 3");
      std::vector<Vector> out(n);
      for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k)
          {
            out[i][k] = a.data[3 * i + k];
            if (!std::isfinite(out[i][k]))
              throw bad(path, "dataset '" + name + "', row " + std::to_string(i), "not finite");
          }
      return out;
    }

    std::vector<double>
    column(const H5Reader &h5, const std::string &path, const std::string &name, std::size_t n)
    {
      const Array a = h5.read(name, 1);
      if (a.size() != n)
        throw bad(path, "dataset '" + name + "'",
                  "has " + std::to_string(a.size()) + " rows; expected " + std::to_string(n));
      for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(a.data[i]))
          throw bad(path, "dataset '" + name + "', row " + std::to_string(i), "not finite");
      return a.data;
    }

    double
    norm(const Vector &v)
    {
      return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
  } // namespace

  DemLaunches
  DemLaunches::read(const std::string &path)
  {
    const H5Reader h5(path);
    DemLaunches    l;
    l.path            = path;
    const Array r     = h5.read("radius_m", 1);
    const std::size_t n = r.size();
    l.radius          = column(h5, path, "radius_m", n);
    l.time            = column(h5, path, "launch_time_s", n);
    l.grain_id        = column(h5, path, "grain_id", n);
    l.position        = rows3(h5, path, "position_m", n);
    l.velocity        = rows3(h5, path, "velocity_m_s", n);
    for (const char *a : {"n_grains", "n_launched", "bed_mass_kg", "footprint_m2"})
      if (!h5.has_attribute(a))
        throw bad(path, std::string("attribute '") + a + "'", "missing");
    l.n_grains  = h5.number_attribute("n_grains");
    l.bed_mass  = h5.number_attribute("bed_mass_kg");
    l.footprint = h5.number_attribute("footprint_m2");
    if (h5.number_attribute("n_launched") != double(n))
      throw bad(path, "attribute 'n_launched'",
                std::to_string(h5.number_attribute("n_launched")) + " differs from the " +
                  std::to_string(n) + " rows of radius_m (truncated or inconsistent file)");
    if (!(l.n_grains >= double(n)) || !(l.bed_mass > 0) || !(l.footprint > 0))
      throw bad(path, "attributes", "need n_grains >= n_launched, bed_mass_kg > 0 and footprint_m2 > 0");
    for (std::size_t i = 0; i < n; ++i)
      {
        if (!(l.radius[i] > 0))
          throw bad(path, "dataset 'radius_m', row " + std::to_string(i), "a radius must be positive");
        if (!(l.grain_id[i] >= 0 && l.grain_id[i] < l.n_grains))
          throw bad(path, "dataset 'grain_id', row " + std::to_string(i), "outside 0..n_grains-1");
      }
    return l;
  }

  DemBed
  DemBed::read(const std::string &path)
  {
    const H5Reader h5(path);
    DemBed         b;
    b.path              = path;
    const std::size_t n = h5.read("radius_m", 1).size();
    if (n == 0)
      throw bad(path, "dataset 'radius_m'", "no grains");
    b.radius   = column(h5, path, "radius_m", n);
    b.state    = column(h5, path, "state", n);
    b.velocity = rows3(h5, path, "velocity_m_s", n);
    return b;
  }

  double
  weighted_quantile(std::vector<double> values, std::vector<double> w, double q)
  {
    if (values.empty())
      return NAN;
    std::vector<std::size_t> order(values.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return values[a] < values[b]; });
    const double total = std::accumulate(w.begin(), w.end(), 0.0);
    double       c     = 0;
    for (std::size_t k : order)
      {
        c += w[k];
        if (c >= q * total * (1 - 1e-12))
          return values[k];
      }
    return values[order.back()];
  }

  LaunchStatistics
  launch_statistics(const DemLaunches &l, const DemBed &bed, double v_esc, double v_sys,
                    double rising_speed, double floor_velocity)
  {
    LaunchStatistics s;
    if (double(bed.radius.size()) != l.n_grains)
      throw InputError("'" + bed.path + "' has " + std::to_string(bed.radius.size()) +
                       " grains but '" + l.path + "' says n_grains = " +
                       std::to_string(l.n_grains) + ": the files are of different runs.");
    double volume = 0;
    for (double r : bed.radius)
      volume += 4.0 / 3.0 * M_PI * r * r * r;
    s.density  = l.bed_mass / volume;
    s.n_grains = bed.radius.size();
    std::vector<char> launched(s.n_grains, 0);
    for (double id : l.grain_id)
      launched[static_cast<std::size_t>(id)] = 1;
    double unrecorded = 0;
    for (std::size_t i = 0; i < s.n_grains; ++i)
      {
        const double m = s.density * 4.0 / 3.0 * M_PI * std::pow(bed.radius[i], 3);
        if (bed.state[i] == 1)
          {
            ++s.n_glued;
            continue;
          }
        s.free_mass += m;
        if (!launched[i] && bed.velocity[i][2] - floor_velocity > rising_speed)
          unrecorded += m;
      }
    std::vector<double> speed, elevation, mass;
    double              above = 0, above_sys = 0;
    for (std::size_t j = 0; j < l.size(); ++j)
      {
        const double m = s.density * 4.0 / 3.0 * M_PI * std::pow(l.radius[j], 3);
        const double v = norm(l.velocity[j]);
        speed.push_back(v);
        elevation.push_back(std::atan2(l.velocity[j][2], std::hypot(l.velocity[j][0], l.velocity[j][1])) *
                            180 / M_PI);
        mass.push_back(m);
        s.launched_mass += m;
        above += v > v_esc ? m : 0;
        above_sys += v > v_sys ? m : 0;
      }
    s.n_launched = l.size();
    s.fraction   = s.free_mass > 0 ? s.launched_mass / s.free_mass : 0;
    s.unrecorded_rising_fraction = s.free_mass > 0 ? unrecorded / s.free_mass : 0;
    if (s.launched_mass > 0)
      {
        s.fraction_above_escape        = above / s.launched_mass;
        s.fraction_above_system_escape = above_sys / s.launched_mass;
      }
    set_launch_quantiles(s, speed, elevation, mass);
    return s;
  }

  void
  set_launch_quantiles(LaunchStatistics &s, const std::vector<double> &speed,
                       const std::vector<double> &elevation, const std::vector<double> &w)
  {
    s.speed_p10     = weighted_quantile(speed, w, 0.1);
    s.speed_p50     = weighted_quantile(speed, w, 0.5);
    s.speed_p90     = weighted_quantile(speed, w, 0.9);
    s.elevation_p10 = weighted_quantile(elevation, w, 0.1);
    s.elevation_p50 = weighted_quantile(elevation, w, 0.5);
    s.elevation_p90 = weighted_quantile(elevation, w, 0.9);
  }
} // namespace cocoa::coupling
