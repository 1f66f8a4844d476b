// The late phase's record of its particles (the observer of the late-phase
// stepper, late_stepper.h): each rank records the tracks of the particles
// it integrated (status, states at the output times, fate, end time, step
// counts) in arrays over all particles, zero where another rank owns the
// particle; the sum over the ranks is the LatePhaseResult. A checkpoint is
// that sum so far (on rank 0); a resumed run's rank 0 starts from it.
#pragma once

#include "dispersion/binary_ephemeris.h"
#include "dispersion/late_phase.h"

#include <mpi.h>

#include <cstddef>
#include <vector>

namespace cocoa::dispersion
{
  /// The tracks of the particles done so far (a checkpoint's contents), in
  /// the order of their indices.
  struct DoneTracks
  {
    std::size_t         n_particles = 0, n_times = 0;
    std::vector<double> ids;      ///< the particles done, increasing
    std::vector<double> status;   ///< [done][time], LateStatus
    std::vector<double> r, v;     ///< [done][time][3], 0 where removed [m, m/s]
    std::vector<double> fate;     ///< [done], LateStatus
    std::vector<double> end_time; ///< [done] [s]
    std::vector<double> counts;   ///< steps, rejected and forced steps of all done (3)
  };

  class LateTracks
  {
  public:
    LateTracks(std::size_t n_particles, std::size_t n_times);

    /// The track of particle @p i, integrated on this rank.
    void
    record(std::size_t i, const ParticleTrack &track);

    /// The tracks recorded on every rank so far, on rank 0 (collective;
    /// empty elsewhere).
    DoneTracks
    done_on_root(MPI_Comm comm) const;

    /// Start from @p done (a checkpoint's, on one rank only: the sum over
    /// the ranks then holds each of its tracks once).
    void
    load(const DoneTracks &done);

    /// Whether particle @p i is recorded on this rank.
    bool
    has(std::size_t i) const
    {
      return recorded[i] != 0;
    }

    /// The result on every rank (collective): the sum over the ranks, the
    /// removed particles' states NaN, beta and the bodies at the output
    /// times added.
    LatePhaseResult
    result(const std::vector<double> &times, const std::vector<double> &beta,
           const BinaryEphemeris &eph, MPI_Comm comm);

  private:
    std::size_t         n, nt;
    std::vector<double> r, v, st; ///< [time][particle](x3)
    std::vector<double> fate, tend, recorded;
    std::vector<double> counts = std::vector<double>(3, 0.0);
  };
} // namespace cocoa::dispersion
