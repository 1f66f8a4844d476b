#include "dem/contact_springs.h"

#include <algorithm>

namespace cocoa::dem
{
  void
  ContactSprings::index(std::size_t n_ids, const std::vector<std::uint32_t> &ids,
                        const std::vector<Vec3> &springs)
  {
    // Both directions: grain a sees (b, s), grain b sees (a, -s).
    pend_begin.assign(n_ids + 1, 0);
    const std::size_t m = springs.size();
    for (std::size_t k = 0; k < m; ++k)
      {
        ++pend_begin[ids[2 * k] + 1];
        ++pend_begin[ids[2 * k + 1] + 1];
      }
    for (std::size_t i = 0; i < n_ids; ++i)
      pend_begin[i + 1] += pend_begin[i];
    pend_other.resize(2 * m);
    pend_spring.resize(2 * m);
    std::vector<std::uint32_t> fill(pend_begin.begin(), pend_begin.end() - 1);
    for (std::size_t k = 0; k < m; ++k)
      {
        const auto a = ids[2 * k], b = ids[2 * k + 1];
        pend_other[fill[a]]    = b;
        pend_spring[fill[a]++] = springs[k];
        pend_other[fill[b]]    = a;
        pend_spring[fill[b]++] = -springs[k];
      }
    have_pending = true;
  }

  void
  ContactSprings::by_id(const Particles &p, const std::vector<std::uint32_t> &begin,
                        const std::vector<std::uint32_t> &neighbour,
                        std::vector<std::uint32_t> &ids, std::vector<Vec3> &springs) const
  {
    ids.clear();
    springs.clear();
    if (begin.size() != p.size() + 1)
      return;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::uint32_t s = begin[i]; s < begin[i + 1]; ++s)
        {
          const Vec3 &h = per_pair[s];
          if (h.x != 0 || h.y != 0 || h.z != 0)
            {
              ids.push_back(p.id[i]);
              ids.push_back(p.id[neighbour[s]]);
              springs.push_back(h);
            }
        }
  }

  void
  ContactSprings::set_pending(const std::vector<std::uint32_t> &ids,
                              const std::vector<Vec3>          &springs)
  {
    std::uint32_t n_ids = 0;
    for (auto i : ids)
      n_ids = std::max(n_ids, i + 1);
    index(n_ids, ids, springs);
  }

  void
  ContactSprings::keep(const Particles &p, const std::vector<std::uint32_t> &begin,
                       const std::vector<std::uint32_t> &neighbour)
  {
    if (have_pending)
      return;
    std::vector<std::uint32_t> ids;
    std::vector<Vec3>          springs;
    by_id(p, begin, neighbour, ids, springs);
    index(p.size(), ids, springs);
  }

  void
  ContactSprings::install(const Particles &p, const std::vector<std::uint32_t> &begin,
                          const std::vector<std::uint32_t> &neighbour, long b, long e)
  {
    std::fill(per_pair.begin() + begin[b], per_pair.begin() + begin[e], Vec3{});
    for (long i = b; i < e; ++i)
      {
        const std::uint32_t a = p.id[i];
        if (a + 1 < pend_begin.size() && pend_begin[a] != pend_begin[a + 1])
          for (std::uint32_t t = begin[i]; t < begin[i + 1]; ++t)
            {
              const std::uint32_t bj = p.id[neighbour[t]];
              for (std::uint32_t q = pend_begin[a]; q < pend_begin[a + 1]; ++q)
                if (pend_other[q] == bj)
                  {
                    per_pair[t] = pend_spring[q];
                    break;
                  }
            }
      }
  }

  void
  ContactSprings::installed()
  {
    have_pending = false;
    pend_begin.clear();
    pend_other.clear();
    pend_spring.clear();
  }
} // namespace cocoa::dem
