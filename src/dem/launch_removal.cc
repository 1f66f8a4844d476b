#include "dem/launch_removal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace cocoa::dem
{
  namespace
  {
    /// Union-find with path halving; the smaller index becomes the root,
    /// so the partition does not depend on the order of the unions.
    struct Components
    {
      std::vector<std::uint32_t> parent;
      explicit Components(std::size_t n)
        : parent(n)
      {
        std::iota(parent.begin(), parent.end(), 0u);
      }
      std::uint32_t
      find(std::uint32_t i)
      {
        while (parent[i] != i)
          i = parent[i] = parent[parent[i]];
        return i;
      }
      void
      join(std::uint32_t a, std::uint32_t b)
      {
        a = find(a), b = find(b);
        if (a != b)
          parent[std::max(a, b)] = std::min(a, b);
      }
    };

    bool
    counts(const Particles &p, std::size_t i)
    {
      return p.state[i] != GrainState::glued && !(p.launched[i] & launch_flag::removed);
    }

    /// Per component: mass, vertical momentum, lowest centre, top, size,
    /// and whether it touches the floor, a wall or a glued grain.
    struct Component
    {
      double      mass = 0, pz = 0;
      double      z_min        = std::numeric_limits<double>::infinity(); ///< lowest centre
      double      bottom       = std::numeric_limits<double>::infinity(); ///< lowest z - r
      double      top          = -std::numeric_limits<double>::infinity();
      double      fastest_rise = -std::numeric_limits<double>::infinity(); ///< largest v_z
      std::size_t size         = 0;
      bool        attached     = false;
    };

    /// The fastest vertical velocity so far of two different components
    /// (the best, and the best of the others).
    struct TopTwo
    {
      double        v1 = -std::numeric_limits<double>::infinity(), v2 = v1;
      std::uint32_t c1 = std::numeric_limits<std::uint32_t>::max();
      void
      add(double v, std::uint32_t c)
      {
        if (c == c1)
          v1 = std::max(v1, v);
        else if (v > v1)
          v2 = v1, v1 = v, c1 = c;
        else
          v2 = std::max(v2, v);
      }
      double
      other_than(std::uint32_t c) const
      {
        return c == c1 ? v2 : v1;
      }
    };

    /// The grains that count and touch, joined in @p uf (the list holds
    /// every pair that can touch; ballistic grains are not in it and touch
    /// nothing); @p touches_rest[i]: grain i touches a glued one.
    void
    join_contacts(const Particles &p, const NeighbourList &list, const Domain &d, Components &uf,
                  std::vector<char> &touches_rest)
    {
      const std::size_t n = p.size();
      for (std::size_t i = 0; i + 1 < list.begin.size() && i < n; ++i)
        for (std::uint32_t s = list.begin[i]; s < list.begin[i + 1]; ++s)
          {
            const std::uint32_t j = list.neighbour[s];
            const auto         &a = p.xr[i], &b = p.xr[j];
            double              dx = a.x - b.x, dy = a.y - b.y;
            const double        dz = a.z - b.z;
            if (d.periodic)
              {
                dx -= d.lx * std::nearbyint(dx / d.lx);
                dy -= d.ly * std::nearbyint(dy / d.ly);
              }
            const double rr = a.r + b.r;
            if (dx * dx + dy * dy + dz * dz >= rr * rr)
              continue;
            const bool ci = counts(p, i), cj = counts(p, j);
            if (ci && cj)
              uf.join(static_cast<std::uint32_t>(i), j);
            else if (ci && p.state[j] == GrainState::glued)
              touches_rest[i] = 1;
            else if (cj && p.state[i] == GrainState::glued)
              touches_rest[j] = 1;
          }
    }

    /// The components of the grains that count (at their roots in @p comp;
    /// @p root[i]: grain i's), with the floor at height @p h.
    void
    gather_components(const Particles &p, const Domain &d, double h, Components &uf,
                      const std::vector<char> &touches_rest, std::vector<Component> &comp,
                      std::vector<std::uint32_t> &root)
    {
      for (std::size_t i = 0; i < p.size(); ++i)
        {
          if (!counts(p, i))
            continue;
          const auto &x    = p.xr[i];
          bool        wall = x.z - x.r < h;
          if (!d.periodic)
            wall |= x.x - x.r < 0 || x.x + x.r > d.lx || x.y - x.r < 0 || x.y + x.r > d.ly;
          if (d.lid)
            wall |= x.z + x.r > d.lid_height;
          const std::uint32_t c = root[i] = uf.find(static_cast<std::uint32_t>(i));
          Component          &k           = comp[c];
          k.mass += p.mass[i];
          k.pz += p.mass[i] * p.v[i].z;
          k.z_min        = std::min(k.z_min, x.z);
          k.bottom       = std::min(k.bottom, x.z - x.r);
          k.top          = std::max(k.top, x.z + x.r);
          k.fastest_rise = std::max(k.fastest_rise, p.v[i].z);
          k.size += 1;
          k.attached |= wall || touches_rest[i];
        }
    }

    /// leaves[c] for each root c of a component that leaves: free, rising
    /// faster than the floor will (@p floor_rise) and than anything that can
    /// catch it from below (the fastest rise of the grains of other
    /// components whose bottom lies below its top: maxima over the grains
    /// sorted by bottom, kept for the two fastest components), its lowest
    /// centre above @p cut.
    std::vector<char>
    leaving(const Particles &p, const std::vector<Component> &comp,
            const std::vector<std::uint32_t> &root, double floor_rise, double cut)
    {
      const std::size_t          n = p.size();
      std::vector<std::uint32_t> order;
      for (std::size_t i = 0; i < n; ++i)
        if (counts(p, i))
          order.push_back(static_cast<std::uint32_t>(i));
      auto bottom = [&](std::uint32_t i) {
        return p.xr[i].z - p.xr[i].r;
      };
      std::sort(order.begin(), order.end(), [&](auto a, auto b) {
        return bottom(a) != bottom(b) ? bottom(a) < bottom(b) : p.id[a] < p.id[b];
      });
      std::vector<TopTwo> prefix(order.size() + 1);
      for (std::size_t k = 0; k < order.size(); ++k)
        {
          prefix[k + 1] = prefix[k];
          prefix[k + 1].add(p.v[order[k]].z, root[order[k]]);
        }
      std::vector<char> leaves(n, 0);
      for (std::uint32_t c : order)
        {
          if (root[c] != c)
            continue;
          const Component &k = comp[c];
          const double     v = k.mass > 0 ? k.pz / k.mass : 0;
          if (k.attached || !(v > 0) || !(v > floor_rise) || !(k.z_min > cut))
            continue;
          const auto below = static_cast<std::size_t>(
            std::lower_bound(order.begin(), order.end(), k.top,
                             [&](std::uint32_t i, double z) { return bottom(i) < z; }) -
            order.begin());
          if (v > prefix[below].other_than(c))
            leaves[c] = 1;
        }
      return leaves;
    }

    /// The grains of the leaving components made ballistic and flagged
    /// removed; those not recorded yet recorded in @p recorder (a lone
    /// grain with its take-off, else at time @p t); returns their number.
    std::size_t
    remove_leaving(Particles &p, const std::vector<Component> &comp,
                   const std::vector<std::uint32_t> &root, const std::vector<char> &leaves,
                   double t, LaunchRecorder &recorder)
    {
      std::size_t count = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        {
          if (!counts(p, i) || !leaves[root[i]])
            continue;
          std::uint8_t &fl = p.launched[i];
          if (!(fl & launch_flag::recorded))
            {
              const bool     alone = comp[root[i]].size == 1 && p.takeoff[i].t >= 0;
              const Takeoff &k     = p.takeoff[i];
              if (alone)
                recorder.launches.push_back({p.id[i], p.xr[i].r, k.t, k.x, k.v});
              else
                recorder.launches.push_back(
                  {p.id[i], p.xr[i].r, t, {p.xr[i].x, p.xr[i].y, p.xr[i].z}, p.v[i]});
              fl |= launch_flag::recorded;
            }
          fl &= ~launch_flag::fresh;
          fl |= launch_flag::removed;
          p.state[i] = GrainState::ballistic;
          ++count;
        }
      return count;
    }
  } // namespace

  double
  LaunchRemoval::bed_energy(const Particles &p, double floor_velocity)
  {
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (counts(p, i))
        {
          const Vec3 u = {p.v[i].x, p.v[i].y, p.v[i].z - floor_velocity};
          e += 0.5 * p.mass[i] * dot(u, u) + 0.5 / p.inv_inertia[i] * dot(p.w[i], p.w[i]);
        }
    return e;
  }

  std::size_t
  LaunchRemoval::apply(Simulation &sim, LaunchRecorder &recorder, const FloorMotion &floor)
  {
    Particles        &p = sim.grains();
    const std::size_t n = p.size();
    const Domain     &d = sim.config().domain;
    Components        uf(n);
    std::vector<char> touches_rest(n, 0);
    join_contacts(p, sim.neighbours(), d, uf, touches_rest);
    std::vector<Component>     comp(n);
    std::vector<std::uint32_t> root(n);
    gather_components(p, d, sim.floor_height(), uf, touches_rest, comp, root);
    const std::vector<char> leaves = leaving(p, comp, root, floor.fastest_rise_after(sim.time()),
                                             sim.floor_height() + sim.config().launch_height);
    const std::size_t       count  = remove_leaving(p, comp, root, leaves, sim.time(), recorder);
    if (count)
      sim.request_rebuild();
    removed += count;
    return count;
  }

  bool
  LaunchRemoval::finished(const Simulation &sim, const FloorMotion &floor)
  {
    last_energy = bed_energy(sim.grains(), floor.velocity(sim.time()));
    peak_energy = std::max(peak_energy, last_energy);
    return sim.time() >= floor.end_time() && last_energy <= settings.energy_fraction * peak_energy;
  }
} // namespace cocoa::dem
