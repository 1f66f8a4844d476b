#include "dem/pair_schedule.h"

#include <algorithm>

namespace cocoa::dem
{
  void
  PairSchedule::make_units(const std::vector<std::uint32_t> &cell_start, int nx, int ny, int nz,
                           bool periodic)
  {
    // Blocks of y-rows per layer, an even number of blocks when
    // rows wrap around (so that blocks 0 and n_b - 1 differ in parity). Two
    // rows per block suffice for the colouring; longer blocks keep the sweep
    // through memory long (whole layers ran 2-3 % faster on one thread than
    // blocks of 2 rows on the 22,000-grain box; 8 rows is a compromise with
    // load balance, not measured on its own).
    constexpr int rows = 8;
    const int     n_b =
      periodic ? (ny >= 2 * rows ? 2 * (ny / (2 * rows)) : 1) : std::max(1, ny / rows);
    units.clear();
    std::vector<int>                 unit_at(static_cast<std::size_t>(nz) * n_b, -1); // (k, block)
    std::vector<std::pair<int, int>> unit_kb;
    for (int c = 0; c < 4; ++c)
      {
        colour_begin[c] = static_cast<std::uint32_t>(units.size());
        for (int k = c / 2; k < nz; k += 2)
          for (int b = c % 2; b < n_b; b += 2)
            {
              const std::size_t y_b     = static_cast<std::size_t>(b) * ny / n_b,
                                y_e     = static_cast<std::size_t>(b + 1) * ny / n_b;
              const std::size_t   row   = static_cast<std::size_t>(k) * ny;
              const std::uint32_t first = cell_start[(row + y_b) * nx],
                                  last  = cell_start[(row + y_e) * nx];
              if (last > first)
                {
                  unit_at[static_cast<std::size_t>(k) * n_b + b] = static_cast<int>(units.size());
                  units.emplace_back(first, last);
                  unit_kb.emplace_back(k, b);
                }
            }
      }
    colour_begin[4] = static_cast<std::uint32_t>(units.size());
    by_place.clear();
    for (int u : unit_at)
      if (u >= 0)
        by_place.push_back(static_cast<std::uint32_t>(u));
    find_predecessors(unit_kb, unit_at, nz, n_b, periodic);
  }

  void
  PairSchedule::find_predecessors(const std::vector<std::pair<int, int>> &unit_kb,
                                  const std::vector<int> &unit_at, int nz, int n_b, bool periodic)
  {
    // Unit (k, b) writes layers k, k + 1 and rows y_b - 1 ..
    // y_e, which meets the write set of (k', b') only for |k - k'| <= 1 and
    // |b - b'| <= 1 (cyclic when rows wrap around; blocks have >= 2 rows).
    // Of these, the units of earlier colours come first.
    pred_begin.assign(units.size() + 1, 0);
    pred.clear();
    for (std::size_t v = 0; v < units.size(); ++v)
      {
        const auto [k, b]       = unit_kb[v];
        const std::size_t first = pred.size();
        for (int dk = -1; dk <= 1; ++dk)
          for (int db = -1; db <= 1; ++db)
            {
              const int kk = k + dk;
              int       bb = b + db;
              if (periodic)
                bb = (bb + n_b) % n_b;
              if (kk < 0 || kk >= nz || bb < 0 || bb >= n_b)
                continue;
              const int u = unit_at[static_cast<std::size_t>(kk) * n_b + bb];
              if (u >= 0 && static_cast<std::size_t>(u) < v &&
                  2 * (kk % 2) + bb % 2 != 2 * (k % 2) + b % 2)
                pred.push_back(static_cast<std::uint32_t>(u));
            }
        std::sort(pred.begin() + first, pred.end());
        pred.erase(std::unique(pred.begin() + first, pred.end()), pred.end());
        pred_begin[v + 1] = static_cast<std::uint32_t>(pred.size());
      }
  }

  void
  PairSchedule::reset(const std::vector<std::uint32_t> &begin, std::size_t units_before)
  {
    if (units.size() != units_before || unit_cost.size() != units.size())
      {
        unit_cost.resize(units.size());
        for (std::size_t u = 0; u < units.size(); ++u)
          unit_cost[u] = begin[units[u].second] - begin[units[u].first];
        cost_measured = false;
      }
    unit_spent.assign(units.size(), 0);
    unit_done.assign(units.size(), 0);
    unit_thread.assign(units.size(), 0);
    planned_threads = 0;
  }

  void
  PairSchedule::plan(int nt)
  {
    // Fold in the times of the evaluations since the last plan (every unit
    // runs in each, so all are measured at once).
    bool any = false;
    for (auto t : unit_spent)
      any |= t > 0;
    if (any)
      {
        for (std::size_t u = 0; u < units.size(); ++u)
          {
            const double t = static_cast<double>(unit_spent[u]);
            // an average over evaluations damps timing noise (interrupts)
            unit_cost[u]  = cost_measured ? 0.5 * (unit_cost[u] + t) : t;
            unit_spent[u] = 0;
          }
        cost_measured = true;
      }
    // One cut per pair of threads through the units taken in the order of
    // their place in the bed (layer, then row block), not per colour: no
    // barrier separates the colours, so only each thread's total counts,
    // and a colour has too few units to be cut evenly (10 on the bench box).
    double total = 0;
    for (std::size_t u = 0; u < units.size(); ++u)
      total += unit_cost[u];
    double below = 0; // cost of the units before u
    for (const std::uint32_t u : by_place)
      {
        // the unit goes to the thread whose share holds its middle
        const double mid = below + 0.5 * unit_cost[u];
        below += unit_cost[u];
        const int t    = total > 0 ? static_cast<int>(nt * mid / total) : 0;
        unit_thread[u] = static_cast<std::uint16_t>(std::min(nt - 1, std::max(0, t)));
      }
    // Each thread's units, colour by colour; within a colour (its units
    // write disjoint grains, so their order changes no result) from the
    // cuts inwards: the units next to another thread's, which that thread
    // waits for in the next colour, are done first.
    order_begin.assign(static_cast<std::size_t>(nt) + 1, 0);
    for (std::size_t u = 0; u < units.size(); ++u)
      ++order_begin[unit_thread[u] + 1];
    for (int t = 0; t < nt; ++t)
      order_begin[t + 1] += order_begin[t];
    order.resize(units.size());
    std::vector<std::uint32_t> fill(order_begin.begin(), order_begin.end() - 1);
    for (int c = 0; c < 4; ++c)
      {
        std::uint32_t       u  = colour_begin[c];
        const std::uint32_t ue = colour_begin[c + 1];
        while (u < ue)
          {
            const int     t = unit_thread[u];
            std::uint32_t a = u, b = u; // the run of thread t: [a, b)
            while (b < ue && unit_thread[b] == t)
              ++b;
            u                = b;
            const bool below = t > 0, above = t + 1 < nt; // cuts at the ends
            while (a < b)
              {
                if (above)
                  order[fill[t]++] = --b;
                if (a < b && (below || !above))
                  order[fill[t]++] = a++;
              }
          }
      }
    if (++epoch == 0) // (after 2^32 evaluations)
      {
        std::fill(unit_done.begin(), unit_done.end(), 0);
        epoch = 1;
      }
    planned_threads = nt;
  }
} // namespace cocoa::dem
