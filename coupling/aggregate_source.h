// The floor stage's other source (issue 17, item 6; `Coupling/Floor/Source =
// aggregate`): the folder of a cocoa-dem rubble-pile aggregate run
// (`DEM/Mode = aggregate`), whose surface_history.h5 has the wave stage's
// format (common/surface_receivers.h) and whose system.json states the body
// it was made for. Checked before any work: a missing folder or file,
// missing receiver datasets, a file another stage wrote, or a body that is
// not the pipeline's stop the run with a message naming the file and what
// to do.
#pragma once

#include <string>
#include <vector>

namespace cocoa::coupling
{
  /// The files of an aggregate run the floor stage reads.
  struct AggregateRun
  {
    std::string folder;
    std::string history; ///< folder/surface_history.h5
    std::string system;  ///< folder/system.json (the body and the projectile)

    explicit AggregateRun(const std::string &folder);
  };

  /// What the pipeline's body is; the aggregate must have been made for it.
  struct BodyToMatch
  {
    double radius_m = 0, mass_kg = 0, momentum_kg_m_s = 0;
  };

  /// The receivers' angles and depths (enough to make the bins).
  struct AggregateReceivers
  {
    std::vector<double> theta_deg, depth; ///< [nr] deg, m
    double              end_time_s = 0;   ///< the record's last sample
  };

  /// Check the aggregate run and read its receivers' theta and depth:
  /// InputError naming the folder or the file if the folder, its
  /// surface_history.h5 or its system.json is missing; if the history was not
  /// written by the DEM aggregate (root attribute `stage` = dem), lacks a
  /// dataset of the exchange format (time, receivers/theta_deg,
  /// receivers/depth, radial/velocity, radial/displacement) or has no
  /// receivers; or if system.json's Dimorphos radius, mass or delivered
  /// momentum differs from @p body by more than 1e-6 relative.
  AggregateReceivers
  check_aggregate_run(const AggregateRun &run, const BodyToMatch &body);
} // namespace cocoa::coupling
