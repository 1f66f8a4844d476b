// Load balance of the threaded loops by measured time.
//
// A loop over grains (the two half steps) is cut into one contiguous range
// per thread. Each thread times its pieces of the segments of the grains
// (the neighbour list's z-layers); plan() turns the times into a cost per
// grain of each segment, averaged over evaluations, and cuts the grains so
// that every thread's range costs about the same. The cost per grain is not
// uniform: on the 22,000-grain bench box, equal numbers of grains per thread
// left the thread of the lower half 26-32 % slower in both half steps, and
// the other waiting at the barriers (the lower half holds the glued grains;
// the cause was not measured further). Which thread moves a grain changes no
// result, so timing noise changes only the speed. The pair units are shared
// the same way (PairSchedule::plan).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <utility>
#include <vector>
#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace cocoa::dem
{
  /// A cheap clock for load balancing (the time-stamp counter on x86-64, the
  /// steady clock elsewhere); only ratios of its readings are used.
  inline std::uint64_t
  cycle_count()
  {
#if defined(__x86_64__)
    return __rdtsc();
#else
    return static_cast<std::uint64_t>(
      std::chrono::steady_clock::now().time_since_epoch().count());
#endif
  }

  /// Wait until another thread has stored @p value into @p flag (release).
  inline void
  wait_for_flag(const std::uint32_t *flag, std::uint32_t value)
  {
    unsigned int spins = 0;
    while (__atomic_load_n(flag, __ATOMIC_ACQUIRE) != value)
      {
        // Spin briefly, then give the core away: with more threads than
        // cores the thread we wait for may need it.
        if (++spins < 4096)
          {
#if defined(__x86_64__)
            _mm_pause();
#endif
          }
        else
          std::this_thread::yield();
      }
  }

  /// Contiguous shares of a loop over grains [0, n), by measured cost.
  class GrainShare
  {
  public:
    /// The segments [bounds[k], bounds[k + 1]) of the grains (the list's
    /// layer starts, then n). Costs measured for a segment index are kept
    /// across calls: a list rebuild moves layers little.
    void
    set_segments(const std::vector<std::uint32_t> &layer_begin, std::size_t n)
    {
      bounds.clear();
      for (const std::uint32_t b : layer_begin) // (a stale list may hold more)
        bounds.push_back(std::min<std::uint32_t>(b, static_cast<std::uint32_t>(n)));
      if (bounds.empty() || bounds.front() != 0)
        bounds.insert(bounds.begin(), 0);
      if (bounds.back() != n)
        bounds.push_back(static_cast<std::uint32_t>(n));
      density.resize(bounds.size() - 1, 0.0);
      for (auto &s : spent)
        s.assign(density.size(), 0.0);
    }

    /// Fold the times recorded since the last call into the costs and cut
    /// the grains for @p nt threads.
    void
    plan(int nt)
    {
      const std::size_t m = density.size();
      double            sum = 0;
      std::size_t       counted = 0;
      for (std::size_t k = 0; k < m; ++k)
        {
          double t = 0;
          for (auto &s : spent)
            {
              t += s[k];
              s[k] = 0;
            }
          const double g = bounds[k + 1] - bounds[k];
          if (t > 0 && g > 0)
            // an average over evaluations damps timing noise (interrupts)
            density[k] = density[k] > 0 ? 0.5 * (density[k] + t / g) : t / g;
          if (density[k] > 0)
            {
              sum += density[k];
              ++counted;
            }
        }
      // Unmeasured segments cost the mean (all: uniform, equal counts).
      const double fill = counted ? sum / counted : 1.0;
      std::vector<double> below(m + 1, 0.0); // cost of segments before k
      for (std::size_t k = 0; k < m; ++k)
        below[k + 1] = below[k] + (bounds[k + 1] - bounds[k]) *
                                    (density[k] > 0 ? density[k] : fill);
      cuts.assign(static_cast<std::size_t>(nt) + 1, 0);
      cuts.back() = bounds.back();
      for (int t = 1; t < nt && m > 0; ++t)
        {
          const double target = below[m] * t / nt;
          const std::size_t k = std::min<std::size_t>(
            m - 1, std::upper_bound(below.begin(), below.end(), target) - below.begin() - 1);
          const double d = density[k] > 0 ? density[k] : fill;
          const double x = bounds[k] + (target - below[k]) / d;
          cuts[t] = std::clamp<std::size_t>(static_cast<std::size_t>(x + 0.5),
                                            std::max<std::size_t>(cuts[t - 1], bounds[k]),
                                            bounds[k + 1]);
        }
      if (spent.size() != static_cast<std::size_t>(nt))
        spent.assign(static_cast<std::size_t>(nt), std::vector<double>(m, 0.0));
    }

    /// The number of grains shared.
    std::size_t
    size() const
    {
      return bounds.back();
    }

    /// Grains [first, second) of thread @p id in the last plan().
    std::pair<std::size_t, std::size_t>
    range(int id) const
    {
      return {cuts[id], cuts[id + 1]};
    }

    /// Run f(b, e) on the pieces of thread @p id's range, one per segment,
    /// timing each; returns the OR of f's results.
    template <class F>
    int
    run(int id, F &&f)
    {
      const std::size_t b = cuts[id], e = cuts[id + 1];
      std::vector<double> &mine = spent[id]; // (plan() sized it)
      int                  r    = 0;
      std::size_t k = std::upper_bound(bounds.begin(), bounds.end(), b) - bounds.begin() - 1;
      for (std::size_t lo = b; lo < e; ++k)
        {
          const std::size_t  hi = std::min<std::size_t>(e, bounds[k + 1]);
          const std::uint64_t t0 = cycle_count();
          r |= f(static_cast<long>(lo), static_cast<long>(hi));
          mine[k] += static_cast<double>(cycle_count() - t0);
          lo = hi;
        }
      return r;
    }

    /// Add @p ticks to thread @p id's time in segment @p k (what run()
    /// does; for tests with costs that do not depend on the clock).
    void
    record(int id, std::size_t k, double ticks)
    {
      spent[id][k] += ticks;
    }

  private:
    std::vector<std::uint32_t>       bounds{0};
    std::vector<double>              density;
    std::vector<std::vector<double>> spent; ///< [thread][segment] since plan()
    std::vector<std::size_t>         cuts{0, 0};
  };
} // namespace cocoa::dem
