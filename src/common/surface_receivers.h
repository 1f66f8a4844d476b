// The receiver files of doc/exchange.md (surface_history.h5,
// surface_summary.csv, cross_section.h5), written the same way by the wave
// stage and the DEM aggregate, and their checked readers: whatever reads a
// wave run reads a DEM run.
#pragma once

#include "common/csv.h"
#include "common/xdmf.h"

#include <string>
#include <vector>

namespace cocoa
{
  /// Receiver histories (row-major arrays; nt samples, nr receivers).
  struct SurfaceHistory
  {
    std::vector<double> time;        ///< [nt] s after the impact
    std::vector<double> position;    ///< [nr x 3] m, body frame
    std::vector<double> theta_deg;   ///< [nr] angle impact point - centre - receiver
    std::vector<double> azimuth_deg; ///< [nr] about the impact axis
    std::vector<double> depth;       ///< [nr] m below the surface
    std::vector<double> displacement, velocity, acceleration; ///< [nt x nr x 3]
    /// Projections on each receiver's outward radial direction [nt x nr].
    std::vector<double> radial_displacement, radial_velocity, radial_acceleration;

    std::size_t
    n_times() const
    {
      return time.size();
    }
    std::size_t
    n_receivers() const
    {
      return theta_deg.size();
    }
    /// Fill the radial projections from the unit outward directions
    /// @p rhat [nr x 3].
    void
    project_radial(const std::vector<double> &rhat);
  };

  /// Thresholds of the per-receiver metrics (PHYSICS.md section 3).
  struct ReceiverThresholds
  {
    double rise_low         = 1e-4; ///< |v_r| where the rise starts [m/s]
    double rise_high        = 1e-3; ///< |v_r| where it ends [m/s]
    double arrival_fraction = 0.05; ///< of the receiver's peak |v| [-]
  };

  /// The columns of surface_summary.csv, one entry per receiver.
  struct ReceiverSummary
  {
    std::vector<double> peak_vr, peak_ar, peak_ur, rise_time, arrival_time;
  };

  /// Peak outward radial velocity, acceleration and displacement, rise time
  /// of v_r and arrival time (first time |v| exceeds the fraction of its
  /// peak) of every receiver (common/receiver_metrics.h).
  ReceiverSummary
  summarize(const SurfaceHistory &h, const ReceiverThresholds &thresholds);

  /// surface_history.h5, atomically; @p stage ("wave", "dem") and a
  /// @p description become root attributes. Beside it surface_history.xmf
  /// (surface_history_xdmf) for ParaView.
  void
  write_surface_history(const std::string &   path,
                        const SurfaceHistory &h,
                        const std::string &   stage,
                        const std::string &   description);

  /// The XDMF description of the surface_history.h5 at @p path: the
  /// receivers as points, u, v, a and their radial parts per time step.
  XdmfPointSeries
  surface_history_xdmf(const std::string &path, const SurfaceHistory &h);

  /// surface_summary.csv: the contract columns
  /// theta_deg,depth_m,peak_vr_m_s,peak_ar_m_s2,peak_ur_m,rise_time_s, then
  /// azimuth_deg,arrival_time_s.
  void
  write_surface_summary(const std::string &    path,
                        const SurfaceHistory & h,
                        const ReceiverSummary &s);

  /// Read and check a surface_history.h5: every dataset present, shapes
  /// consistent, times increasing; InputError naming file and dataset.
  SurfaceHistory
  read_surface_history(const std::string &path);

  /// Read a surface_summary.csv and check that it has the contract columns
  /// and at least one row; InputError naming the file.
  CsvTable
  read_surface_summary(const std::string &path);

  /// Radial velocity on the plane through the centre containing the impact
  /// point (x axis) and the spin axis (y axis); NaN outside the body.
  struct CrossSection
  {
    std::vector<double> x, y, time;
    std::vector<double> radial_velocity; ///< [nt x ny x nx] m/s
  };

  /// cross_section.h5, atomically.
  void
  write_cross_section(const std::string & path,
                      const CrossSection &c,
                      const std::string & stage,
                      const std::string & description);

  /// Read and check a cross_section.h5.
  CrossSection
  read_cross_section(const std::string &path);
} // namespace cocoa
