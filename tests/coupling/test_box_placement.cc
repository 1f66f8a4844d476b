// Where the DEM boxes run, with fake host maps: leaders spread over the
// nodes before doubling up, every rank in a group, threads from the
// environment when set.
#include "coupling/box_placement.h"

#include <gtest/gtest.h>

#include <set>

using namespace cocoa::coupling;

namespace
{
  /// @p nodes nodes of @p per ranks each, ranks numbered node by node (what
  /// mpirun --map-by slot does).
  std::vector<std::string>
  cluster(int nodes, int per)
  {
    std::vector<std::string> h;
    for (int n = 0; n < nodes; ++n)
      for (int k = 0; k < per; ++k)
        h.push_back("node" + std::to_string(n));
    return h;
  }
} // namespace

TEST(BoxPlacement, FewerBoxesThanRanksGoToDifferentNodes)
{
  // 4 nodes x 8 ranks, 3 boxes: the old mapping (leaders = ranks 0, 1, 2)
  // put all three on node0; now one per node.
  const auto hosts = cluster(4, 8);
  const auto p     = place_boxes(hosts, 3);
  ASSERT_EQ(p.groups, 3);
  EXPECT_EQ(p.leader, (std::vector<int>{0, 8, 16}));
  std::set<std::string> used;
  for (int l : p.leader)
    used.insert(hosts[l]);
  EXPECT_EQ(used.size(), 3u);
  for (int r = 0; r < int(hosts.size()); ++r)
    {
      ASSERT_GE(p.group[r], 0);
      ASSERT_LT(p.group[r], 3);
      if (hosts[r] != "node3") // a node with a leader: its ranks join it
        {
          EXPECT_EQ(hosts[p.leader[p.group[r]]], hosts[r]) << r;
        }
    }
  EXPECT_EQ(leaders_on_node(p, hosts, 5), 1);
  EXPECT_EQ(leaders_on_node(p, hosts, 30), 0);
}

TEST(BoxPlacement, MoreBoxesFillEveryNodeEvenly)
{
  // 2 nodes x 4 ranks, 6 boxes: 3 leaders per node.
  const auto hosts = cluster(2, 4);
  const auto p     = place_boxes(hosts, 6);
  ASSERT_EQ(p.groups, 6);
  EXPECT_EQ(p.leader, (std::vector<int>{0, 4, 1, 5, 2, 6}));
  EXPECT_EQ(leaders_on_node(p, hosts, 0), 3);
  EXPECT_EQ(leaders_on_node(p, hosts, 7), 3);
  // 37 boxes on 8 ranks: every rank leads a group.
  const auto q = place_boxes(hosts, 37);
  EXPECT_EQ(q.groups, 8);
  EXPECT_EQ(std::set<int>(q.leader.begin(), q.leader.end()).size(), 8u);
  // Ranks interleaved over the nodes (--map-by node) come out the same way.
  const std::vector<std::string> rr{"a", "b", "a", "b"};
  EXPECT_EQ(place_boxes(rr, 2).leader, (std::vector<int>{0, 1}));
  // One rank, any number of boxes.
  EXPECT_EQ(place_boxes({"x"}, 5).groups, 1);
}

TEST(BoxPlacement, ThreadsFromTheEntryTheEnvironmentOrTheCores)
{
  EXPECT_EQ(box_threads(3, "8", "16", 32, 2), 3);   // DEM/Threads wins
  EXPECT_EQ(box_threads(0, "8", "16", 32, 2), 8);   // then OMP_NUM_THREADS
  EXPECT_EQ(box_threads(0, "", "16", 32, 2), 16);   // then SLURM_CPUS_PER_TASK
  EXPECT_EQ(box_threads(0, "", "", 32, 3), 10);     // then the cores / leaders
  EXPECT_EQ(box_threads(0, "", "", 2, 4), 1);       // at least one
  EXPECT_EQ(box_threads(0, "four", "0", 8, 1), 8);  // unusable values ignored
}
