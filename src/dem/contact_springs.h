// The tangential springs of the contacts (issue 15, item 2: the contact
// store, apart from the Verlet list and the thread scheduler of
// neighbour_list.h): one spring per pair of the current list, in the list's
// pair order, carried over from one list to the next by grain number, or
// installed at the next build from a checkpoint or a packing.
#pragma once

#include "dem/particles.h"

#include <cstdint>
#include <vector>

namespace cocoa::dem
{
  class ContactSprings
  {
  public:
    /// Tangential spring of each pair of the list, i relative to j [m]
    /// (pair s of grain i: begin[i] <= s < begin[i + 1], the other grain
    /// neighbour[s]).
    std::vector<Vec3> per_pair;

    /// Active contacts with a non-zero spring of the list (@p begin,
    /// @p neighbour) over @p p, as (id_i, id_j, spring of i relative to j).
    void
    by_id(const Particles &p, const std::vector<std::uint32_t> &begin,
          const std::vector<std::uint32_t> &neighbour, std::vector<std::uint32_t> &ids,
          std::vector<Vec3> &springs) const;

    /// Springs to install at the next build, by grain number (from a
    /// checkpoint or a packing).
    void
    set_pending(const std::vector<std::uint32_t> &ids, const std::vector<Vec3> &springs);

    /// Before a build: keep the springs of the current list by grain number
    /// (unless springs are pending already).
    void
    keep(const Particles &p, const std::vector<std::uint32_t> &begin,
         const std::vector<std::uint32_t> &neighbour);

    /// During a build, for the grains [@p b, @p e) of one thread (the new
    /// list's pairs already in @p begin, @p neighbour, per_pair sized):
    /// zero their springs and install the pending ones of their pairs.
    void
    install(const Particles &p, const std::vector<std::uint32_t> &begin,
            const std::vector<std::uint32_t> &neighbour, long b, long e);

    /// After a build: the pending springs are installed.
    void
    installed();

    /// Bytes of the per-pair springs.
    std::size_t
    memory_bytes() const
    {
      return per_pair.capacity() * sizeof(Vec3);
    }

  private:
    /// Springs waiting to be installed: per grain id, (other id, spring).
    std::vector<std::uint32_t> pend_begin, pend_other;
    std::vector<Vec3>          pend_spring;
    bool                       have_pending = false;

    /// Index (@p ids, @p springs) for grain numbers below @p n_ids, both
    /// directions.
    void
    index(std::size_t n_ids, const std::vector<std::uint32_t> &ids,
          const std::vector<Vec3> &springs);
  };
} // namespace cocoa::dem
