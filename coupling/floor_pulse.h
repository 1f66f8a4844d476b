// The floor motion that the wave stage's surface history gives one theta
// bin: a representative radial velocity (the pointwise median over the
// bin's near-surface receivers), its main pulse, and the DEM's floor table
// (doc/pipeline.md, "wave -> dem"). Pure functions, unit-tested alone.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace cocoa::coupling
{
  /// Pointwise median of several histories sampled at the same times:
  /// @p histories[r][k] is history r at sample k; the median of an even
  /// number of values is the mean of the two middle ones.
  std::vector<double>
  pointwise_median(const std::vector<std::vector<double>> &histories);

  /// How the main pulse of a history is delimited.
  struct PulseWindowSettings
  {
    /// |v| below this fraction of the peak |v| counts as quiet [-].
    double quiet_fraction = 0.1;
    /// A quiet stretch at least this long ends the pulse [s].
    double quiet_duration = 0.1;
    /// Length of the sin^2 taper at each end of the window, inside the
    /// quiet stretches [s] (at most quiet_duration).
    double taper = 0.05;
    /// A pulse cut by the end of the record: false (the default) ends the
    /// window at the record's last sample without a taper, so that the
    /// table ends at the floor's last velocity, which the DEM holds (no
    /// deceleration is imposed that the wave did not compute); true tapers
    /// it to rest inside the pulse, which decelerates the floor by about
    /// v_end pi / (2 taper) and launches grains the record does not.
    bool taper_truncated_end = false;
  };

  /// The main pulse of a history v(t).
  struct PulseWindow
  {
    double t_peak  = 0;                          ///< time of the largest |v| [s]
    double v_peak  = 0;                          ///< v there (signed) [m/s]
    double t_start = 0, t_end = 0;               ///< the window, tapers included [s]
    bool   taper_start = true, taper_end = true; ///< whether each end is tapered
    /// The record ends before the pulse is over (the last quiet_duration
    /// of the record is not quiet): the window ends at the record's end,
    /// tapered inside the pulse only if taper_truncated_end.
    bool truncated = false;
  };

  /// The main pulse: the stretch around the largest |v| bounded on each side
  /// by the nearest quiet stretch (|v| < quiet_fraction |v|_max for at least
  /// quiet_duration), widened by the taper into the quiet stretches. Before
  /// the first sample the body is at rest (the record starts at the impact),
  /// so a window reaching the first sample starts there without a taper.
  /// Throws InputError if @p t is not strictly increasing or has fewer than 3
  /// samples, or if v is zero everywhere.
  PulseWindow
  find_main_pulse(const std::vector<double> &t, const std::vector<double> &v,
                  const PulseWindowSettings &settings);

  /// A floor-motion table (doc/exchange.md, coupling -> dem): vertical
  /// displacement and velocity from rest.
  struct FloorTableRows
  {
    std::vector<double> time, displacement, velocity;
    /// dv/dt at the rows (central differences; diagnostics only).
    std::vector<double> acceleration;

    double
    peak_outward_acceleration() const;
    double
    peak_inward_acceleration() const; ///< as a positive number
    double
    peak_velocity() const; ///< largest outward velocity
    double
    lowest_displacement() const; ///< most negative displacement (<= 0)
    double
    final_displacement() const;
    /// CSV text with header time_s,displacement_m,velocity_m_s.
    std::string
    csv() const;
  };

  /// The floor table of a window of v(t): v interpolated by cubic Hermite
  /// (Catmull-Rom) segments every @p interval on [t_start, t_end], multiplied
  /// by the sin^2 tapers, integrated by the trapezoidal rule for the
  /// displacement (so that the table's displacement and velocity agree), and
  /// shifted so that the window starts at @p delay; a first row at t = 0
  /// holds the floor at rest. A window without an end taper (a truncated
  /// pulse, PulseWindowSettings::taper_truncated_end false) ends at the
  /// floor's last velocity, which the DEM's table reader holds after the
  /// last row (dem::FloorTable).
  FloorTableRows
  make_floor_table(const std::vector<double> &t, const std::vector<double> &v,
                   const PulseWindow &window, const PulseWindowSettings &settings, double interval,
                   double delay);
} // namespace cocoa::coupling
