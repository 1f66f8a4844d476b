#include "dem/particles.h"

#include <cmath>

namespace cocoa::dem
{
  namespace
  {
    template <class T>
    void
    apply(std::vector<T> &a, const std::vector<std::uint32_t> &perm,
          std::size_t stride = 1)
    {
      if (a.empty())
        return;
      std::vector<T> b(a.size());
      const long     n = static_cast<long>(perm.size());
#pragma omp parallel for schedule(static)
      for (long k = 0; k < n; ++k)
        for (std::size_t s = 0; s < stride; ++s)
          b[k * stride + s] = a[perm[k] * stride + s];
      a.swap(b);
    }
  } // namespace

  void
  Particles::add(const Vec3 &x, double radius, double density)
  {
    const double m = density * 4.0 / 3.0 * M_PI * radius * radius * radius;
    xr.push_back({x.x, x.y, x.z, radius});
    v.push_back({});
    w.push_back({});
    f.push_back({});
    t.push_back({});
    mass.push_back(m);
    inv_mass.push_back(1 / m);
    inv_inertia.push_back(1 / (0.4 * m * radius * radius));
    id.push_back(static_cast<std::uint32_t>(id.size()));
    state.push_back(GrainState::free);
    anchor.push_back(x);
    contacts.push_back(0);
    launched.push_back(0);
    takeoff.push_back({});
    for (unsigned int k = 0; k < n_walls; ++k)
      wall_history.push_back({});
    if (!field.empty())
      field.push_back({});
  }

  void
  Particles::set_wall_count(unsigned int n)
  {
    n_walls = n;
    wall_history.assign(size() * n, Vec3{});
  }

  void
  Particles::permute(const std::vector<std::uint32_t> &perm)
  {
    apply(xr, perm);
    apply(v, perm);
    apply(w, perm);
    apply(f, perm);
    apply(t, perm);
    apply(mass, perm);
    apply(inv_mass, perm);
    apply(inv_inertia, perm);
    apply(id, perm);
    apply(state, perm);
    apply(anchor, perm);
    apply(contacts, perm);
    apply(launched, perm);
    apply(takeoff, perm);
    apply(wall_history, perm, n_walls);
    apply(field, perm);
  }

  std::size_t
  Particles::memory_bytes() const
  {
    auto b = [](const auto &a) { return a.capacity() * sizeof(a[0]); };
    return b(xr) + b(v) + b(w) + b(f) + b(t) + b(mass) + b(inv_mass) +
           b(inv_inertia) + b(id) + b(state) + b(anchor) + b(contacts) +
           b(launched) + b(takeoff) + b(wall_history) + b(field);
  }

  double
  Particles::kinetic_energy() const
  {
    double e = 0;
    for (std::size_t i = 0; i < size(); ++i)
      if (state[i] != GrainState::glued)
        e += 0.5 * mass[i] * dot(v[i], v[i]) +
             0.5 / inv_inertia[i] * dot(w[i], w[i]);
    return e;
  }
} // namespace cocoa::dem
