// The aggregate's recorders, after-step observers of its time loop
// (aggregate_stepper.h, aggregate_run.cc): after a contact step, at their
// times, they read the state and keep their records, which a checkpoint
// holds: the receivers' histories with the projectile's row of
// projectile.csv at every sample time, the cross-sections at their times,
// the ParaView snapshots. The times are simulated times (the two phases'
// steps differ): a time T is taken by the first step of dt ending at
// t >= T - dt/2.
#pragma once

#include "common/time_loop.h"
#include "dem/aggregate_checkpoint.h"
#include "dem/grain_receivers.h"
#include "dem/section_sampler.h"
#include "dem/simulation.h"
#include "dem/snapshot_writer.h"

#include <cstdint>
#include <vector>

namespace cocoa::dem
{
  struct AggregateConfig;

  /// Times every @p interval [s] from @p next [s] (none if the interval is
  /// not positive).
  class TimeTable
  {
  public:
    TimeTable(double next, double interval)
      : next(next)
      , interval(interval)
    {}

    /// A step of @p dt [s] ending at @p t [s] takes the next time.
    bool
    due(double t, double dt) const
    {
      return interval > 0 && t >= next - 0.5 * dt;
    }

    /// The next time after the one taken at @p t.
    void
    passed(double t, double dt)
    {
      while (next <= t + 0.5 * dt)
        next += interval;
    }

    double next; ///< [s]

  private:
    double interval;
  };

  /// The projectile's path and the momentum of the whole (projectile.csv):
  /// per sample the time, the projectile's position, normal velocity and
  /// speed, the aggregate's momentum along the impact (-n) and the change
  /// of the total momentum over the projectile's |P0| = m0 v0.
  class ProjectilePath
  {
  public:
    /// The projectile is grain number @p id; @p n the impact direction
    /// (outward); @p p_ref = m0 v0 [kg m/s].
    ProjectilePath(std::uint32_t id, const Vec3 &n, double p_ref);

    void
    sample(const Simulation &s);

    void
    write(const std::string &path) const;

    /// The largest momentum error so far [m0 v0].
    double
    largest_error() const;

    std::uint32_t
    projectile() const
    {
      return id;
    }

    // State (public for checkpoints).
    std::vector<std::vector<double>> rows;
    Vec3                             p0; ///< total momentum at t = 0 [kg m/s]

  private:
    std::uint32_t id;
    Vec3          n;
    double        p_ref;
  };

  class AggregateRecorders
  {
  public:
    AggregateRecorders(const AggregateConfig &c, GrainReceivers receivers, SectionSampler section,
                       ProjectilePath path);

    /// A fresh run's records at t = 0 (receivers, projectile, snapshot).
    void
    start(OutputDirectory &out, const Simulation &s);

    /// Add the recorders to @p loop as after-step observers.
    void
    observe(TimeLoop<Simulation> &loop, OutputDirectory &out);

    /// The last receiver sample at the end time @p t_end, if the last
    /// sample lies more than @p dt / 2 before it.
    void
    finish(const Simulation &s, double dt);

    /// The records into a checkpoint's state, and back from it (the
    /// snapshots listed in @p out again).
    void
    save(AggregateState &w) const;
    void
    restore(AggregateState &st, OutputDirectory &out);

    GrainReceivers receivers;
    SectionSampler section;
    ProjectilePath path;
    SnapshotWriter snapshots;

  private:
    void
    sample(const Simulation &s);
    void
    take_sections(const Simulation &s);
    void
    take_snapshot(OutputDirectory &out, const Simulation &s);

    TimeTable           samples, snapshot_times;
    std::vector<double> section_times; ///< ascending [s]
    std::size_t         next_section = 0;
    double              end_time; ///< [s]
  };
} // namespace cocoa::dem
