// A floor motion read from a table: CSV with header
// time_s,displacement_m,velocity_m_s (doc/exchange.md, coupling -> dem).
// Linear interpolation between rows; zero before the first row; after the
// last row the floor keeps the last row's velocity (at rest if the table
// ends at rest, as a complete pulse's does; a pulse cut by the end of the
// wave record ends moving, and the floor then moves on uniformly: no
// deceleration is imposed that the record does not hold).
#pragma once

#include "dem/floor_motion.h"

#include <string>
#include <vector>

namespace cocoa::dem
{
  class FloorTable : public FloorMotion
  {
  public:
    /// Read and check @p path (InputError naming the file and the row on
    /// a missing column, fewer than 2 rows, non-increasing times or
    /// non-finite values).
    explicit FloorTable(const std::string &path);

    double
    displacement(double t) const override;
    double
    velocity(double t) const override;
    double
    peak_speed() const override;
    /// The last row's time: the floor no longer accelerates after it.
    double
    end_time() const override;
    double
    fastest_rise_after(double t) const override;
    std::string
    describe() const override;

  private:
    std::string         path;
    std::vector<double> time, disp, vel;
    double
    interpolate(const std::vector<double> &y, double t) const;
  };
} // namespace cocoa::dem
