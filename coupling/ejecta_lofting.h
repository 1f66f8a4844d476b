// The ejecta stage's first half (doc/pipeline.md, "dem -> surface"): each
// floor bin's lofted mass from its DEM boxes (the members of its ensemble),
// the regolith layer and cohesion; the tables lofting.csv,
// lofting_members.csv and speed_distribution.csv, and the whole-body sums
// of ejecta_summary.json.
#pragma once

#include "common/csv.h"
#include "common/system.h"
#include "coupling/dem_ensemble.h"
#include "coupling/ejecta_builder.h"
#include "coupling/ejecta_settings.h"
#include "coupling/floor_stage.h"

#include <memory>
#include <string>
#include <vector>

namespace cocoa::coupling
{
  /// Lofted mass per log-spaced launch-speed bin over the body
  /// (speed_distribution.csv).
  class SpeedHistogram
  {
  public:
    /// Add a bin's launches @p ens carrying @p lofted_mass [kg] in all,
    /// each in proportion to its weight (grain mass of density @p density
    /// times its launch scale).
    void
    add(const EnsembleLaunches &ens, double density, double lofted_mass);
    /// The table, its mass fractions of @p total [kg].
    CsvWriter
    table(double total) const;

  private:
    static constexpr int    n_bins = 60;
    static constexpr double lo = 1e-4, hi = 10; ///< [m/s]
    std::vector<double>     mass = std::vector<double>(n_bins, 0.0);
  };

  /// Sums over the bins [kg unless said].
  struct LoftingTotals
  {
    double      lofted = 0, shaken_regolith = 0, excavated = 0, held = 0;
    double      above = 0, above_system = 0; ///< lofted faster than the escape speeds
    double      hemisphere     = 0;          ///< lofted over the impacted hemisphere
    double      s_c_hemisphere = 0;          ///< its mass-weighted smallest lofted radius [kg m]
    double      max_unrecorded = 0;          ///< largest unrecorded rising fraction of a bin [-]
    std::size_t n_run          = 0;          ///< bins whose DEM boxes ran
    /// Each member's whole-body numbers (exact per member: no dispersion
    /// needed): lofted mass, over the impacted hemisphere, above escape.
    std::vector<double> member_lofted, member_hemisphere, member_above, member_above_system;
  };

  /// The lofting of every bin: the input of build_ejecta and what the stage
  /// writes about it.
  struct Lofting
  {
    Lofting(std::size_t n_bins, std::size_t n_members);
    std::vector<std::unique_ptr<EnsembleLaunches>> launches; ///< per bin (null: no DEM)
    std::vector<BinEjecta> bins;    ///< build_ejecta's input (pointing into launches)
    CsvWriter              table;   ///< lofting.csv
    CsvWriter              members; ///< lofting_members.csv
    SpeedHistogram         speeds;
    LoftingTotals          totals;
  };

  /// Add floor bin @p fb, the @p index-th, to @p l: its regolith outside the
  /// crater, and if it ran the DEM, the combined launches of its members'
  /// boxes in the DEM directory, the mass they loft that cohesion lets go,
  /// and a line of the log on std::cout. InputError if the boxes' grain
  /// density is not the regolith's.
  void
  loft_bin(const FloorBin &fb, std::size_t index, const EjectaStageSettings &s, const System &sys,
           Lofting &l);
} // namespace cocoa::coupling
