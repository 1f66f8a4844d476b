// The thread scheduler of the pair loop (issue 15, item 2: apart from the
// Verlet list and the contact springs of neighbour_list.h): the work units
// of the list's grid and the threads' plan for one force evaluation.
//
// Because a pair (i, j > i) lies in the same z-layer of cells or in the next,
// and in the same y-row of cells or an adjacent one, the force loop runs over
// work units: z-layer k, y-rows [y_b, y_e) of at least two rows (eight in
// practice). A unit writes only to layers k, k + 1 and rows y_b - 1 .. y_e,
// so the units of one of the four colours (parity of k, parity of the row
// block) touch disjoint grains and can run in parallel. The units depend on
// the grid only, never on the number of threads. A thread runs its units in
// colour order and, before each, waits only for the earlier-colour units of
// other threads that write the same grains (`pred`, a flag per unit): there
// is no barrier between colours, and each grain still receives its
// contributions in the same order for any thread count.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace cocoa::dem
{
  class PairSchedule
  {
  public:
    /// The units of a grid of @p nx x @p ny x @p nz cells whose grains
    /// (sorted by cell, z-major) start at @p cell_start; rows wrap around
    /// if @p periodic.
    void
    make_units(const std::vector<std::uint32_t> &cell_start, int nx, int ny, int nz, bool periodic);

    /// Once the list's pairs of grain i start at @p begin[i]: a new plan is
    /// due; the units' costs carry over if the grid has as many units as
    /// before (@p units_before; they cover about the same grains), else they
    /// are their list pairs again.
    void
    reset(const std::vector<std::uint32_t> &begin, std::size_t units_before);

    /// Share the units out among @p nt threads for the next force
    /// evaluation (one thread, between evaluations): each thread gets a
    /// contiguous run of the units by place (a slab of the bed) with about
    /// 1/nt of their cost, measured in the evaluations since the last call
    /// (before any measurement: the units' list pairs).
    void
    plan(int nt);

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

    /// The thread that computes each unit in the current evaluation.
    std::vector<std::uint16_t> unit_thread;
    /// The units of thread t in the order it runs them:
    /// order[order_begin[t] .. order_begin[t+1]).
    std::vector<std::uint32_t> order_begin, order;
    /// Time spent on each unit in the current evaluation (cycle_count()
    /// ticks, written by the thread that ran it).
    std::vector<std::uint64_t> unit_spent;
    /// unit_done[u] == epoch once unit u is done in the current evaluation
    /// (plan() starts a new epoch).
    std::vector<std::uint32_t> unit_done;
    std::uint32_t              epoch = 0;
    /// Team size of the last plan().
    int planned_threads = 0;

    /// Bytes held.
    std::size_t
    memory_bytes() const
    {
      return units.capacity() * 8 + by_place.capacity() * 4 + pred_begin.capacity() * 4 +
             pred.capacity() * 4 + unit_thread.capacity() * 2 + order.capacity() * 4 +
             unit_spent.capacity() * 8 + unit_done.capacity() * 4 + unit_cost.capacity() * 8;
    }

  private:
    /// Cost of each unit: averaged unit_spent, or its list pairs before the
    /// first measurement (cost_measured false).
    std::vector<double> unit_cost;
    bool                cost_measured = false;

    /// Predecessors of the units at (layer, block) @p unit_kb, with
    /// unit_at[k * n_b + b] the unit at (k, b) or -1.
    void
    find_predecessors(const std::vector<std::pair<int, int>> &unit_kb,
                      const std::vector<int> &unit_at, int nz, int n_b, bool periodic);
  };
} // namespace cocoa::dem
