#include "dem/neighbour_list.h"

#include "common/error.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cocoa::dem
{
  NeighbourList::NeighbourList(double skin, double max_radius)
    : skin_(skin)
    , cell_(2 * max_radius + skin)
  {}

  bool
  NeighbourList::needs_rebuild(const Particles &p) const
  {
    if (x_at_build.size() != p.size())
      return true;
    const double limit2 = 0.25 * skin_ * skin_;
    const auto   n      = static_cast<long>(p.size());
    int          moved  = 0;
#pragma omp parallel for reduction(| : moved) schedule(static)
    for (long i = 0; i < n; ++i)
      {
        const double dx = p.xr[i].x - x_at_build[i].x;
        const double dy = p.xr[i].y - x_at_build[i].y;
        const double dz = p.xr[i].z - x_at_build[i].z;
        moved |= (dx * dx + dy * dy + dz * dz > limit2);
      }
    return moved != 0;
  }

  void
  NeighbourList::index_springs(std::size_t                       n_ids,
                               const std::vector<std::uint32_t> &ids,
                               const std::vector<Vec3> &         springs)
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
  NeighbourList::springs_by_id(const Particles &           p,
                               std::vector<std::uint32_t> &ids,
                               std::vector<Vec3> &         springs) const
  {
    ids.clear();
    springs.clear();
    if (begin.size() != p.size() + 1)
      return;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::uint32_t s = begin[i]; s < begin[i + 1]; ++s)
        {
          const Vec3 &h = history[s];
          if (h.x != 0 || h.y != 0 || h.z != 0)
            {
              ids.push_back(p.id[i]);
              ids.push_back(p.id[neighbour[s]]);
              springs.push_back(h);
            }
        }
  }

  void
  NeighbourList::set_pending_springs(const std::vector<std::uint32_t> &ids,
                                     const std::vector<Vec3> &springs)
  {
    std::uint32_t n_ids = 0;
    for (auto i : ids)
      n_ids = std::max(n_ids, i + 1);
    index_springs(n_ids, ids, springs);
  }

  void
  NeighbourList::build(Particles &p, const Domain &d)
  {
    const std::size_t n = p.size();
    // 1. Keep the springs of the current list, by grain number.
    if (!have_pending)
      {
        std::vector<std::uint32_t> ids;
        std::vector<Vec3>          springs;
        springs_by_id(p, ids, springs);
        index_springs(n, ids, springs);
      }

    // 2. Wrap periodic positions and find the cell of every active grain.
    //    A box's grid spans its footprint; an open domain's grid spans the
    //    bounding box of the grains that are not ballistic.
    double lo0 = 1e300, lo1 = 1e300, lo2 = 1e300, hi0 = -1e300, hi1 = -1e300, hi2 = -1e300;
    const long nl = static_cast<long>(n);
#pragma omp parallel for schedule(static) reduction(min : lo0, lo1, lo2) \
  reduction(max : hi0, hi1, hi2)
    for (long i = 0; i < nl; ++i)
      {
        auto &x = p.xr[i];
        if (d.periodic)
          {
            x.x -= d.lx * std::floor(x.x / d.lx);
            x.y -= d.ly * std::floor(x.y / d.ly);
            if (x.x >= d.lx)
              x.x = 0;
            if (x.y >= d.ly)
              x.y = 0;
          }
        if (p.state[i] != GrainState::ballistic)
          {
            lo0 = std::min(lo0, x.x), hi0 = std::max(hi0, x.x);
            lo1 = std::min(lo1, x.y), hi1 = std::max(hi1, x.y);
            lo2 = std::min(lo2, x.z), hi2 = std::max(hi2, x.z);
          }
      }
    double lo[3] = {lo0, lo1, lo2}, hi[3] = {hi0, hi1, hi2};
    for (int k = 0; k < 3; ++k)
      if (lo[k] > hi[k])
        lo[k] = hi[k] = 0;
    const double x0 = d.open ? lo[0] : 0, y0 = d.open ? lo[1] : 0, zmin = lo[2];
    auto cells = [&](double extent) {
      return static_cast<int>(std::floor(extent / cell_)) + 1;
    };
    const int nx = d.open ? cells(hi[0] - lo[0]) :
                            std::max(1, static_cast<int>(std::floor(d.lx / cell_)));
    const int ny = d.open ? cells(hi[1] - lo[1]) :
                            std::max(1, static_cast<int>(std::floor(d.ly / cell_)));
    if (d.periodic && (nx < 3 || ny < 3))
      throw InputError("A periodic box needs at least 3 neighbour cells "
                       "across (side >= 3 (2 r_max + skin)).");
    const double hx = d.open ? cell_ : d.lx / nx, hy = d.open ? cell_ : d.ly / ny;
    const int    nz = cells(hi[2] - lo[2]);
    const std::size_t n_cells = static_cast<std::size_t>(nx) * ny * nz;
    std::vector<std::uint32_t> cell_of(n);
    auto clampi = [](int v, int hi) { return v < 0 ? 0 : (v >= hi ? hi - 1 : v); };
#pragma omp parallel for schedule(static)
    for (long i = 0; i < nl; ++i)
      {
        if (p.state[i] == GrainState::ballistic)
          {
            cell_of[i] = static_cast<std::uint32_t>(n_cells);
            continue;
          }
        const auto &x  = p.xr[i];
        const int   ix = clampi(static_cast<int>(std::floor((x.x - x0) / hx)), nx);
        const int   iy = clampi(static_cast<int>(std::floor((x.y - y0) / hy)), ny);
        const int   iz =
          clampi(static_cast<int>(std::floor((x.z - zmin) / cell_)), nz);
        cell_of[i] = static_cast<std::uint32_t>((iz * ny + iy) * nx + ix);
      }

    // 3. Counting sort by cell (stable: ties keep their order).
    std::vector<std::uint32_t> cell_start(n_cells + 2, 0);
    for (std::size_t i = 0; i < n; ++i)
      ++cell_start[cell_of[i] + 1];
    for (std::size_t c = 0; c <= n_cells; ++c)
      cell_start[c + 1] += cell_start[c];
    std::vector<std::uint32_t> perm(n);
    {
      std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        perm[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
    }
    p.permute(perm);
    layer_begin.resize(nz + 1);
    for (int k = 0; k <= nz; ++k)
      layer_begin[k] = cell_start[static_cast<std::size_t>(k) * nx * ny];
    // Work units: blocks of y-rows per layer, an even number of blocks when
    // rows wrap around (so that blocks 0 and n_b - 1 differ in parity). Two
    // rows per block suffice for the colouring; longer blocks keep the sweep
    // through memory long (whole layers ran 2-3 % faster on one thread than
    // blocks of 2 rows on the 22,000-grain box; 8 rows is a compromise with
    // load balance, not measured on its own).
    constexpr int rows = 8;
    const int     n_b  = d.periodic ? (ny >= 2 * rows ? 2 * (ny / (2 * rows)) : 1) :
                                      std::max(1, ny / rows);
    units.clear();
    for (int c = 0; c < 4; ++c)
      {
        colour_begin[c] = static_cast<std::uint32_t>(units.size());
        for (int k = c / 2; k < nz; k += 2)
          for (int b = c % 2; b < n_b; b += 2)
            {
              const std::size_t y_b = static_cast<std::size_t>(b) * ny / n_b,
                                y_e = static_cast<std::size_t>(b + 1) * ny / n_b;
              const std::size_t row = static_cast<std::size_t>(k) * ny;
              const std::uint32_t first = cell_start[(row + y_b) * nx],
                                  last  = cell_start[(row + y_e) * nx];
              if (last > first)
                units.emplace_back(first, last);
            }
      }
    colour_begin[4] = static_cast<std::uint32_t>(units.size());

    // 4. The half list: pairs (i, j > i) closer than r_i + r_j + skin, except
    //    pairs of two glued grains (they never move relative to each other).
    const std::size_t n_active = layer_begin.back();
    const double      ilx = 1 / d.lx, ily = 1 / d.ly;
    auto visit = [&](std::size_t i, auto &&emit) {
      const auto &xi = p.xr[i];
      const int ix = clampi(static_cast<int>(std::floor((xi.x - x0) / hx)), nx);
      const int iy = clampi(static_cast<int>(std::floor((xi.y - y0) / hy)), ny);
      const int iz =
        clampi(static_cast<int>(std::floor((xi.z - zmin) / cell_)), nz);
      const bool glued_i = p.state[i] == GrainState::glued;
      for (int dz = 0; dz <= 1; ++dz) // j > i lies in this layer or above
        {
          const int jz = iz + dz;
          if (jz >= nz)
            continue;
          for (int dy = -1; dy <= 1; ++dy)
            {
              int jy = iy + dy;
              if (d.periodic)
                jy = (jy + ny) % ny;
              else if (jy < 0 || jy >= ny)
                continue;
              for (int dx = -1; dx <= 1; ++dx)
                {
                  int jx = ix + dx;
                  if (d.periodic)
                    jx = (jx + nx) % nx;
                  else if (jx < 0 || jx >= nx)
                    continue;
                  const std::size_t cj =
                    (static_cast<std::size_t>(jz) * ny + jy) * nx + jx;
                  for (std::uint32_t j = cell_start[cj]; j < cell_start[cj + 1];
                       ++j)
                    {
                      if (j <= i || (glued_i && p.state[j] == GrainState::glued))
                        continue;
                      const auto &xj = p.xr[j];
                      double      ddx = xi.x - xj.x, ddy = xi.y - xj.y;
                      const double ddz = xi.z - xj.z;
                      if (d.periodic)
                        {
                          // (the nearest image; multiplying by 1 / lx can
                          // pick another image than dividing only where
                          // ddx / lx is within round-off of 1/2, and there
                          // both images are half a box, more than 1.5 cells,
                          // away: the list is the same)
                          ddx -= d.lx * std::nearbyint(ddx * ilx);
                          ddy -= d.ly * std::nearbyint(ddy * ily);
                        }
                      const double cut = xi.r + xj.r + skin_;
                      if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut)
                        emit(j);
                    }
                }
            }
        }
    };
    // One visit of the cells per grain: each thread lists the neighbours of
    // its own contiguous share of the grains in a buffer of its own, then
    // copies it to its place in the list once the counts are summed.
    const long na = static_cast<long>(n_active);
    begin.assign(n + 1, 0);
    found.resize(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
    {
      const long nt = omp_get_num_threads(), id = omp_get_thread_num();
      const long b = na * id / nt, e = na * (id + 1) / nt;
      auto &     mine = found[id];
      mine.clear();
      for (long i = b; i < e; ++i)
        {
          const std::size_t s0 = mine.size();
          visit(static_cast<std::size_t>(i),
                [&](std::uint32_t j) { mine.push_back(j); });
          // Sorted neighbours: the pair order does not depend on the cell
          // visiting order, and memory access goes forward.
          std::sort(mine.begin() + s0, mine.end());
          begin[i + 1] = static_cast<std::uint32_t>(mine.size() - s0);
        }
#pragma omp barrier
#pragma omp single
      {
        for (std::size_t i = 0; i < n; ++i)
          begin[i + 1] += begin[i];
        neighbour.resize(begin[n]);
        owner.resize(begin[n]);
        history.assign(begin[n], Vec3{});
        unit_contacts.resize(units.size());
        for (std::size_t u = 0; u < units.size(); ++u)
          unit_contacts[u] = (begin[units[u].second] - begin[units[u].first]) / 2;
      }
      std::copy(mine.begin(), mine.end(), neighbour.begin() + begin[b]);
      for (long i = b; i < e; ++i)
        std::fill(owner.begin() + begin[i], owner.begin() + begin[i + 1],
                  static_cast<std::uint32_t>(i));
      // Install the springs carried over from the previous list.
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
                      history[t] = pend_spring[q];
                      break;
                    }
              }
        }
    }
    have_pending = false;
    pend_begin.clear();
    pend_other.clear();
    pend_spring.clear();

    x_at_build.resize(n);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < nl; ++i)
      x_at_build[i] = {p.xr[i].x, p.xr[i].y, p.xr[i].z};
    ++builds;
  }

  std::pair<std::size_t, std::size_t>
  NeighbourList::share(std::size_t n, int nt, int id) const
  {
    auto cut = [&](int t) -> std::size_t {
      if (t <= 0)
        return 0;
      if (t >= nt)
        return n;
      if (layer_begin.empty() || layer_begin.back() > n)
        return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
      const std::size_t target = static_cast<std::size_t>(layer_begin.back()) *
                                 static_cast<std::size_t>(t) /
                                 static_cast<std::size_t>(nt);
      return *std::lower_bound(layer_begin.begin(), layer_begin.end(), target);
    };
    return {cut(id), cut(id + 1)};
  }
} // namespace cocoa::dem
