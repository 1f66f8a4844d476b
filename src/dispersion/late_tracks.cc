#include "dispersion/late_tracks.h"

#include <cmath>

namespace cocoa::dispersion
{
  LateTracks::LateTracks(std::size_t n_particles, std::size_t n_times)
    : n(n_particles)
    , nt(n_times)
    , r(n_times * n_particles * 3, 0.0)
    , v(n_times * n_particles * 3, 0.0)
    , st(n_times * n_particles, 0.0)
    , fate(n_particles, 0.0)
    , tend(n_particles, 0.0)
    , recorded(n_particles, 0.0)
  {}

  void
  LateTracks::record(std::size_t i, const ParticleTrack &tr)
  {
    for (std::size_t k = 0; k < nt; ++k)
      {
        st[k * n + i] = tr.status[k];
        for (int c = 0; c < 3; ++c)
          {
            // NaN marks removed particles; the status says so, and a NaN
            // would spoil the sum over ranks.
            r[(k * n + i) * 3 + c] = std::isnan(tr.r[k][c]) ? 0.0 : tr.r[k][c];
            v[(k * n + i) * 3 + c] = std::isnan(tr.v[k][c]) ? 0.0 : tr.v[k][c];
          }
      }
    fate[i] = int(tr.fate);
    tend[i] = tr.end_time;
    counts[0] += tr.steps;
    counts[1] += tr.rejected;
    counts[2] += tr.forced;
    recorded[i] = 1;
  }

  DoneTracks
  LateTracks::done_on_root(MPI_Comm comm) const
  {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    std::vector<const std::vector<double> *> mine = {&r, &v, &st, &fate, &tend, &counts, &recorded};
    std::vector<std::vector<double>>         sum(mine.size());
    for (std::size_t a = 0; a < mine.size(); ++a)
      {
        sum[a].assign(rank == 0 ? mine[a]->size() : 0, 0.0);
        MPI_Reduce(mine[a]->data(), rank == 0 ? sum[a].data() : nullptr, int(mine[a]->size()),
                   MPI_DOUBLE, MPI_SUM, 0, comm);
      }
    DoneTracks d;
    d.n_particles = n;
    d.n_times     = nt;
    if (rank != 0)
      return d;
    d.counts = sum[5];
    for (std::size_t i = 0; i < n; ++i)
      if (sum[6][i] != 0)
        {
          d.ids.push_back(double(i));
          d.fate.push_back(sum[3][i]);
          d.end_time.push_back(sum[4][i]);
          for (std::size_t k = 0; k < nt; ++k)
            {
              d.status.push_back(sum[2][k * n + i]);
              for (int c = 0; c < 3; ++c)
                {
                  d.r.push_back(sum[0][(k * n + i) * 3 + c]);
                  d.v.push_back(sum[1][(k * n + i) * 3 + c]);
                }
            }
        }
    return d;
  }

  void
  LateTracks::load(const DoneTracks &d)
  {
    for (std::size_t j = 0; j < d.ids.size(); ++j)
      {
        const std::size_t i = std::size_t(d.ids[j]);
        fate[i]             = d.fate[j];
        tend[i]             = d.end_time[j];
        recorded[i]         = 1;
        for (std::size_t k = 0; k < nt; ++k)
          {
            st[k * n + i] = d.status[j * nt + k];
            for (int c = 0; c < 3; ++c)
              {
                r[(k * n + i) * 3 + c] = d.r[(j * nt + k) * 3 + c];
                v[(k * n + i) * 3 + c] = d.v[(j * nt + k) * 3 + c];
              }
          }
      }
    for (int c = 0; c < 3; ++c)
      counts[c] += d.counts[c];
  }

  LatePhaseResult
  LateTracks::result(const std::vector<double> &ts, const std::vector<double> &beta,
                     const BinaryEphemeris &eph, MPI_Comm comm)
  {
    for (auto *a : {&r, &v, &st, &fate, &tend, &counts})
      MPI_Allreduce(MPI_IN_PLACE, a->data(), int(a->size()), MPI_DOUBLE, MPI_SUM, comm);

    LatePhaseResult res;
    res.times = ts;
    res.beta  = beta;
    res.r.assign(nt, std::vector<Vec3>(n));
    res.v.assign(nt, std::vector<Vec3>(n));
    res.status.assign(nt, std::vector<int>(n));
    for (std::size_t k = 0; k < nt; ++k)
      for (std::size_t i = 0; i < n; ++i)
        {
          const int  s       = int(st[k * n + i]);
          const bool removed = s == int(LateStatus::hit_dimorphos) ||
                               s == int(LateStatus::hit_didymos) || s == int(LateStatus::stopped);
          res.status[k][i] = s;
          for (int c = 0; c < 3; ++c)
            {
              res.r[k][i][c] = removed ? NAN : r[(k * n + i) * 3 + c];
              res.v[k][i][c] = removed ? NAN : v[(k * n + i) * 3 + c];
            }
        }
    res.fate.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      res.fate[i] = int(fate[i]);
    res.end_time       = tend;
    res.total_steps    = (unsigned long)counts[0];
    res.total_rejected = (unsigned long)counts[1];
    res.total_forced   = (unsigned long)counts[2];
    for (double t : ts)
      {
        res.barycentre.push_back(eph.barycentre(t));
        res.x_dimorphos.push_back(eph.dimorphos(t).r);
        res.x_didymos.push_back(eph.didymos(t).r);
      }
    return res;
  }
} // namespace cocoa::dispersion
