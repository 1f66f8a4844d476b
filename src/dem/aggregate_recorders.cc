#include "dem/aggregate_recorders.h"

#include "common/csv.h"
#include "dem/aggregate_config.h"

#include <algorithm>

namespace cocoa::dem
{
  namespace
  {
    Vec3
    momentum(const Particles &p)
    {
      Vec3 s;
      for (std::size_t i = 0; i < p.size(); ++i)
        s += p.mass[i] * p.v[i];
      return s;
    }
  } // namespace

  ProjectilePath::ProjectilePath(std::uint32_t id, const Vec3 &n, double p_ref)
    : id(id)
    , n(n)
    , p_ref(p_ref)
  {}

  void
  ProjectilePath::sample(const Simulation &s)
  {
    const Particles &p  = s.grains();
    std::size_t      ip = 0;
    while (p.id[ip] != id)
      ++ip;
    const Vec3 pt = momentum(p), pa = pt - p.mass[ip] * p.v[ip];
    rows.push_back({s.time(), p.xr[ip].x, p.xr[ip].y, p.xr[ip].z, dot(p.v[ip], n), norm(p.v[ip]),
                    -dot(pa, n), norm(pt - p0) / p_ref});
  }

  void
  ProjectilePath::write(const std::string &path) const
  {
    CsvWriter csv({"time_s", "x_m", "y_m", "z_m", "v_n_m_s", "speed_m_s",
                   "aggregate_momentum_n_kg_m_s", "momentum_error"});
    for (const auto &r : rows)
      csv.row(r);
    csv.write(path);
  }

  double
  ProjectilePath::largest_error() const
  {
    double e = 0;
    for (const auto &r : rows)
      e = std::max(e, r[7]);
    return e;
  }

  AggregateRecorders::AggregateRecorders(const AggregateConfig &c, GrainReceivers receivers,
                                         SectionSampler section, ProjectilePath path)
    : receivers(std::move(receivers))
    , section(std::move(section))
    , path(std::move(path))
    , samples(c.sample_interval, c.sample_interval)
    , snapshot_times(c.snapshot_interval, c.snapshot_interval)
    , section_times(c.section_times)
    , end_time(c.end_time)
  {
    std::sort(section_times.begin(), section_times.end());
  }

  void
  AggregateRecorders::start(OutputDirectory &out, const Simulation &s)
  {
    path.p0 = momentum(s.grains());
    receivers.sample(s.grains(), 0);
    path.sample(s);
    snapshots.write(out, s.grains(), 0);
  }

  void
  AggregateRecorders::observe(TimeLoop<Simulation> &loop, OutputDirectory &out)
  {
    // Every step: each recorder looks at its own times.
    const Schedule every_step = Schedule::every(1);
    loop.after_step(every_step, [this](const LoopClock &, const Simulation &s) { sample(s); });
    loop.after_step(every_step,
                    [this](const LoopClock &, const Simulation &s) { take_sections(s); });
    loop.after_step(
      every_step, [this, &out](const LoopClock &, const Simulation &s) { take_snapshot(out, s); });
  }

  void
  AggregateRecorders::sample(const Simulation &s)
  {
    const double t = s.time(), dt = s.config().dt;
    if (!samples.due(t, dt))
      return;
    receivers.sample(s.grains(), t);
    path.sample(s);
    samples.passed(t, dt);
  }

  void
  AggregateRecorders::take_sections(const Simulation &s)
  {
    // A section time after the end time is never taken.
    const double t = s.time(), dt = s.config().dt;
    while (next_section < section_times.size() && t >= section_times[next_section] - 0.5 * dt)
      {
        if (section_times[next_section] <= end_time + 0.5 * dt)
          section.sample(s.grains(), t, path.projectile());
        ++next_section;
      }
  }

  void
  AggregateRecorders::take_snapshot(OutputDirectory &out, const Simulation &s)
  {
    const double t = s.time(), dt = s.config().dt;
    if (!snapshot_times.due(t, dt))
      return;
    snapshots.write(out, s.grains(), t);
    snapshot_times.passed(t, dt);
  }

  void
  AggregateRecorders::finish(const Simulation &s, double dt)
  {
    const double t_end = s.time();
    if (receivers.times.back() < t_end - 0.5 * dt)
      {
        receivers.sample(s.grains(), t_end);
        path.sample(s);
      }
  }

  void
  AggregateRecorders::save(AggregateState &w) const
  {
    w.p0             = path.p0;
    w.next_sample    = samples.next;
    w.next_snapshot  = snapshot_times.next;
    w.next_section   = next_section;
    w.receiver_times = receivers.times, w.u = receivers.u, w.v = receivers.v;
    w.a             = receivers.a;
    w.section_times = section.times, w.section_values = section.values;
    w.rows      = path.rows;
    w.snapshots = snapshots.written;
  }

  void
  AggregateRecorders::restore(AggregateState &st, OutputDirectory &out)
  {
    path.p0             = st.p0;
    samples.next        = st.next_sample;
    snapshot_times.next = st.next_snapshot;
    next_section        = st.next_section;
    receivers.times = std::move(st.receiver_times), receivers.u = std::move(st.u);
    receivers.v = std::move(st.v), receivers.a = std::move(st.a);
    section.times     = std::move(st.section_times);
    section.values    = std::move(st.section_values);
    path.rows         = std::move(st.rows);
    snapshots.written = std::move(st.snapshots);
    for (auto &w : snapshots.written)
      out.file(w.second);
  }
} // namespace cocoa::dem
