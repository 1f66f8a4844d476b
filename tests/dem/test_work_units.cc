// The pair loop's work units (PairSchedule::units) are what makes threaded
// force evaluation race-free and independent of the thread count: they must
// cover every grain of the list exactly once, and within one colour no two
// units may write to the same grain (a unit writes to its own grains and to
// all their list neighbours). Also the pairs' owners, the units each unit
// must wait for (every earlier-colour unit that writes one of its grains),
// the threads' plans (PairSchedule::plan), and the threads' shares of
// a loop over grains by measured cost (GrainShare).
// Checked on random beds in periodic boxes of 3 to 40 cells across, closed
// boxes, and an open domain.
#include "dem/load_balance.h"
#include "dem/neighbour_list.h"
#include "dem/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

using namespace cocoa::dem;

namespace
{
  /// Random grains (radii 0.2-0.5 mm) in a w x w x h region.
  Particles
  bed(double w, double h, unsigned n, std::uint64_t seed, unsigned int n_walls)
  {
    Particles p;
    p.set_wall_count(n_walls);
    Random rng(seed);
    for (unsigned i = 0; i < n; ++i)
      p.add({w * rng.uniform(), w * rng.uniform(), h * rng.uniform()},
            2e-4 + 3e-4 * rng.uniform(), 3000);
    return p;
  }

  void
  check_units(Particles &p, const Domain &d, const std::string &what)
  {
    NeighbourList nl(1e-4, 5e-4);
    nl.build(p, d);
    const std::size_t n_active = nl.layer_begin.back();
    ASSERT_GT(nl.schedule.units.size(), 0u) << what;
    // Cover the list's grains exactly once.
    std::vector<int> covered(n_active, 0);
    for (const auto &u : nl.schedule.units)
      for (std::uint32_t i = u.first; i < u.second; ++i)
        ++covered[i];
    for (std::size_t i = 0; i < n_active; ++i)
      ASSERT_EQ(covered[i], 1) << what << ": grain " << i;
    // The owner of each pair is the grain whose pairs it lies in.
    ASSERT_EQ(nl.owner.size(), nl.neighbour.size()) << what;
    for (std::size_t i = 0; i + 1 < nl.begin.size(); ++i)
      for (std::uint32_t s = nl.begin[i]; s < nl.begin[i + 1]; ++s)
        ASSERT_EQ(nl.owner[s], i) << what << ": pair " << s;
    // Predecessors: whenever two units of different colours write the same
    // grain, the later one lists the earlier one (and lists only units of
    // earlier colours).
    std::vector<std::vector<std::uint32_t>> writers(p.size());
    for (std::uint32_t u = 0; u < nl.schedule.units.size(); ++u)
      for (std::uint32_t i = nl.schedule.units[u].first; i < nl.schedule.units[u].second; ++i)
        {
          auto add = [&](std::uint32_t g) {
            if (writers[g].empty() || writers[g].back() != u)
              writers[g].push_back(u);
          };
          add(i);
          for (std::uint32_t s = nl.begin[i]; s < nl.begin[i + 1]; ++s)
            add(nl.neighbour[s]);
        }
    auto colour = [&](std::uint32_t u) {
      int c = 0;
      while (u >= nl.schedule.colour_begin[c + 1])
        ++c;
      return c;
    };
    ASSERT_EQ(nl.schedule.pred_begin.size(), nl.schedule.units.size() + 1) << what;
    for (std::uint32_t v = 0; v < nl.schedule.units.size(); ++v)
      for (std::uint32_t q = nl.schedule.pred_begin[v]; q < nl.schedule.pred_begin[v + 1]; ++q)
        ASSERT_LT(colour(nl.schedule.pred[q]), colour(v)) << what << ": unit " << v;
    for (std::size_t g = 0; g < p.size(); ++g)
      for (std::size_t a = 0; a < writers[g].size(); ++a)
        for (std::size_t b = 0; b < writers[g].size(); ++b)
          {
            const std::uint32_t u = writers[g][a], v = writers[g][b];
            if (colour(u) >= colour(v))
              continue;
            const auto first = nl.schedule.pred.begin() + nl.schedule.pred_begin[v],
                       last  = nl.schedule.pred.begin() + nl.schedule.pred_begin[v + 1];
            ASSERT_TRUE(std::find(first, last, u) != last)
              << what << ": units " << u << " and " << v << " both write grain "
              << g << " but " << v << " does not wait for " << u;
          }
    // The plan for 1-5 threads: each unit once, in colour order per thread,
    // each thread's units one contiguous run of the bed (by place).
    for (int nt = 1; nt <= 5; ++nt)
      {
        nl.schedule.plan(nt);
        ASSERT_EQ(nl.schedule.order_begin.size(), std::size_t(nt) + 1) << what;
        std::vector<int> seen(nl.schedule.units.size(), 0);
        for (int t = 0; t < nt; ++t)
          for (std::uint32_t o = nl.schedule.order_begin[t]; o < nl.schedule.order_begin[t + 1]; ++o)
            {
              const std::uint32_t u = nl.schedule.order[o];
              ++seen[u];
              ASSERT_EQ(nl.schedule.unit_thread[u], t) << what;
              if (o > nl.schedule.order_begin[t])
                {
                  ASSERT_LE(colour(nl.schedule.order[o - 1]), colour(u))
                    << what << ": " << nt << " threads, thread " << t
                    << " runs a unit of an earlier colour after a later one";
                }
            }
        for (std::size_t u = 0; u < nl.schedule.units.size(); ++u)
          ASSERT_EQ(seen[u], 1) << what << ": unit " << u << ", " << nt << " threads";
        for (std::size_t k = 1; k < nl.schedule.by_place.size(); ++k)
          ASSERT_LE(nl.schedule.unit_thread[nl.schedule.by_place[k - 1]], nl.schedule.unit_thread[nl.schedule.by_place[k]])
            << what << ": " << nt << " threads: a thread's units are not one run of the bed";
      }
    // Disjoint write sets within each colour.
    for (int c = 0; c < 4; ++c)
      {
        std::vector<long> owner(p.size(), -1);
        for (std::uint32_t u = nl.schedule.colour_begin[c]; u < nl.schedule.colour_begin[c + 1]; ++u)
          for (std::uint32_t i = nl.schedule.units[u].first; i < nl.schedule.units[u].second; ++i)
            {
              auto claim = [&](std::uint32_t g) {
                ASSERT_TRUE(owner[g] == -1 || owner[g] == long(u))
                  << what << ": colour " << c << ", grain " << g
                  << " written by units " << owner[g] << " and " << u;
                owner[g] = u;
              };
              claim(i);
              for (std::uint32_t s = nl.begin[i]; s < nl.begin[i + 1]; ++s)
                claim(nl.neighbour[s]);
            }
      }
  }
} // namespace

