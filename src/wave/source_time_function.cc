#include "wave/source_time_function.h"

#include "common/constants.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace cocoa::wave
{
  using constants::pi;

  HalfSinePulse::HalfSinePulse(double duration)
    : T(duration)
  {}
  double
  HalfSinePulse::rate(double t) const
  {
    return (t <= 0 || t >= T) ? 0.0 : pi / (2 * T) * std::sin(pi * t / T);
  }
  double
  HalfSinePulse::cumulative(double t) const
  {
    if (t <= 0)
      return 0;
    if (t >= T)
      return 1;
    return 0.5 * (1 - std::cos(pi * t / T));
  }

  GaussianPulse::GaussianPulse(double duration)
    : D(duration)
    , sigma(duration / 6)
    , norm(std::erf(3 / std::sqrt(2.0)))
  {}
  double
  GaussianPulse::rate(double t) const
  {
    if (t <= 0 || t >= D)
      return 0;
    const double x = (t - D / 2) / sigma;
    return std::exp(-0.5 * x * x) / (sigma * std::sqrt(2 * pi)) / norm;
  }
  double
  GaussianPulse::cumulative(double t) const
  {
    if (t <= 0)
      return 0;
    if (t >= D)
      return 1;
    const double x = (t - D / 2) / (sigma * std::sqrt(2.0));
    return 0.5 * (1 + std::erf(x) / norm);
  }

  void
  PiecewiseLinearPulse::set_table(std::vector<double> t, std::vector<double> f)
  {
    if (t.size() < 2 || t.size() != f.size())
      throw std::invalid_argument("PiecewiseLinearPulse: need two or more nodes");
    t_table = std::move(t);
    s_table = std::move(f);
    // Cumulative integral by the trapezoidal rule (exact for the
    // interpolant), normalised to 1.
    S_table.assign(t_table.size(), 0.0);
    for (std::size_t i = 1; i < t_table.size(); ++i)
      {
        if (!(t_table[i] > t_table[i - 1]))
          throw std::invalid_argument("PiecewiseLinearPulse: times must increase");
        S_table[i] = S_table[i - 1] + 0.5 * (s_table[i] + s_table[i - 1]) *
                                        (t_table[i] - t_table[i - 1]);
      }
    integral = S_table.back();
    if (!(integral > 0))
      throw std::invalid_argument("PiecewiseLinearPulse: the impulse must be positive");
    for (std::size_t i = 0; i < t_table.size(); ++i)
      {
        S_table[i] /= integral;
        s_table[i] /= integral;
      }
    S_table.back() = 1.0;
  }

  double
  PiecewiseLinearPulse::rate(double t) const
  {
    if (t <= t_table.front() || t >= t_table.back())
      return 0;
    const auto   it = std::upper_bound(t_table.begin(), t_table.end(), t);
    const size_t i  = std::distance(t_table.begin(), it);
    const double a  = (t - t_table[i - 1]) / (t_table[i] - t_table[i - 1]);
    return (1 - a) * s_table[i - 1] + a * s_table[i];
  }

  double
  PiecewiseLinearPulse::cumulative(double t) const
  {
    if (t <= t_table.front())
      return 0;
    if (t >= t_table.back())
      return 1;
    const auto   it = std::upper_bound(t_table.begin(), t_table.end(), t);
    const size_t i  = std::distance(t_table.begin(), it);
    const double dt = t - t_table[i - 1];
    const double h  = t_table[i] - t_table[i - 1];
    // Exact integral of the linear interpolant of s.
    const double s0 = s_table[i - 1], s1 = s_table[i];
    return S_table[i - 1] + dt * (s0 + 0.5 * (s1 - s0) * dt / h);
  }

  TabulatedPulse::TabulatedPulse(const std::vector<double> &times,
                                 const std::vector<double> &forces)
  {
    set_table(times, forces);
  }

  HertzPulse::HertzPulse(double m, double v, double r, double E_star)
  {
    if (!(m > 0 && v > 0 && r > 0 && E_star > 0))
      throw std::invalid_argument("HertzPulse: mass, speed, radius and modulus must be positive");
    const double k = 4.0 / 3.0 * E_star * std::sqrt(r);
    delta_max      = std::pow(5 * m * v * v / (4 * k), 0.4);
    tc_analytic    = 2.9432 * delta_max / v;
    // RK4 on (delta, delta') with a fixed step, then the end of contact by
    // linear interpolation of delta's sign change.
    const unsigned      n = 20000;
    const double        h = 1.2 * tc_analytic / n;
    auto                f = [&](double d) { return d > 0 ? -k / m * std::pow(d, 1.5) : 0.0; };
    double              d = 0, w = v, t = 0;
    std::vector<double> times{0}, forces{0};
    for (unsigned i = 0; i < n; ++i)
      {
        const double k1d = w, k1w = f(d);
        const double k2d = w + 0.5 * h * k1w, k2w = f(d + 0.5 * h * k1d);
        const double k3d = w + 0.5 * h * k2w, k3w = f(d + 0.5 * h * k2d);
        const double k4d = w + h * k3w, k4w = f(d + h * k3d);
        const double dn  = d + h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
        const double wn  = w + h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
        if (dn <= 0)
          {
            t += h * d / (d - dn);
            times.push_back(t);
            forces.push_back(0);
            break;
          }
        d = dn;
        w = wn;
        t += h;
        times.push_back(t);
        forces.push_back(k * std::pow(d, 1.5));
      }
    const double largest = *std::max_element(forces.begin(), forces.end());
    set_table(std::move(times), std::move(forces));
    peak = largest / table_integral();
  }

  std::unique_ptr<SourceTimeFunction>
  make_source_time_function(const std::string &name,
                            double             duration,
                            double             m,
                            double             v,
                            double             r,
                            double             E_star)
  {
    if (name == "half-sine")
      return std::make_unique<HalfSinePulse>(duration);
    if (name == "gaussian")
      return std::make_unique<GaussianPulse>(duration);
    if (name == "hertz")
      return std::make_unique<HertzPulse>(m, v, r, E_star);
    throw std::invalid_argument("unknown source time function '" + name + "'");
  }

  std::unique_ptr<SourceTimeFunction>
  make_source_time_function(const SourceSettings &src, double plane_modulus)
  {
    if (src.time_function == "table")
      return std::make_unique<TabulatedPulse>(src.force_table.times, src.force_table.forces);
    return make_source_time_function(src.time_function, src.duration, src.projectile_mass,
                                     src.projectile_speed, src.projectile_radius,
                                     plane_modulus);
  }
} // namespace cocoa::wave
