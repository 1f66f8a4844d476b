#include "dispersion/late_stepper.h"

namespace cocoa::dispersion
{
  LateStepper::LateStepper(const EjectaPopulation &pop, const BinaryEphemeris &eph,
                           const LatePhaseSettings &settings, const std::vector<double> &beta,
                           std::vector<std::size_t> queue, std::size_t done, double step_wall,
                           MPI_Comm comm)
    : pop(pop)
    , eph(eph)
    , settings(settings)
    , beta(beta)
    , queue(std::move(queue))
    , step_wall(step_wall)
    , comm(comm)
  {
    batch.done = done;
  }

  ParticleTrack
  LateStepper::integrate(std::size_t i) const
  {
    const double tl = pop.launch_time[i];
    const State  d  = eph.dimorphos(tl);
    const State  s0{d.r + eph.to_ecliptic * pop.position[i],
                   d.v + eph.to_ecliptic * pop.velocity[i]};
    return integrate_particle(eph, settings, beta[i], s0, tl);
  }

  void
  LateStepper::advance(const LoopClock &, double)
  {
    batch.tracks.clear();
    const auto start = Clock::now();
    while (next < queue.size())
      {
        const std::size_t i = queue[next++];
        batch.tracks.emplace_back(i, integrate(i));
        batch.t_last = batch.tracks.back().second.end_time;
        if (std::chrono::duration<double>(Clock::now() - start).count() >= step_wall)
          break;
      }
    // Agreed by every rank: particles left (the largest queue), the wall
    // time since the last checkpoint (the longest), particles done (all).
    double left[2] = {double(queue.size() - next),
                      std::chrono::duration<double>(Clock::now() - last_checkpoint).count()};
    MPI_Allreduce(MPI_IN_PLACE, left, 2, MPI_DOUBLE, MPI_MAX, comm);
    unsigned long done = batch.tracks.size();
    MPI_Allreduce(MPI_IN_PLACE, &done, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm);
    all_done         = left[0] == 0;
    since_checkpoint = left[1];
    batch.done += done;
  }

  void
  LateStepper::checkpointed()
  {
    last_checkpoint  = Clock::now();
    since_checkpoint = 0;
  }
} // namespace cocoa::dispersion
