// How the floor moves: vertical displacement h(t) and velocity h'(t) from
// rest. Two drivers: the sin^2 pulse of PHYSICS.md section 4 and a table of
// displacement and velocity versus time (what the coupling stage writes).
#pragma once

#include <limits>
#include <memory>
#include <string>

namespace cocoa::dem
{
  class FloorMotion
  {
  public:
    virtual ~FloorMotion() = default;
    /// h(t) [m]
    virtual double
    displacement(double t) const = 0;
    /// h'(t) [m/s]
    virtual double
    velocity(double t) const = 0;
    /// Largest |h'| over all times [m/s].
    virtual double
    peak_speed() const = 0;
    /// The time after which the floor no longer accelerates [s]: it rests,
    /// or keeps its last velocity where a table is held (infinite if its
    /// motion never ends).
    virtual double
    end_time() const
    {
      return std::numeric_limits<double>::infinity();
    }
    /// The fastest upward floor speed at any time from @p t on [m/s] (>= 0;
    /// what the bed can still be pushed to by the floor itself).
    virtual double
    fastest_rise_after(double t) const
    {
      (void)t;
      return peak_speed();
    }
    /// One line for the run log.
    virtual std::string
    describe() const = 0;
  };
} // namespace cocoa::dem
