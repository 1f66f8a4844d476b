#include "dem/checkpoint.h"

#include "common/hdf5_file.h"
#include "common/output_directory.h"
#include "dem/checkpoint_grains.h"

#include <iostream>

namespace cocoa::dem
{
  namespace
  {
    template <class T>
    std::vector<double>
    as_double(const std::vector<T> &a)
    {
      std::vector<double> d(a.size());
      for (std::size_t i = 0; i < a.size(); ++i)
        d[i] = static_cast<double>(a[i]);
      return d;
    }
  } // namespace

  void
  write_checkpoint(const std::string &path, const std::string &run_hash, const Simulation &sim,
                   const QuantileRecorder &q, const LaunchRecorder &l, const SnapshotWriter &s,
                   const LaunchRemoval &r)
  {
    const Particles  &p = sim.grains();
    const std::size_t n = p.size();
    AtomicFile        file(path);
    {
      H5Writer h5(file.temp());
      h5.attribute("run_hash", run_hash);
      h5.attribute("step", static_cast<double>(sim.step()));
      h5.attribute("dt", sim.config().dt);
      h5.attribute("surface", l.surface);
      // (floor-frame energy since issue 19's end criterion: a new name, so
      // that a checkpoint with the box-frame peak of before is not read as one)
      h5.attribute("removal_peak_energy_floor_frame", r.peak_energy);
      h5.attribute("removed", static_cast<double>(r.removed));
      write_grain_motion(h5, p);
      std::vector<double> tk(7 * n);
      for (std::size_t i = 0; i < n; ++i)
        {
          const Takeoff &k     = p.takeoff[i];
          const double   t7[7] = {k.t, k.x.x, k.x.y, k.x.z, k.v.x, k.v.y, k.v.z};
          for (int c = 0; c < 7; ++c)
            tk[7 * i + c] = t7[c];
        }
      h5.write("anchor", flatten(p.anchor), {n, 3}, "m");
      h5.write("takeoff", tk, {n, 7}, "s, m, m/s");
      h5.write("id", as_double(p.id), "-");
      std::vector<int> st(n), la(n), co(n);
      for (std::size_t i = 0; i < n; ++i)
        st[i] = static_cast<int>(p.state[i]), la[i] = p.launched[i], co[i] = p.contacts[i];
      h5.write("state", as_double(st), "-");
      h5.write("launched", as_double(la), "-");
      h5.write("contacts", as_double(co), "-");
      h5.write("wall_history", flatten(p.wall_history), {n, p.n_walls, 3}, "m");
      write_springs(h5, sim);
      std::vector<double> rows;
      for (const auto &r : q.rows)
        rows.insert(rows.end(), r.begin(), r.end());
      h5.write("quantiles", rows, {q.rows.size(), 6}, "-");
      std::vector<double> ld;
      for (const auto &e : l.launches)
        {
          const double row[9] = {double(e.id), e.radius, e.time, e.x.x, e.x.y,
                                 e.x.z,        e.v.x,    e.v.y,  e.v.z};
          ld.insert(ld.end(), row, row + 9);
        }
      h5.write("launches", ld, {l.launches.size(), 9}, "-");
      write_snapshot_times(h5, s.written);
      h5.close();
    }
    file.commit();
  }

  bool
  read_checkpoint(const std::string &path, const std::string &run_hash, double density, RunState &s)
  {
    H5Reader h5(path);
    if (!same_run(h5, run_hash))
      return false;
    s.step    = static_cast<unsigned long>(h5.number_attribute("step"));
    s.dt      = h5.number_attribute("dt");
    s.surface = h5.number_attribute("surface");
    if (h5.has_attribute("removal_peak_energy_floor_frame"))
      s.removal_peak_energy = h5.number_attribute("removal_peak_energy_floor_frame");
    else if (h5.has_attribute("removal_peak_energy"))
      std::cerr << "cocoa-dem: warning: the checkpoint '" << path
                << "' holds the launch removal's peak energy in the box's frame (a "
                   "cocoa of before 2026-12-22); the floor-frame peak restarts from this "
                   "point, so the box can only end later than it would have.\n";
    if (h5.has_attribute("removed"))
      s.removed = static_cast<std::size_t>(h5.number_attribute("removed"));
    const Array       xr = h5.read("xr", 2);
    const std::size_t n  = xr.shape[0];
    const Array       wh = h5.read("wall_history", 3);
    Particles        &p  = s.grains;
    p.set_wall_count(static_cast<unsigned int>(wh.shape[1]));
    for (std::size_t i = 0; i < n; ++i)
      p.add({xr.data[4 * i], xr.data[4 * i + 1], xr.data[4 * i + 2]}, xr.data[4 * i + 3], density);
    read_grain_motion(h5, p);
    p.anchor       = unflatten(h5.read("anchor", 2).data);
    p.wall_history = unflatten(wh.data);
    const Array tk = h5.read("takeoff", 2), id = h5.read("id", 1), st = h5.read("state", 1),
                la = h5.read("launched", 1), co = h5.read("contacts", 1);
    for (std::size_t i = 0; i < n; ++i)
      {
        const double *k = &tk.data[7 * i];
        p.takeoff[i]    = {k[0], {k[1], k[2], k[3]}, {k[4], k[5], k[6]}};
        p.id[i]         = static_cast<std::uint32_t>(id.data[i]);
        p.state[i]      = static_cast<GrainState>(static_cast<int>(st.data[i]));
        p.launched[i]   = static_cast<std::uint8_t>(la.data[i]);
        p.contacts[i]   = static_cast<std::uint16_t>(co.data[i]);
      }
    read_springs(h5, s.spring_ids, s.springs);
    const Array qr = h5.read("quantiles");
    for (std::size_t k = 0; k + 5 < qr.data.size(); k += 6)
      s.quantiles.rows.push_back({{qr.data[k], qr.data[k + 1], qr.data[k + 2], qr.data[k + 3],
                                   qr.data[k + 4], qr.data[k + 5]}});
    const Array ld = h5.read("launches");
    for (std::size_t k = 0; k + 8 < ld.data.size(); k += 9)
      {
        const double *e = &ld.data[k];
        s.launches.push_back(
          {static_cast<std::uint32_t>(e[0]), e[1], e[2], {e[3], e[4], e[5]}, {e[6], e[7], e[8]}});
      }
    s.snapshots = read_snapshot_times(h5);
    return true;
  }
} // namespace cocoa::dem
