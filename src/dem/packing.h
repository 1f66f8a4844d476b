// A relaxed packing of grains on the floor, made from a seed:
//  1. radii drawn from the distribution, grains placed on a loose lattice
//     (spacing 2.1 r_max, random offsets) over the footprint;
//  2. deposition under a larger gravity with softened moduli, extra contact
//     damping and a global drag, until the mean kinetic energy per grain is
//     below threshold x m g r;
//  3. relaxation with the real contact law and the run's gravity (and a
//     drag) until quiet again; then the velocities are set to zero.
// The packing (positions, radii, contact springs) is saved to packing.h5
// with the hash of the entries it depends on, and reused when that matches.
#pragma once

#include "dem/box_config.h"
#include "dem/particles.h"

#include <string>
#include <utility>
#include <vector>

namespace cocoa::dem
{
  struct Packing
  {
    Particles                  grains;
    std::vector<std::uint32_t> spring_ids; ///< pairs of grain ids
    std::vector<Vec3>          springs;    ///< their tangential springs [m]
    std::string                hash;
    double deposition_time = 0, relaxation_time = 0; ///< [s] simulated
    unsigned long steps = 0;
    double        density = 0; ///< grain density [kg/m^3]
    /// Further numbers written as root attributes (the aggregate's radius,
    /// packing fraction, ...).
    std::vector<std::pair<std::string, double>> info;
  };

  /// Make the packing (prints progress on @p verbose).
  Packing
  make_packing(const BoxConfig &c, bool verbose);

  void
  write_packing(const std::string &path, const Packing &p);

  /// The packing hash recorded in the packing file @p path ("" if none).
  std::string
  stored_packing_hash(const std::string &path);

  /// Read a packing; InputError if it is not one or its hash differs. The
  /// grains get the density @p density.
  Packing
  read_packing(const std::string &path, const std::string &expected_hash,
               double density);
} // namespace cocoa::dem
