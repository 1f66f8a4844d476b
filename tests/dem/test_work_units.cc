// The pair loop's work units (NeighbourList::units) are what makes threaded
// force evaluation race-free and independent of the thread count: they must
// cover every grain of the list exactly once, and within one colour no two
// units may write to the same grain (a unit writes to its own grains and to
// all their list neighbours). Also the pairs' owners and the threads' shares
// of the grains (NeighbourList::share: contiguous, complete, whole layers).
// Checked on random beds in periodic boxes of 3 to 40 cells across, closed
// boxes, and an open domain.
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
    ASSERT_GT(nl.units.size(), 0u) << what;
    // Cover the list's grains exactly once.
    std::vector<int> covered(n_active, 0);
    for (const auto &u : nl.units)
      for (std::uint32_t i = u.first; i < u.second; ++i)
        ++covered[i];
    for (std::size_t i = 0; i < n_active; ++i)
      ASSERT_EQ(covered[i], 1) << what << ": grain " << i;
    // The owner of each pair is the grain whose pairs it lies in.
    ASSERT_EQ(nl.owner.size(), nl.neighbour.size()) << what;
    for (std::size_t i = 0; i + 1 < nl.begin.size(); ++i)
      for (std::uint32_t s = nl.begin[i]; s < nl.begin[i + 1]; ++s)
        ASSERT_EQ(nl.owner[s], i) << what << ": pair " << s;
    // The threads' shares of the grains: for 1-5 threads, contiguous,
    // covering all grains once, cut at layer boundaries.
    for (int nt = 1; nt <= 5; ++nt)
      {
        std::size_t next = 0;
        for (int id = 0; id < nt; ++id)
          {
            const auto sh = nl.share(p.size(), nt, id);
            ASSERT_EQ(sh.first, next) << what << ": " << nt << " threads, thread " << id;
            ASSERT_LE(sh.first, sh.second) << what;
            if (id + 1 < nt)
              {
                ASSERT_TRUE(std::binary_search(nl.layer_begin.begin(),
                                               nl.layer_begin.end(), sh.second))
                  << what << ": share of thread " << id << " of " << nt
                  << " ends inside a layer";
              }
            next = sh.second;
          }
        ASSERT_EQ(next, p.size()) << what << ": " << nt << " threads";
      }
    // Disjoint write sets within each colour.
    for (int c = 0; c < 4; ++c)
      {
        std::vector<long> owner(p.size(), -1);
        for (std::uint32_t u = nl.colour_begin[c]; u < nl.colour_begin[c + 1]; ++u)
          for (std::uint32_t i = nl.units[u].first; i < nl.units[u].second; ++i)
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
