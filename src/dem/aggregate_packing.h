// A self-gravitating rubble pile made from a seed (issue 8):
//  1. radii drawn from the distribution until the grains would fill a
//     sphere of radius R + 2 r_max at the expected packing fraction;
//  2. a loose cloud: random sequential placement, largest grains first, in
//     the sphere of the cloud packing fraction;
//  3. collapse under the self-gravity (tree) with softened contacts (the
//     central pressure would overlap a grain by `Overlap under gravity`
//     r_min) and a global drag, for at least one free-fall time of the
//     cloud and until quiet;
//  4. carving: the grains that do not lie wholly inside the sphere of radius
//     R about the centre of mass are removed (refused if the collapsed body
//     is smaller than R); the grain density is set to M / (volume of the
//     grains left), so the mass is exactly M;
//  5. the stiffness is raised by `Stiffening factor` per stage up to the real
//     law, each stage relaxed (with the `Relaxation drag`) for at least two
//     crossing times (R / r_mean collision durations each) and until the
//     `Quiet threshold`; the last stage, with the real law and the run's
//     impact-phase step (the grains' own step when k_n comes from the
//     target P speed: then nothing depends on the projectile), until the `Final threshold` or for at most the
//     `Final relaxation time` (the slow rocking of surface grains under the
//     weak gravity, periods of hundreds of seconds, cannot be followed at the
//     real law's step; stated approximation); the rigid-body motion (centre-of-mass velocity and
//     rigid rotation) is removed after every chunk of steps of every phase;
//     then the velocities are zeroed and the centre of mass moved to the
//     origin.
// The packing is saved with the hash of the entries it depends on and reused
// when that matches (packing.h, same file format).
#pragma once

#include "dem/aggregate_config.h"
#include "dem/packing.h"

namespace cocoa::dem
{
  /// Make the aggregate (prints progress on @p verbose).
  Packing
  make_aggregate_packing(const AggregateConfig &c, bool verbose);

  /// Properties of an aggregate centred at the origin.
  struct AggregateProperties
  {
    std::size_t n = 0;
    double      mass = 0;            ///< [kg]
    double      outer_radius = 0;    ///< max |x - c| + r [m]
    double      gyration_radius = 0; ///< sqrt(5/3 sum m |x - c|^2 / M): R for a uniform sphere [m]
    double      packing_fraction = 0; ///< grain volume / (4/3 pi R^3)
    Vec3        centre;               ///< centre of mass [m]
  };

  AggregateProperties
  aggregate_properties(const Particles &p, double radius);
} // namespace cocoa::dem
