// The floor pulse of PHYSICS.md section 4:
//   h(t) = A sin^2(pi (t - t0) / (2 P)) for t0 <= t <= t0 + P, then A,
// optionally returning to rest, h = A cos^2(pi (t - t0 - P) / (2 P)), over a
// further P.
#pragma once

#include "dem/floor_motion.h"

namespace cocoa::dem
{
  class Sin2Pulse : public FloorMotion
  {
  public:
    /// @p amplitude A [m], @p half_duration P [s], @p delay t0 [s].
    Sin2Pulse(double amplitude, double half_duration, double delay,
              bool return_to_rest);

    double
    displacement(double t) const override;
    double
    velocity(double t) const override;
    /// h''(t) [m/s^2] (for tests and the lift-off prediction).
    double
    acceleration(double t) const;
    double
    peak_speed() const override;
    double
    end_time() const override;
    double
    fastest_rise_after(double t) const override;
    std::string
    describe() const override;

  private:
    double amplitude, half_duration, delay;
    bool   return_to_rest;
  };
} // namespace cocoa::dem
