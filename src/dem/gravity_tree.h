// Self-gravity of the grains by a Barnes-Hut octree (Barnes & Hut 1986)
// with monopole and quadrupole moments, walked once per leaf (Barnes 1990).
//
// Build: the particles are sorted by their Morton key in the bounding cube
// (ties by grain number), so the tree depends on positions and grain
// numbers only, not on the order of the arrays. Nodes split into eight
// children until they hold at most `leaf_size` particles.
//
// Opening criterion: a node of side s whose centre of mass lies a distance
// delta from its geometric centre is used as a multipole for every particle
// of a leaf when the distance d from the leaf's bounding box to the node's
// centre of mass satisfies d > s / theta + delta (the Barnes-Hut criterion
// with the correction of Salmon & Warren 1994 for off-centre mass, applied
// to the nearest point of the leaf, so it holds for each of its particles).
// Otherwise the node is opened; leaves that are opened interact particle by
// particle. theta = 0 gives direct summation.
//
// Each particle's acceleration is summed in the order of its leaf's
// interaction list, which does not depend on the number of threads: results
// are bit-identical for any thread count.
#pragma once

#include "dem/vec3.h"

#include <cstdint>
#include <vector>

namespace cocoa::dem
{
  class GravityTree
  {
  public:
    /// @p G [m^3 kg^-1 s^-2], @p theta opening angle in [0, 1],
    /// @p leaf_size particles per leaf.
    GravityTree(double G, double theta, unsigned int leaf_size = 16);

    /// Accelerations @p acc [m/s^2] (and, if @p potential is not null, the
    /// potential per unit mass [J/kg]) of particles at @p x with masses
    /// @p mass and stable numbers @p id. Threads: the current OpenMP team.
    void
    evaluate(const std::vector<PositionRadius> &x, const std::vector<double> &mass,
             const std::vector<std::uint32_t> &id, std::vector<Vec3> &acc,
             std::vector<double> *potential = nullptr);

    /// Multipole and particle interactions per particle of the last call.
    double
    interactions_per_particle() const
    {
      return interactions;
    }

  private:
    struct Node
    {
      double        cx, cy, cz;   ///< centre of mass [m]
      double        mass;         ///< [kg]
      double        q[6];         ///< traceless quadrupole xx yy zz xy xz yz [kg m^2]
      double        side;         ///< cube side [m]
      double        open_r2;      ///< squared opening distance (s/theta + delta)^2
      double        lo[3], hi[3]; ///< bounding box of the particles [m]
      std::uint32_t begin, end;   ///< sorted particles [begin, end)
      std::uint32_t first_child;  ///< index of the first child (0: leaf)
      std::uint8_t  n_children;
    };

    double                     G, theta;
    unsigned int               leaf_size;
    std::vector<Node>          nodes;
    std::vector<std::uint32_t> order;          ///< sorted position -> particle
    std::vector<double>        sx, sy, sz, sm; ///< sorted positions and masses
    std::vector<std::uint32_t> leaves;
    double                     interactions = 0;

    /// A node still to refine: its level and cube corner [m].
    struct Todo
    {
      std::uint32_t node;
      int           level;
      double        c[3];
    };
    /// One particle's acceleration and potential per unit G.
    struct FieldSum
    {
      double ax = 0, ay = 0, az = 0, phi = 0;
    };

    // The steps of build and evaluate, always inlined (only called in
    // gravity_tree.cc): compiled into their callers, the floating-point
    // contractions (FMA) are the same as when they were written inline.
    void
    build(const std::vector<PositionRadius> &x, const std::vector<double> &mass,
          const std::vector<std::uint32_t> &id);
    /// The sorted arrays (order, sx, sy, sz, sm); returns the sorted keys.
    [[gnu::always_inline]] inline std::vector<std::uint64_t>
    sort_by_key(const std::vector<PositionRadius> &x, const std::vector<double> &mass,
                const std::vector<std::uint32_t> &id, const double lo[3], double side);
    /// The nodes and leaves, depth first from the root cube (@p lo, @p side).
    [[gnu::always_inline]] inline void
    refine(const std::vector<std::uint64_t> &keys, const double lo[3], double side);
    /// Appends the children of @p t (contiguous) to the nodes, their todos
    /// to @p kids; returns their number.
    [[gnu::always_inline]] inline std::uint8_t
    split(const Todo &t, const std::vector<std::uint64_t> &keys, Todo *kids);
    /// Moments, bounding box and opening distance of node @p d (particles
    /// [begin, end) set) of cube corner (c0, c1, c2) and side @p s.
    [[gnu::always_inline]] inline void
    fill(Node &d, double c0, double c1, double c2, double s) const;
    /// The multipole nodes (@p far) and the leaves met particle by particle
    /// (@p near) of the particles of @p leaf.
    [[gnu::always_inline]] inline void
    interaction_list(const Node &leaf, std::vector<std::uint32_t> &far,
                     std::vector<std::uint32_t> &near, std::vector<std::uint32_t> &stack) const;
    /// Adds the monopole and quadrupole field of @p d at (xi, yi, zi) to @p f.
    [[gnu::always_inline]] static inline void
    add_far(const Node &d, double xi, double yi, double zi, FieldSum &f);
    /// Adds the field of the particles of leaf @p d on particle @p i to @p f.
    [[gnu::always_inline]] inline void
    add_near(const Node &d, std::uint32_t i, double xi, double yi, double zi, FieldSum &f) const;
  };

  /// Direct summation (O(N^2); tests only): accelerations and potentials per
  /// unit mass of point masses.
  void
  direct_gravity(const std::vector<PositionRadius> &x, const std::vector<double> &mass, double G,
                 std::vector<Vec3> &acc, std::vector<double> *potential = nullptr);
} // namespace cocoa::dem
