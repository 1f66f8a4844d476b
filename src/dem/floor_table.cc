#include "dem/floor_table.h"

#include "common/csv.h"
#include "common/error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cocoa::dem
{
  FloorTable::FloorTable(const std::string &path)
    : path(path)
  {
    const CsvTable t(path);
    t.require({"time_s", "displacement_m", "velocity_m_s"});
    time = t.column("time_s");
    disp = t.column("displacement_m");
    vel  = t.column("velocity_m_s");
    if (time.size() < 2)
      throw InputError("The floor-motion table '" + path +
                       "' needs at least 2 rows.");
    for (std::size_t k = 0; k < time.size(); ++k)
      {
        if (!std::isfinite(time[k]) || !std::isfinite(disp[k]) ||
            !std::isfinite(vel[k]))
          throw InputError("The floor-motion table '" + path + "', data row " +
                           std::to_string(k + 1) + ": values must be finite.");
        if (k > 0 && !(time[k] > time[k - 1]))
          throw InputError("The floor-motion table '" + path + "', data row " +
                           std::to_string(k + 1) +
                           ": times must increase strictly.");
      }
  }

  double
  FloorTable::interpolate(const std::vector<double> &y, double t) const
  {
    if (t <= time.front())
      return t < time.front() ? 0 : y.front();
    if (t >= time.back())
      return y.back();
    const auto   it = std::upper_bound(time.begin(), time.end(), t);
    const auto   k  = static_cast<std::size_t>(it - time.begin());
    const double w  = (t - time[k - 1]) / (time[k] - time[k - 1]);
    return (1 - w) * y[k - 1] + w * y[k];
  }

  double
  FloorTable::displacement(double t) const
  {
    return t > time.back() ? disp.back() + vel.back() * (t - time.back()) : interpolate(disp, t);
  }

  double
  FloorTable::velocity(double t) const
  {
    return interpolate(vel, t);
  }

  double
  FloorTable::peak_speed() const
  {
    double m = 0;
    for (double v : vel)
      m = std::max(m, std::abs(v));
    return m;
  }

  double
  FloorTable::end_time() const
  {
    return time.back();
  }

  double
  FloorTable::fastest_rise_after(double t) const
  {
    // Piecewise linear: the largest value from t on is at t itself or at a
    // later row.
    double m = std::max(0.0, velocity(t));
    for (auto it = std::upper_bound(time.begin(), time.end(), t); it != time.end(); ++it)
      m = std::max(m, vel[static_cast<std::size_t>(it - time.begin())]);
    return m;
  }

  std::string
  FloorTable::describe() const
  {
    std::ostringstream os;
    os << "table '" << path << "': " << time.size() << " rows, t = "
       << time.front() << " .. " << time.back() << " s, peak speed "
       << peak_speed() << " m/s";
    if (vel.back() != 0)
      os << ", moving on at " << vel.back() << " m/s after its end";
    return os.str();
  }
} // namespace cocoa::dem
