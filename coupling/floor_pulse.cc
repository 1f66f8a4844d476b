#include "coupling/floor_pulse.h"

#include "common/csv.h"
#include "common/error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cocoa::coupling
{
  std::vector<double>
  pointwise_median(const std::vector<std::vector<double>> &histories)
  {
    if (histories.empty())
      throw InputError("pointwise_median: no histories.");
    const std::size_t n = histories.front().size();
    for (const auto &h : histories)
      if (h.size() != n)
        throw InputError("pointwise_median: histories of different lengths.");
    std::vector<double> out(n), column(histories.size());
    const std::size_t   m = histories.size();
    for (std::size_t k = 0; k < n; ++k)
      {
        for (std::size_t r = 0; r < m; ++r)
          column[r] = histories[r][k];
        std::sort(column.begin(), column.end());
        out[k] = m % 2 ? column[m / 2] : 0.5 * (column[m / 2 - 1] + column[m / 2]);
      }
    return out;
  }

  PulseWindow
  find_main_pulse(const std::vector<double> &t,
                  const std::vector<double> &v,
                  const PulseWindowSettings &s)
  {
    const std::size_t n = t.size();
    if (n < 3 || v.size() != n)
      throw InputError("A history needs at least 3 samples (and as many values as times).");
    for (std::size_t k = 1; k < n; ++k)
      if (!(t[k] > t[k - 1]))
        throw InputError("History times must increase strictly (sample " +
                         std::to_string(k) + ").");
    if (!(s.quiet_fraction > 0 && s.quiet_fraction < 1) || !(s.quiet_duration > 0) ||
        !(s.taper >= 0 && s.taper <= s.quiet_duration))
      throw InputError("Pulse window: need 0 < quiet fraction < 1, quiet duration > 0 "
                       "and 0 <= taper <= quiet duration.");
    std::size_t ip = 0;
    for (std::size_t k = 1; k < n; ++k)
      if (std::abs(v[k]) > std::abs(v[ip]))
        ip = k;
    PulseWindow w;
    w.t_peak = t[ip];
    w.v_peak = v[ip];
    if (!(std::abs(v[ip]) > 0))
      throw InputError("The history is zero everywhere: no pulse.");
    const double quiet = s.quiet_fraction * std::abs(v[ip]);

    // Backwards: the first quiet stretch of quiet_duration before the peak.
    w.t_start     = t.front();
    w.taper_start = false;
    {
      std::size_t run_end = ip; // index of the quiet sample nearest the pulse
      bool        in_run  = false;
      for (std::size_t k = ip + 1; k-- > 0;)
        {
          if (std::abs(v[k]) < quiet)
            {
              if (!in_run)
                run_end = k, in_run = true;
              if (t[run_end] - t[k] >= s.quiet_duration)
                {
                  w.t_start     = t[run_end] - s.taper;
                  w.taper_start = s.taper > 0;
                  break;
                }
            }
          else
            in_run = false;
        }
    }
    // Forwards: the first quiet stretch after the peak.
    w.t_end     = t.back();
    w.taper_end = s.taper > 0;
    w.truncated = true;
    {
      std::size_t run_start = ip;
      bool        in_run    = false;
      for (std::size_t k = ip; k < n; ++k)
        {
          if (std::abs(v[k]) < quiet)
            {
              if (!in_run)
                run_start = k, in_run = true;
              if (t[k] - t[run_start] >= s.quiet_duration)
                {
                  w.t_end     = t[run_start] + s.taper;
                  w.truncated = false;
                  break;
                }
            }
          else
            in_run = false;
        }
      // A quiet stretch reaching the end of the record, shorter than
      // quiet_duration but at least the taper, still ends the pulse.
      if (w.truncated && in_run && t.back() - t[run_start] >= s.taper)
        {
          w.t_end     = t[run_start] + s.taper;
          w.truncated = false;
        }
    }
    if (w.truncated && !s.taper_truncated_end)
      w.taper_end = false;
    w.t_end = std::min(w.t_end, t.back());
    return w;
  }

  namespace
  {
    /// Catmull-Rom (cubic Hermite with finite-difference slopes) value of
    /// samples (t, v) at time x, t[0] <= x <= t[n-1].
    double
    hermite(const std::vector<double> &t, const std::vector<double> &v, double x)
    {
      const std::size_t n = t.size();
      std::size_t       k = std::upper_bound(t.begin(), t.end(), x) - t.begin();
      k                   = std::min(std::max<std::size_t>(k, 1), n - 1) - 1; // segment [k, k+1]
      const double h      = t[k + 1] - t[k];
      auto slope = [&](std::size_t i) {
        if (i == 0)
          return (v[1] - v[0]) / (t[1] - t[0]);
        if (i == n - 1)
          return (v[n - 1] - v[n - 2]) / (t[n - 1] - t[n - 2]);
        return (v[i + 1] - v[i - 1]) / (t[i + 1] - t[i - 1]);
      };
      const double u = (x - t[k]) / h, u2 = u * u, u3 = u2 * u;
      return (2 * u3 - 3 * u2 + 1) * v[k] + (u3 - 2 * u2 + u) * h * slope(k) +
             (-2 * u3 + 3 * u2) * v[k + 1] + (u3 - u2) * h * slope(k + 1);
    }

    double
    taper_weight(const PulseWindow &w, double taper, double x)
    {
      double f = 1;
      if (w.taper_start && taper > 0 && x < w.t_start + taper)
        f *= std::pow(std::sin(0.5 * M_PI * std::max(0.0, x - w.t_start) / taper), 2);
      if (w.taper_end && taper > 0 && x > w.t_end - taper)
        f *= std::pow(std::sin(0.5 * M_PI * std::max(0.0, w.t_end - x) / taper), 2);
      return f;
    }
  } // namespace

  FloorTableRows
  make_floor_table(const std::vector<double> &t,
                   const std::vector<double> &v,
                   const PulseWindow &        w,
                   const PulseWindowSettings &s,
                   double                     interval,
                   double                     delay)
  {
    if (!(interval > 0) || !(delay > 0))
      throw InputError("Floor table: the interval and the delay must be positive.");
    if (!(w.t_end > w.t_start))
      throw InputError("Floor table: empty window.");
    const std::size_t steps =
      std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil((w.t_end - w.t_start) / interval)));
    const double   h = (w.t_end - w.t_start) / steps;
    FloorTableRows r;
    r.time.push_back(0);
    r.displacement.push_back(0);
    r.velocity.push_back(0);
    double prev_v = 0, disp = 0;
    for (std::size_t k = 0; k <= steps; ++k)
      {
        const double x  = w.t_start + k * h;
        const double vv = hermite(t, v, std::min(x, t.back())) * taper_weight(w, s.taper, x);
        if (k > 0)
          disp += 0.5 * h * (prev_v + vv);
        r.time.push_back(delay + k * h);
        r.displacement.push_back(disp);
        r.velocity.push_back(vv);
        prev_v = vv;
      }
    // The first row holds the floor at rest until the window starts; if the
    // window starts at the record's first sample, v there is the body's
    // state at the impact (at rest).
    const std::size_t m = r.time.size();
    r.acceleration.assign(m, 0.0);
    for (std::size_t k = 1; k + 1 < m; ++k)
      r.acceleration[k] =
        (r.velocity[k + 1] - r.velocity[k - 1]) / (r.time[k + 1] - r.time[k - 1]);
    r.acceleration[m - 1] = (r.velocity[m - 1] - r.velocity[m - 2]) / (r.time[m - 1] - r.time[m - 2]);
    return r;
  }

  double
  FloorTableRows::peak_outward_acceleration() const
  {
    double m = 0;
    for (double a : acceleration)
      m = std::max(m, a);
    return m;
  }
  double
  FloorTableRows::peak_inward_acceleration() const
  {
    double m = 0;
    for (double a : acceleration)
      m = std::max(m, -a);
    return m;
  }
  double
  FloorTableRows::peak_velocity() const
  {
    double m = 0;
    for (double x : velocity)
      m = std::max(m, x);
    return m;
  }
  double
  FloorTableRows::lowest_displacement() const
  {
    double m = 0;
    for (double x : displacement)
      m = std::min(m, x);
    return m;
  }
  double
  FloorTableRows::final_displacement() const
  {
    return displacement.empty() ? 0 : displacement.back();
  }

  std::string
  FloorTableRows::csv() const
  {
    CsvWriter c({"time_s", "displacement_m", "velocity_m_s"});
    for (std::size_t k = 0; k < time.size(); ++k)
      c.row({time[k], displacement[k], velocity[k]});
    return c.str();
  }
} // namespace cocoa::coupling
