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

  namespace
  {
    /// The checks of find_main_pulse on its arguments (InputError).
    void
    check_history(const std::vector<double> &t, const std::vector<double> &v,
                  const PulseWindowSettings &s)
    {
      const std::size_t n = t.size();
      if (n < 3 || v.size() != n)
        throw InputError("A history needs at least 3 samples (and as many values as times).");
      for (std::size_t k = 1; k < n; ++k)
        if (!(t[k] > t[k - 1]))
          throw InputError("History times must increase strictly (sample " + std::to_string(k) +
                           ").");
      if (!(s.quiet_fraction > 0 && s.quiet_fraction < 1) || !(s.quiet_duration > 0) ||
          !(s.taper >= 0 && s.taper <= s.quiet_duration))
        throw InputError("Pulse window: need 0 < quiet fraction < 1, quiet duration > 0 "
                         "and 0 <= taper <= quiet duration.");
    }

    /// Index of the largest |v| (the first of equal ones).
    std::size_t
    peak_index(const std::vector<double> &v)
    {
      std::size_t ip = 0;
      for (std::size_t k = 1; k < v.size(); ++k)
        if (std::abs(v[k]) > std::abs(v[ip]))
          ip = k;
      return ip;
    }

    /// A stretch of quiet samples (|v| below the quiet level) next to the
    /// peak.
    struct QuietStretch
    {
      bool        found = false; ///< one at least quiet_duration long
      bool        open  = false; ///< (not found) a shorter one reaches the record's end
      std::size_t near  = 0;     ///< its sample nearest the peak
    };

    /// Walking from the peak @p ip backwards (@p forward false) or
    /// forwards: the first quiet stretch (|v| < @p quiet) lasting at least
    /// @p duration.
    QuietStretch
    first_quiet_stretch(const std::vector<double> &t, const std::vector<double> &v, std::size_t ip,
                        double quiet, double duration, bool forward)
    {
      QuietStretch         q;
      const std::ptrdiff_t n = std::ptrdiff_t(t.size()), step = forward ? 1 : -1;
      q.near = ip;
      for (std::ptrdiff_t i = std::ptrdiff_t(ip); i >= 0 && i < n; i += step)
        {
          const std::size_t k = std::size_t(i);
          if (!(std::abs(v[k]) < quiet))
            {
              q.open = false;
              continue;
            }
          if (!q.open)
            q.near = k, q.open = true;
          if ((forward ? t[k] - t[q.near] : t[q.near] - t[k]) >= duration)
            {
              q.found = true, q.open = false;
              return q;
            }
        }
      return q;
    }
  } // namespace

  PulseWindow
  find_main_pulse(const std::vector<double> &t, const std::vector<double> &v,
                  const PulseWindowSettings &s)
  {
    check_history(t, v, s);
    const std::size_t ip = peak_index(v);
    PulseWindow       w;
    w.t_peak = t[ip];
    w.v_peak = v[ip];
    if (!(std::abs(v[ip]) > 0))
      throw InputError("The history is zero everywhere: no pulse.");
    const double quiet = s.quiet_fraction * std::abs(v[ip]);
    // Backwards: the first quiet stretch before the peak; without one the
    // window starts at the record's first sample, untapered.
    const QuietStretch before = first_quiet_stretch(t, v, ip, quiet, s.quiet_duration, false);
    w.t_start                 = before.found ? t[before.near] - s.taper : t.front();
    w.taper_start             = before.found && s.taper > 0;
    // Forwards: the first quiet stretch after the peak. One reaching the
    // end of the record, shorter than quiet_duration but at least the
    // taper, still ends the pulse.
    const QuietStretch after = first_quiet_stretch(t, v, ip, quiet, s.quiet_duration, true);
    w.truncated = !(after.found || (after.open && t.back() - t[after.near] >= s.taper));
    w.t_end     = w.truncated ? t.back() : t[after.near] + s.taper;
    w.taper_end = s.taper > 0;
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
      auto         slope  = [&](std::size_t i) {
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
  make_floor_table(const std::vector<double> &t, const std::vector<double> &v, const PulseWindow &w,
                   const PulseWindowSettings &s, double interval, double delay)
  {
    if (!(interval > 0) || !(delay > 0))
      throw InputError("Floor table: the interval and the delay must be positive.");
    if (!(w.t_end > w.t_start))
      throw InputError("Floor table: empty window.");
    const std::size_t steps = std::max<std::size_t>(
      2, static_cast<std::size_t>(std::ceil((w.t_end - w.t_start) / interval)));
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
      r.acceleration[k] = (r.velocity[k + 1] - r.velocity[k - 1]) / (r.time[k + 1] - r.time[k - 1]);
    r.acceleration[m - 1] =
      (r.velocity[m - 1] - r.velocity[m - 2]) / (r.time[m - 1] - r.time[m - 2]);
    return r;
  }

  namespace
  {
    /// The largest of 0 and f(x) over the values x.
    template <class F>
    double
    largest(const std::vector<double> &values, F f)
    {
      double m = 0;
      for (double x : values)
        m = std::max(m, f(x));
      return m;
    }
  } // namespace

  double
  FloorTableRows::peak_outward_acceleration() const
  {
    return largest(acceleration, [](double a) { return a; });
  }
  double
  FloorTableRows::peak_inward_acceleration() const
  {
    return largest(acceleration, [](double a) { return -a; });
  }
  double
  FloorTableRows::peak_velocity() const
  {
    return largest(velocity, [](double x) { return x; });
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
