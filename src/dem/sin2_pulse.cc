#include "dem/sin2_pulse.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cocoa::dem
{
  Sin2Pulse::Sin2Pulse(double amplitude, double half_duration, double delay,
                       bool return_to_rest)
    : amplitude(amplitude)
    , half_duration(half_duration)
    , delay(delay)
    , return_to_rest(return_to_rest)
  {}

  double
  Sin2Pulse::displacement(double t) const
  {
    const double s = t - delay;
    if (s <= 0)
      return 0;
    if (s <= half_duration)
      {
        const double q = std::sin(M_PI * s / (2 * half_duration));
        return amplitude * q * q;
      }
    if (!return_to_rest)
      return amplitude;
    if (s <= 2 * half_duration)
      {
        const double q = std::cos(M_PI * (s - half_duration) / (2 * half_duration));
        return amplitude * q * q;
      }
    return 0;
  }

  double
  Sin2Pulse::velocity(double t) const
  {
    const double s = t - delay;
    const double c = amplitude * M_PI / (2 * half_duration);
    if (s <= 0)
      return 0;
    if (s <= half_duration)
      return c * std::sin(M_PI * s / half_duration);
    if (return_to_rest && s <= 2 * half_duration)
      return -c * std::sin(M_PI * (s - half_duration) / half_duration);
    return 0;
  }

  double
  Sin2Pulse::acceleration(double t) const
  {
    const double s = t - delay;
    const double c = amplitude * M_PI * M_PI / (2 * half_duration * half_duration);
    if (s <= 0)
      return 0;
    if (s <= half_duration)
      return c * std::cos(M_PI * s / half_duration);
    if (return_to_rest && s <= 2 * half_duration)
      return -c * std::cos(M_PI * (s - half_duration) / half_duration);
    return 0;
  }

  double
  Sin2Pulse::peak_speed() const
  {
    return amplitude * M_PI / (2 * half_duration);
  }

  double
  Sin2Pulse::end_time() const
  {
    return delay + (return_to_rest ? 2 : 1) * half_duration;
  }

  double
  Sin2Pulse::fastest_rise_after(double t) const
  {
    // The rise peaks at t0 + P/2 and falls to zero at t0 + P; the return to
    // rest moves down.
    const double s = t - delay;
    if (s <= 0.5 * half_duration)
      return peak_speed();
    return std::max(0.0, velocity(t));
  }

  std::string
  Sin2Pulse::describe() const
  {
    std::ostringstream os;
    os << "sin^2 pulse: amplitude " << amplitude << " m, half-duration P "
       << half_duration << " s, delay " << delay << " s, peak speed "
       << peak_speed() << " m/s, peak deceleration "
       << amplitude * M_PI * M_PI / (2 * half_duration * half_duration)
       << " m/s^2" << (return_to_rest ? ", returns to rest" : ", then holds");
    return os.str();
  }
} // namespace cocoa::dem
