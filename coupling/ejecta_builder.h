// dem -> surface -> dispersion: each bin's lofted mass (the DEM's lofted
// fraction of the bed times the regolith mass over the bin's band) spread
// over macro-particles with launch points on the band, the DEM's launch
// velocities turned into the local frame, and grain sizes drawn from the
// regolith's size distribution (doc/pipeline.md, "dem -> surface").
#pragma once

#include "common/system.h"
#include "coupling/dem_launches.h"
#include "dispersion/size_law.h"

#include <cstdint>
#include <vector>

namespace cocoa::coupling
{
  /// The regolith layer of PHYSICS.md section 4.
  struct RegolithLayer
  {
    double thickness = 0.1;  ///< [m]
    double density   = 3000; ///< grain density [kg/m^3]
    double porosity  = 0.5;  ///< [-]
    /// Regolith mass per area of surface [kg/m^2].
    double
    mass_per_area() const
    {
      return thickness * density * (1 - porosity);
    }
  };

  struct EjectaSettings
  {
    std::size_t n_particles = 4000; ///< target total of macro-particles
    std::size_t min_per_bin = 20;   ///< at least this many in a bin that lofts
    /// The regolith's size law (dN/ds) and radii.
    dispersion::SizeLaw law              = dispersion::SizeLaw::power_law(1e-6, 1e-2, -3.5);
    std::uint64_t       seed             = 20220926;
    bool                surface_rotation = true; ///< add the surface's rotational velocity
  };

  /// One bin's input: its band, its lofted mass and the DEM's launches.
  struct BinEjecta
  {
    double             lo_deg = 0, hi_deg = 0;
    double             lofted_mass = 0; ///< [kg]
    double             time_offset = 0; ///< wave time of the DEM's t = 0 [s]
    double             density     = 0; ///< DEM grain density (for the launches' masses)
    const DemLaunches *launches    = nullptr;
    /// Smallest lofted radius (cohesion holds the smaller grains) [m]: the
    /// bin's sizes follow the law on [max(law.s_min, min_radius), law.s_max];
    /// lofted_mass is already the mass of those sizes.
    double min_radius = 0;
    /// Per launch: a factor on its grain mass in the weights below (an
    /// ensemble's members weighted 1/N, coupling/dem_ensemble.h); null or
    /// empty: 1.
    const std::vector<double> *launch_scale = nullptr;
  };

  /// Macro-particles in the ejecta.h5 layout (doc/exchange.md).
  struct Ejecta
  {
    std::vector<double> mass, radius, launch_time;
    std::vector<Vector> position, velocity;
    std::vector<double> bin;        ///< index of the bin each came from (-1: crater ejecta)
    std::vector<double> population; ///< 0 lofted dust, 1 crater ejecta

    std::size_t
    size() const
    {
      return mass.size();
    }
  };

  /// Macro-particles of bin b: n_b = max(min_per_bin, round(N M_b / sum M))
  /// (0 if the bin lofted nothing). Particle i of the bin takes the DEM launch
  /// perm[i mod n_launched] (a seeded permutation), a radius s_i stratified
  /// in log s over [max(s_min, min_radius), s_max], a launch point uniform in area
  /// over the band at a random azimuth, the launch velocity with the box's z
  /// along the outward normal and its x, y turned by a random angle about it
  /// (plus omega x r if surface_rotation), and the mass
  ///   M_b w_i / sum_b w,   w_i = m_j c_j s_i^4 dN/ds(s_i),
  /// so that the bin's mass is exactly M_b, split over launches as the DEM's
  /// launched mass and over sizes as the size law (mass per log s ~
  /// s^4 dN/ds; c_j the launch_scale, 1 if none). The random numbers of particle i of bin b depend only on
  /// (seed, b, i).
  Ejecta
  build_ejecta(const std::vector<BinEjecta> &bins, const System &system, const EjectaSettings &s);
} // namespace cocoa::coupling
