// Where the DEM boxes of the dem stage run: which ranks lead a box (one
// group of ranks per box at a time) and on how many threads.
#pragma once

#include <string>
#include <vector>

namespace cocoa::coupling
{
  struct BoxPlacement
  {
    int              groups = 1; ///< boxes that run side by side
    std::vector<int> group;      ///< group of each rank
    std::vector<int> leader;     ///< the rank that runs each group's boxes
  };

  /// Spread @p boxes over the ranks of the nodes @p hosts (hosts[r]: the
  /// node of rank r): min(ranks, boxes) groups, whose leaders are taken
  /// round-robin over the nodes (the first rank of each node, then the
  /// second of each, ...), so that boxes fill every node before doubling up
  /// on one. Every other rank joins a group led on its own node when there
  /// is one (it waits there while the leader works).
  BoxPlacement
  place_boxes(const std::vector<std::string> &hosts, int boxes);

  /// The number of groups @p placement leads from @p rank's node.
  int
  leaders_on_node(const BoxPlacement &placement, const std::vector<std::string> &hosts, int rank);

  /// Threads per box: @p entry (DEM/Threads) if > 0; else OMP_NUM_THREADS,
  /// else SLURM_CPUS_PER_TASK when set to a positive number (@p omp,
  /// @p slurm: their values, "" if unset); else the node's @p cores shared
  /// by the @p leaders_here box leaders on it (at least 1).
  long
  box_threads(long entry, const std::string &omp, const std::string &slurm, unsigned cores,
              int leaders_here);
} // namespace cocoa::coupling
