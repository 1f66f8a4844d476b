// Neighbour search: a cell grid and a Verlet list with a skin.
//
// At each build the grains are sorted by cell (z-major order), which keeps
// neighbours close in memory, and a half list (each pair once, j > i) of the
// pairs closer than r_i + r_j + skin is built in CSR form. The list is
// rebuilt only when some grain has moved more than skin / 2 since the last
// build. The tangential springs of the contacts are stored per pair and
// carried over from one list to the next by grain number (ContactSprings,
// contact_springs.h).
//
// Because a pair (i, j > i) lies in the same z-layer of cells or in the next,
// and in the same y-row of cells or an adjacent one, the force loop runs over
// work units (`units`): z-layer k, y-rows [y_b, y_e) of at least two rows
// (eight in practice).
// A unit writes only to layers k, k + 1 and rows y_b - 1 .. y_e, so the units
// of one of the four colours (parity of k, parity of the row block) touch
// disjoint grains and can run in parallel.
// The units depend on the grid only, never on the number of threads. A
// thread runs its units in colour order and, before each, waits only for the
// earlier-colour units of other threads that write the same grains (`pred`,
// a flag per unit): there is no barrier between colours, and each grain
// still receives its contributions in the same order for any thread count.
#pragma once

#include "dem/contact_springs.h"
#include "dem/domain.h"
#include "dem/particles.h"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace cocoa::dem
{
  class NeighbourList
  {
  public:
    /// @p skin [m]; @p max_radius [m] of any grain (sets the cell size).
    NeighbourList(double skin, double max_radius);

    /// True when a grain moved more than skin/2 since the last build.
    bool
    needs_rebuild(const Particles &p) const;

    /// Sort @p p by cell, wrap periodic positions, build the list and carry
    /// the tangential springs over from the previous list.
    void
    build(Particles &p, const Domain &d);

    /// Pairs of grain i: neighbour[begin[i] .. begin[i+1]).
    std::vector<std::uint32_t> begin;
    std::vector<std::uint32_t> neighbour;
    /// The grain i of each pair: owner[s] = i for s in [begin[i], begin[i+1])
    /// (so that the force loop runs over pairs without a loop per grain).
    std::vector<std::uint32_t> owner;
    /// The tangential spring of each pair (springs.per_pair).
    ContactSprings springs;
    /// Grains of z-layer k of cells: [layer_begin[k], layer_begin[k+1]).
    /// Grains after layer_begin.back() are ballistic (not in the list).
    std::vector<std::uint32_t> layer_begin;
    /// Conflict-free work units of the pair loop: grains [first, second).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> units;
    /// Units of colour c: units[colour_begin[c] .. colour_begin[c+1]), c < 4.
    std::array<std::uint32_t, 5> colour_begin{};
    /// The units in the order of their place in the bed (layer, row block).
    std::vector<std::uint32_t> by_place;
    /// Units that must be done before unit u runs, because they write some
    /// of the grains u writes and come earlier in colour order:
    /// pred[pred_begin[u] .. pred_begin[u+1]) (units of adjacent layers and
    /// row blocks in earlier colours).
    std::vector<std::uint32_t> pred_begin, pred;

    /// Share the units out among @p nt threads for the next force
    /// evaluation (one thread, between evaluations): each thread gets a
    /// contiguous run of the units by place (a slab of the bed) with about
    /// 1/nt of their cost, measured in the evaluations since the last call
    /// (before any measurement: the units' list pairs).
    void
    plan_units(int nt);
    /// The thread that computes each unit in the current evaluation.
    std::vector<std::uint16_t> unit_thread;
    /// The units of thread t in the order it runs them:
    /// order[order_begin[t] .. order_begin[t+1]).
    std::vector<std::uint32_t> order_begin, order;
    /// Time spent on each unit in the current evaluation (cycle_count()
    /// ticks, written by the thread that ran it).
    std::vector<std::uint64_t> unit_spent;
    /// unit_done[u] == epoch once unit u is done in the current evaluation
    /// (plan_units() starts a new epoch).
    std::vector<std::uint32_t> unit_done;
    std::uint32_t              epoch = 0;
    /// Team size of the last plan_units().
    int planned_threads = 0;

    /// Bytes held by the list, its springs and the build reference.
    std::size_t
    memory_bytes() const
    {
      return begin.capacity() * 4 + neighbour.capacity() * 4 + owner.capacity() * 4 +
             springs.memory_bytes() + layer_begin.capacity() * 4 +
             units.capacity() * 8 + by_place.capacity() * 4 +
             pred_begin.capacity() * 4 + pred.capacity() * 4 +
             unit_thread.capacity() * 2 + order.capacity() * 4 + unit_spent.capacity() * 8 +
             unit_done.capacity() * 4 + unit_cost.capacity() * 8 +
             x_at_build.capacity() * sizeof(Vec3) + found_bytes();
    }

    unsigned long
    n_builds() const
    {
      return builds;
    }
    double
    skin() const
    {
      return skin_;
    }
    /// Positions at the last build (for the skin check done while moving).
    const std::vector<Vec3> &
    reference() const
    {
      return x_at_build;
    }

    /// Active contacts with a non-zero spring, as (id_i, id_j, spring of i
    /// relative to j): what a checkpoint stores.
    void
    springs_by_id(const Particles &p, std::vector<std::uint32_t> &ids,
                  std::vector<Vec3> &out) const
    {
      springs.by_id(p, begin, neighbour, ids, out);
    }
    /// Springs to install at the next build (from a checkpoint).
    void
    set_pending_springs(const std::vector<std::uint32_t> &ids, const std::vector<Vec3> &in)
    {
      springs.set_pending(ids, in);
    }

  private:
    double skin_;
    double cell_;
    std::vector<Vec3> x_at_build;
    /// Cost of each unit: averaged unit_spent, or its list pairs before the
    /// first measurement (cost_measured false).
    std::vector<double> unit_cost;
    bool                cost_measured = false;
    unsigned long     builds = 0;
    /// Per-thread neighbour buffers of build(), kept for their capacity.
    std::vector<std::vector<std::uint32_t>> found;
    std::size_t
    found_bytes() const
    {
      std::size_t b = 0;
      for (const auto &f : found)
        b += f.capacity() * 4;
      return b;
    }
  };
} // namespace cocoa::dem