TEST(WorkUnits, PeriodicBoxesOfEverySize)
{
  const double cell = 2 * 5e-4 + 1e-4;
  for (int cells = 3; cells <= 40; cells += (cells < 20 ? 1 : 7))
    {
      Domain d;
      d.lx = d.ly = cells * cell * 1.001;
      d.periodic  = true;
      // about 60 % of the volume of a bed 5 cells deep
      const unsigned n = static_cast<unsigned>(0.6 * d.lx * d.lx * 5 * cell /
                                               (4.18879 * 3.5e-4 * 3.5e-4 * 3.5e-4));
      Particles p = bed(d.lx, 5 * cell, n, 11 + cells, d.n_walls());
      check_units(p, d, std::to_string(cells) + " periodic cells across");
    }
}

TEST(WorkUnits, ClosedBoxAndOpenDomain)
{
  for (int cells : {1, 2, 3, 4, 7, 12, 17, 26})
    {
      Domain d;
      d.lx = d.ly = cells * 1.1e-3 * 1.001;
      Particles p = bed(d.lx, 6e-3, 40 * cells * cells, 5 + cells, d.n_walls());
      check_units(p, d, std::to_string(cells) + " closed cells across");
    }
  Domain open;
  open.open   = true;
  Particles p = bed(1.2e-2, 1.2e-2, 20000, 3, 0);
  check_units(p, open, "open domain");
}

TEST(GrainShare, CutsBalanceTheMeasuredCost)
{
  // 10 segments of 100 grains; a grain of segment k costs 1 + k ticks. The
  // times are recorded as run() would measure them, without a clock, so the
  // test does not depend on the machine's load.
  std::vector<std::uint32_t> layers;
  for (std::uint32_t k = 0; k < 10; ++k)
    layers.push_back(100 * k);
  layers.push_back(1000);
  const double total = 100 * (1 + 2 + 3 + 4 + 5 + 6 + 7 + 8 + 9 + 10);
  for (int nt = 1; nt <= 4; ++nt)
    {
      GrainShare share;
      share.set_segments(layers, 1000);
      share.plan(nt);
      // before any measurement: equal numbers of grains
      for (int t = 0; t < nt; ++t)
        EXPECT_NEAR(double(share.range(t).second - share.range(t).first), 1000.0 / nt, 1);
      for (int step = 0; step < 3; ++step)
        {
          for (int t = 0; t < nt; ++t)
            for (std::size_t i = share.range(t).first; i < share.range(t).second; ++i)
              share.record(t, i / 100, 1.0 + static_cast<double>(i / 100));
          share.plan(nt);
        }
      // contiguous, complete
      EXPECT_EQ(share.range(0).first, 0u);
      EXPECT_EQ(share.range(nt - 1).second, 1000u);
      for (int t = 1; t < nt; ++t)
        EXPECT_EQ(share.range(t).first, share.range(t - 1).second);
      // each thread's cost within one grain's cost (at most 10) of the mean
      for (int t = 0; t < nt; ++t)
        {
          double c = 0;
          for (std::size_t i = share.range(t).first; i < share.range(t).second; ++i)
            c += 1 + static_cast<int>(i / 100);
          EXPECT_NEAR(c, total / nt, 10)
            << nt << " threads, thread " << t << ": grains " << share.range(t).first
            << "-" << share.range(t).second;
        }
    }
}

TEST(GrainShare, RunVisitsEachGrainOnceBySegment)
{
  // layers with an empty one and a tail of unlisted grains
  const std::vector<std::uint32_t> layers{0, 30, 30, 75, 120};
  for (int nt = 1; nt <= 4; ++nt)
    {
      GrainShare share;
      share.set_segments(layers, 150);
      share.plan(nt);
      std::vector<int> seen(150, 0);
      for (int t = 0; t < nt; ++t)
        {
          const int r = share.run(t, [&](long b, long e) {
            // a piece never crosses a layer boundary
            for (const std::uint32_t l : {30u, 75u, 120u})
              EXPECT_FALSE(b < long(l) && e > long(l)) << b << "-" << e;
            for (long i = b; i < e; ++i)
              ++seen[i];
            return b == 0 ? 2 : 0;
          });
          EXPECT_EQ(r, t == 0 ? 2 : 0); // the OR of the pieces' results
        }
      for (std::size_t i = 0; i < seen.size(); ++i)
        ASSERT_EQ(seen[i], 1) << nt << " threads, grain " << i;
    }
}
