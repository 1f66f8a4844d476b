#include "coupling/box_placement.h"

#include <algorithm>
#include <cstdlib>
#include <map>

namespace cocoa::coupling
{
  namespace
  {
    /// A positive integer from an environment value, or 0.
    long
    positive(const std::string &value)
    {
      char *     end = nullptr;
      const long n   = std::strtol(value.c_str(), &end, 10);
      return !value.empty() && end && *end == '\0' && n > 0 ? n : 0;
    }
  } // namespace

  BoxPlacement
  place_boxes(const std::vector<std::string> &hosts, int boxes)
  {
    const int size = int(hosts.size());
    // The ranks of each node, in the order the nodes first appear.
    std::vector<std::string>              nodes;
    std::map<std::string, std::vector<int>> ranks;
    for (int r = 0; r < size; ++r)
      {
        if (!ranks.count(hosts[r]))
          nodes.push_back(hosts[r]);
        ranks[hosts[r]].push_back(r);
      }
    // Round-robin over the nodes: each node's k-th rank, for k = 0, 1, ...
    std::vector<int> order;
    for (std::size_t k = 0; order.size() < std::size_t(size); ++k)
      for (const auto &n : nodes)
        if (k < ranks[n].size())
          order.push_back(ranks[n][k]);
    BoxPlacement p;
    p.groups = std::max(1, std::min(size, boxes));
    p.group.assign(size, -1);
    p.leader.assign(order.begin(), order.begin() + p.groups);
    for (int g = 0; g < p.groups; ++g)
      p.group[p.leader[g]] = g;
    // The others: the groups led on their node in turn, else all in turn.
    std::map<std::string, std::vector<int>> led;
    for (int g = 0; g < p.groups; ++g)
      led[hosts[p.leader[g]]].push_back(g);
    std::map<std::string, std::size_t> next;
    int                                anywhere = 0;
    for (int r : order)
      if (p.group[r] < 0)
        {
          const auto &here = led[hosts[r]];
          p.group[r]       = here.empty() ? anywhere++ % p.groups : here[next[hosts[r]]++ % here.size()];
        }
    return p;
  }

  int
  leaders_on_node(const BoxPlacement &placement, const std::vector<std::string> &hosts, int rank)
  {
    return int(std::count_if(placement.leader.begin(), placement.leader.end(),
                             [&](int l) { return hosts[l] == hosts[rank]; }));
  }

  long
  box_threads(long entry, const std::string &omp, const std::string &slurm, unsigned cores,
              int leaders_here)
  {
    if (entry > 0)
      return entry;
    if (const long n = positive(omp))
      return n;
    if (const long n = positive(slurm))
      return n;
    return std::max(1L, long(cores) / std::max(1, leaders_here));
  }
} // namespace cocoa::coupling
