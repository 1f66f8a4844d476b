#include "dem/gravity_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace cocoa::dem
{
  namespace
  {
    constexpr int           key_bits = 21; // per dimension: 63-bit keys
    constexpr std::uint64_t key_max  = (1ULL << key_bits) - 1;

    /// Spread the 21 low bits of @p v to every third bit.
    std::uint64_t
    spread(std::uint64_t v)
    {
      v &= key_max;
      v = (v | v << 32) & 0x1f00000000ffffULL;
      v = (v | v << 16) & 0x1f0000ff0000ffULL;
      v = (v | v << 8) & 0x100f00f00f00f00fULL;
      v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
      v = (v | v << 2) & 0x1249249249249249ULL;
      return v;
    }
  } // namespace

  GravityTree::GravityTree(double G, double theta, unsigned int leaf_size)
    : G(G)
    , theta(theta)
    , leaf_size(std::max(1U, leaf_size))
  {}

  void
  GravityTree::build(const std::vector<PositionRadius> &x, const std::vector<double> &mass,
                     const std::vector<std::uint32_t> &id)
  {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const auto &p : x)
      {
        lo[0] = std::min(lo[0], p.x), hi[0] = std::max(hi[0], p.x);
        lo[1] = std::min(lo[1], p.y), hi[1] = std::max(hi[1], p.y);
        lo[2] = std::min(lo[2], p.z), hi[2] = std::max(hi[2], p.z);
      }
    double side                           = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    side                                  = side > 0 ? side * (1 + 1e-9) : 1.0;
    const std::vector<std::uint64_t> keys = sort_by_key(x, mass, id, lo, side);
    refine(keys, lo, side);
  }

  inline std::vector<std::uint64_t>
  GravityTree::sort_by_key(const std::vector<PositionRadius> &x, const std::vector<double> &mass,
                           const std::vector<std::uint32_t> &id, const double lo[3], double side)
  {
    const std::size_t n     = x.size();
    const double      scale = (key_max + 1) / side;

    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        auto q = [&](double v, double l) {
          const double s = std::floor((v - l) * scale);
          return static_cast<std::uint64_t>(std::clamp(s, 0.0, double(key_max)));
        };
        const std::uint64_t k =
          spread(q(x[i].x, lo[0])) | spread(q(x[i].y, lo[1])) << 1 | spread(q(x[i].z, lo[2])) << 2;
        keyed[i] = {k, static_cast<std::uint32_t>(i)};
      }
    std::sort(keyed.begin(), keyed.end(), [&](const auto &a, const auto &b) {
      return a.first != b.first ? a.first < b.first : id[a.second] < id[b.second];
    });
    order.resize(n);
    sx.resize(n), sy.resize(n), sz.resize(n), sm.resize(n);
    std::vector<std::uint64_t> keys(n);
    for (std::size_t k = 0; k < n; ++k)
      {
        const std::uint32_t i = keyed[k].second;
        order[k]              = i;
        keys[k]               = keyed[k].first;
        sx[k] = x[i].x, sy[k] = x[i].y, sz[k] = x[i].z, sm[k] = mass[i];
      }
    return keys;
  }

  inline void
  GravityTree::refine(const std::vector<std::uint64_t> &keys, const double lo[3], double side)
  {
    nodes.clear();
    leaves.clear();
    nodes.reserve(2 * keys.size() / leaf_size + 16);
    // Depth-first: the children of a node are appended together, so they
    // are contiguous, then each is refined in turn.
    nodes.push_back({});
    nodes[0].begin = 0, nodes[0].end = static_cast<std::uint32_t>(keys.size());
    fill(nodes[0], lo[0], lo[1], lo[2], side);
    std::vector<Todo> stack{{0, 0, {lo[0], lo[1], lo[2]}}};
    while (!stack.empty())
      {
        const Todo t = stack.back();
        stack.pop_back();
        Node &d = nodes[t.node];
        if (d.end - d.begin <= leaf_size || t.level >= key_bits)
          {
            d.first_child = 0, d.n_children = 0;
            leaves.push_back(t.node);
            continue;
          }
        Todo               kids[8];
        const std::uint8_t count = split(t, keys, kids);
        for (int c = count - 1; c >= 0; --c)
          stack.push_back(kids[c]);
      }
  }

  inline std::uint8_t
  GravityTree::split(const Todo &t, const std::vector<std::uint64_t> &keys, Todo *kids)
  {
    const int           shift = 3 * (key_bits - 1 - t.level);
    const double        hs    = 0.5 * nodes[t.node].side;
    const auto          first = static_cast<std::uint32_t>(nodes.size());
    std::uint32_t       b     = nodes[t.node].begin;
    const std::uint32_t e     = nodes[t.node].end;
    std::uint8_t        count = 0;
    while (b < e)
      {
        const unsigned oct = (keys[b] >> shift) & 7;
        std::uint32_t  k   = b;
        while (k < e && ((keys[k] >> shift) & 7) == oct)
          ++k;
        Node c{};
        c.begin = b, c.end = k;
        const double c0 = t.c[0] + (oct & 1 ? hs : 0), c1 = t.c[1] + (oct & 2 ? hs : 0),
                     c2 = t.c[2] + (oct & 4 ? hs : 0);
        fill(c, c0, c1, c2, hs);
        kids[count] = {static_cast<std::uint32_t>(first + count), t.level + 1, {c0, c1, c2}};
        nodes.push_back(c);
        ++count;
        b = k;
      }
    nodes[t.node].first_child = first;
    nodes[t.node].n_children  = count;
    return count;
  }

  inline void
  GravityTree::fill(Node &d, double c0, double c1, double c2, double s) const
  {
    // Every particle lies in about log8(N) nodes.
    d.side   = s;
    double m = 0, mx = 0, my = 0, mz = 0;
    d.lo[0] = d.lo[1] = d.lo[2] = 1e300;
    d.hi[0] = d.hi[1] = d.hi[2] = -1e300;
    for (std::uint32_t k = d.begin; k < d.end; ++k)
      {
        m += sm[k], mx += sm[k] * sx[k], my += sm[k] * sy[k], mz += sm[k] * sz[k];
        d.lo[0] = std::min(d.lo[0], sx[k]), d.hi[0] = std::max(d.hi[0], sx[k]);
        d.lo[1] = std::min(d.lo[1], sy[k]), d.hi[1] = std::max(d.hi[1], sy[k]);
        d.lo[2] = std::min(d.lo[2], sz[k]), d.hi[2] = std::max(d.hi[2], sz[k]);
      }
    d.mass = m;
    d.cx = mx / m, d.cy = my / m, d.cz = mz / m;
    for (double &v : d.q)
      v = 0;
    for (std::uint32_t k = d.begin; k < d.end; ++k)
      {
        const double ax = sx[k] - d.cx, ay = sy[k] - d.cy, az = sz[k] - d.cz;
        const double r2 = ax * ax + ay * ay + az * az, w = sm[k];
        d.q[0] += w * (3 * ax * ax - r2);
        d.q[1] += w * (3 * ay * ay - r2);
        d.q[2] += w * (3 * az * az - r2);
        d.q[3] += w * 3 * ax * ay;
        d.q[4] += w * 3 * ax * az;
        d.q[5] += w * 3 * ay * az;
      }
    const double gx = d.cx - (c0 + 0.5 * s), gy = d.cy - (c1 + 0.5 * s), gz = d.cz - (c2 + 0.5 * s);
    const double delta = std::sqrt(gx * gx + gy * gy + gz * gz);
    d.open_r2          = theta > 0 ? (s / theta + delta) * (s / theta + delta) :
                                     std::numeric_limits<double>::infinity();
  }

  inline void
  GravityTree::interaction_list(const Node &leaf, std::vector<std::uint32_t> &far,
                                std::vector<std::uint32_t> &near,
                                std::vector<std::uint32_t> &stack) const
  {
    far.clear(), near.clear(), stack.assign(1, 0);
    while (!stack.empty())
      {
        const std::uint32_t k = stack.back();
        stack.pop_back();
        const Node &d = nodes[k];
        // Squared distance from the leaf's box to the node's centre of mass.
        auto gap = [](double c, double a, double b) {
          return c < a ? a - c : (c > b ? c - b : 0.0);
        };
        const double ex = gap(d.cx, leaf.lo[0], leaf.hi[0]), ey = gap(d.cy, leaf.lo[1], leaf.hi[1]),
                     ez = gap(d.cz, leaf.lo[2], leaf.hi[2]);
        if (ex * ex + ey * ey + ez * ez > d.open_r2)
          far.push_back(k);
        else if (d.n_children == 0)
          near.push_back(k);
        else
          for (int c = d.n_children - 1; c >= 0; --c)
            stack.push_back(d.first_child + c);
      }
  }

  inline void
  GravityTree::add_far(const Node &d, double xi, double yi, double zi, FieldSum &f)
  {
    const double  rx = xi - d.cx, ry = yi - d.cy, rz = zi - d.cz;
    const double  r2  = rx * rx + ry * ry + rz * rz;
    const double  ir2 = 1 / r2, ir = std::sqrt(ir2);
    const double  ir3 = ir * ir2, ir5 = ir3 * ir2;
    const double *q   = d.q;
    const double  qx  = q[0] * rx + q[3] * ry + q[4] * rz;
    const double  qy  = q[3] * rx + q[1] * ry + q[5] * rz;
    const double  qz  = q[4] * rx + q[5] * ry + q[2] * rz;
    const double  rqr = rx * qx + ry * qy + rz * qz;
    // a = -G M r / r^3 + G (Q r / r^5 - 5/2 (r.Q.r) r / r^7)
    const double c = -d.mass * ir3 - 2.5 * rqr * ir5 * ir2;
    f.ax += c * rx + qx * ir5;
    f.ay += c * ry + qy * ir5;
    f.az += c * rz + qz * ir5;
    f.phi -= d.mass * ir + 0.5 * rqr * ir5;
  }

  inline void
  GravityTree::add_near(const Node &d, std::uint32_t i, double xi, double yi, double zi,
                        FieldSum &f) const
  {
    for (std::uint32_t j = d.begin; j < d.end; ++j)
      {
        if (j == i)
          continue;
        const double rx = xi - sx[j], ry = yi - sy[j], rz = zi - sz[j];
        const double r2 = rx * rx + ry * ry + rz * rz;
        if (r2 == 0)
          continue;
        const double ir = 1 / std::sqrt(r2), ir3 = ir * ir * ir;
        f.ax -= sm[j] * ir3 * rx;
        f.ay -= sm[j] * ir3 * ry;
        f.az -= sm[j] * ir3 * rz;
        f.phi -= sm[j] * ir;
      }
  }

  void
  GravityTree::evaluate(const std::vector<PositionRadius> &x, const std::vector<double> &mass,
                        const std::vector<std::uint32_t> &id, std::vector<Vec3> &acc,
                        std::vector<double> *potential)
  {
    const std::size_t n = x.size();
    acc.assign(n, Vec3{});
    if (potential)
      potential->assign(n, 0.0);
    if (n == 0)
      return;
    build(x, mass, id);
    const long   n_leaves = static_cast<long>(leaves.size());
    double       total    = 0;
    const double g        = G;
#pragma omp parallel reduction(+ : total)
    {
      std::vector<std::uint32_t> far, near, stack;
#pragma omp for schedule(dynamic, 4)
      for (long l = 0; l < n_leaves; ++l)
        {
          const Node &leaf = nodes[leaves[l]];
          interaction_list(leaf, far, near, stack);
          for (std::uint32_t i = leaf.begin; i < leaf.end; ++i)
            {
              const double xi = sx[i], yi = sy[i], zi = sz[i];
              FieldSum     f;
              for (const std::uint32_t k : far)
                add_far(nodes[k], xi, yi, zi, f);
              std::size_t pairs = 0;
              for (const std::uint32_t k : near)
                {
                  add_near(nodes[k], i, xi, yi, zi, f);
                  pairs += nodes[k].end - nodes[k].begin;
                }
              total += double(far.size() + pairs);
              const std::uint32_t p = order[i];
              acc[p]                = {g * f.ax, g * f.ay, g * f.az};
              if (potential)
                (*potential)[p] = g * f.phi;
            }
        }
    }
    interactions = total / double(n);
  }

  void
  direct_gravity(const std::vector<PositionRadius> &x, const std::vector<double> &mass, double G,
                 std::vector<Vec3> &acc, std::vector<double> *potential)
  {
    const long n = static_cast<long>(x.size());
    acc.assign(n, Vec3{});
    if (potential)
      potential->assign(n, 0.0);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i)
      {
        double ax = 0, ay = 0, az = 0, phi = 0;
        for (long j = 0; j < n; ++j)
          {
            if (j == i)
              continue;
            const double rx = x[i].x - x[j].x, ry = x[i].y - x[j].y, rz = x[i].z - x[j].z;
            const double ir = 1 / std::sqrt(rx * rx + ry * ry + rz * rz);
            const double c  = mass[j] * ir * ir * ir;
            ax -= c * rx, ay -= c * ry, az -= c * rz;
            phi -= mass[j] * ir;
          }
        acc[i] = {G * ax, G * ay, G * az};
        if (potential)
          (*potential)[i] = G * phi;
      }
  }
} // namespace cocoa::dem
