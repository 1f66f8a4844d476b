#include "dem/neighbour_list.h"

#include "common/error.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace cocoa::dem
{
  NeighbourList::NeighbourList(double skin, double max_radius)
    : skin_(skin)
    , cell_(2 * max_radius + skin)
  {}

  bool
  NeighbourList::set_reach(double gap)
  {
    if (!(gap >= 0 && gap < skin_))
      throw InputError("A cohesion cutoff gap of " + std::to_string(gap) +
                       " m needs a neighbour-list skin larger than it (skin " +
                       std::to_string(skin_) + " m).");
    const bool changed = gap != reach_;
    reach_             = gap;
    return changed;
  }

  bool
  NeighbourList::needs_rebuild(const Particles &p) const
  {
    if (x_at_build.size() != p.size())
      return true;
    const double limit2 = move_limit2();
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
  NeighbourList::build(Particles &p, const Domain &d)
  {
    const std::size_t n = p.size();
    // 1. Keep the springs of the current list, by grain number.
    springs.keep(p, begin, neighbour);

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
    // Work units of the grid (PairSchedule).
    const std::size_t units_before = schedule.units.size();
    schedule.make_units(cell_start, nx, ny, nz, d.periodic);

    // 4. The half list: pairs (i, j > i) closer than r_i + r_j + skin, except
    //    pairs of two glued grains (they never move relative to each other).
    const std::size_t n_active = layer_begin.back();
    const double      ilx = 1 / d.lx, ily = 1 / d.ly;
    // The neighbour cells of cell c that can hold a j > i for a grain i of
    // c, in increasing order: in c's layer only c and the cells after it
    // (the grains of a cell come after those of every lower cell), all nine
    // in the layer above. Grains then come out in increasing order.
    auto neighbour_cells = [&](std::size_t c, std::size_t *out) {
      const int ix = static_cast<int>(c % nx), iy = static_cast<int>((c / nx) % ny),
                iz = static_cast<int>(c / (static_cast<std::size_t>(nx) * ny));
      int m = 0;
      for (int dz = 0; dz <= 1; ++dz)
        {
          const int jz = iz + dz;
          if (jz >= nz)
            continue;
          for (int dy = -1; dy <= 1; ++dy)
            {
              int jy = iy + dy;
              if (d.periodic)
                jy += jy < 0 ? ny : (jy >= ny ? -ny : 0);
              else if (jy < 0 || jy >= ny)
                continue;
              for (int dx = -1; dx <= 1; ++dx)
                {
                  int jx = ix + dx;
                  if (d.periodic)
                    jx += jx < 0 ? nx : (jx >= nx ? -nx : 0);
                  else if (jx < 0 || jx >= nx)
                    continue;
                  const std::size_t cj =
                    (static_cast<std::size_t>(jz) * ny + jy) * nx + jx;
                  if (dz > 0 || cj >= c)
                    out[m++] = cj;
                }
            }
        }
      std::sort(out, out + m); // (a periodic grid has >= 3 cells across: no repeats)
      return m;
    };
    // One visit of the neighbour cells per cell: each thread lists the
    // neighbours of its own contiguous run of cells in a buffer of its own,
    // then copies it to its place in the list once the counts are summed.
    const std::size_t na = n_active;
    begin.assign(n + 1, 0);
    found.resize(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
    {
      const std::size_t nt = omp_get_num_threads(), id = omp_get_thread_num();
      // cells [cb, ce): about equal numbers of grains
      auto first_cell = [&](std::size_t t) -> std::size_t {
        if (t >= nt)
          return n_cells;
        return std::lower_bound(cell_start.begin(), cell_start.begin() + n_cells,
                                static_cast<std::uint32_t>(na * t / nt)) -
               cell_start.begin();
      };
      const std::size_t cb = first_cell(id), ce = first_cell(id + 1);
      const long        b = cell_start[cb], e = cell_start[ce];
      auto &            mine = found[id];
      std::size_t       used = 0;
      std::size_t       cells[18];
      for (std::size_t c = cb; c < ce; ++c)
        {
          const std::uint32_t g0 = cell_start[c], g1 = cell_start[c + 1];
          if (g0 == g1)
            continue;
          const int   m    = neighbour_cells(c, cells);
          std::size_t cand = 0;
          for (int q = 0; q < m; ++q)
            cand += cell_start[cells[q] + 1] - cell_start[cells[q]];
          // room for every candidate of the cell (mostly unused: the
          // buffer grows by 1/8, so it stays close to the list's size)
          const std::size_t need = used + (g1 - g0) * cand;
          if (mine.size() < need)
            {
              if (mine.capacity() < need)
                mine.reserve(need + need / 8);
              mine.resize(need);
            }
          std::uint32_t *out = mine.data();
          for (std::uint32_t i = g0; i < g1; ++i)
            {
              const std::size_t s0      = used;
              const auto &      xi      = p.xr[i];
              const bool        glued_i = p.state[i] == GrainState::glued;
              for (int q = 0; q < m; ++q)
                {
                  const std::size_t cj = cells[q];
                  for (std::uint32_t j = cj == c ? i + 1 : cell_start[cj];
                       j < cell_start[cj + 1]; ++j)
                    {
                      const auto &xj  = p.xr[j];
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
                      // no branch on the outcome (it goes either way)
                      out[used] = j;
                      used += (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) &
                              !(glued_i & (p.state[j] == GrainState::glued));
                    }
                }
              begin[i + 1] = static_cast<std::uint32_t>(used - s0);
            }
        }
      mine.resize(used);
#pragma omp barrier
#pragma omp single
      {
        for (std::size_t i = 0; i < n; ++i)
          begin[i + 1] += begin[i];
        // (grown by a sixteenth when too small: resize() alone doubles)
        auto fit = [m = begin[n]](auto &v) {
          if (v.capacity() < m)
            v.reserve(m + m / 16);
          v.resize(m);
        };
        fit(neighbour);
        fit(owner);
        fit(springs.per_pair); // (zeroed by each thread below)
        // The units' costs carry over when the grid has the same units
        // (they cover about the same grains); otherwise back to the model.
        schedule.reset(begin, units_before);
      }
      std::copy(mine.begin(), mine.end(), neighbour.begin() + begin[b]);
      for (long i = b; i < e; ++i)
        std::fill(owner.begin() + begin[i], owner.begin() + begin[i + 1],
                  static_cast<std::uint32_t>(i));
      // Install the springs carried over from the previous list.
      springs.install(p, begin, neighbour, b, e);
    }
    springs.installed();

    x_at_build.resize(n);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < nl; ++i)
      x_at_build[i] = {p.xr[i].x, p.xr[i].y, p.xr[i].z};
    ++builds;
  }
} // namespace cocoa::dem
