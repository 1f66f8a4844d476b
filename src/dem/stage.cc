#include "dem/stage.h"

#include "common/error.h"
#include "common/interrupt.h"
#include "dem/aggregate_config.h"
#include "dem/aggregate_run.h"
#include "dem/box_config.h"
#include "dem/box_run.h"
#include "dem/cohesion_settings.h"

#include <chrono>
#include <exception>
#include <thread>

namespace cocoa::dem
{
  namespace
  {
    /// Run @p work on rank 0 of @p comm; the other ranks wait in a
    /// non-blocking barrier that they test every 50 ms (no busy core). An
    /// error on rank 0 is rethrown on every rank.
    void
    on_rank_zero(MPI_Comm comm, const std::function<void()> &work)
    {
      int rank = 0;
      MPI_Comm_rank(comm, &rank);
      std::exception_ptr failure;
      int                kind = 0; // 0 ok, 1 input, 2 run, 3 other
      std::string        message;
      if (rank == 0)
        {
          try
            {
              work();
            }
          catch (const InputError &e)
            {
              failure = std::current_exception(), kind = 1, message = e.what();
            }
          catch (const RunError &e)
            {
              failure = std::current_exception(), kind = 2, message = e.what();
            }
          catch (const std::exception &e)
            {
              failure = std::current_exception(), kind = 3, message = e.what();
            }
        }
      MPI_Request request;
      MPI_Ibarrier(comm, &request);
      int done = 0;
      while (!done)
        {
          MPI_Test(&request, &done, MPI_STATUS_IGNORE);
          if (!done)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
      MPI_Bcast(&kind, 1, MPI_INT, 0, comm);
      if (kind == 0)
        return;
      int n = static_cast<int>(message.size());
      MPI_Bcast(&n, 1, MPI_INT, 0, comm);
      message.resize(n);
      MPI_Bcast(message.data(), n, MPI_CHAR, 0, comm);
      if (rank == 0)
        std::rethrow_exception(failure);
      if (kind == 1)
        throw InputError(message);
      throw RunError(message);
    }
  } // namespace

  Stage
  make_stage()
  {
    Stage s;
    s.name    = "dem";
    s.purpose = "soft-sphere DEM of a regolith box shaken from below "
                "(PHYSICS.md section 4): quantiles.csv, launches.h5, "
                "ParaView snapshots; or (DEM/Mode = aggregate) a self-gravitating "
                "rubble pile hit by the synthetic projectile: surface_history.h5, "
                "surface_summary.csv, cross_section.h5 as the wave stage";
    s.parallelism =
      "threads (OpenMP, 'DEM/Threads'; 0 = all cores); not MPI-parallel: "
      "under mpirun, rank 0 does the work and the other ranks wait idle. "
      "Results do not depend on the number of threads.";
    s.declare = [](ParameterHandler &prm) {
      declare_box(prm);
      declare_aggregate(prm);
    };
    auto aggregate = [](const Parameters &p) { return read_mode(p) == DemMode::aggregate; };
    s.check = [aggregate](const Parameters &p, const System &system) {
      if (aggregate(p))
        {
          refuse_cohesion(p, "DEM/", "the aggregate");
          (void)read_aggregate(p, system);
        }
      else
        (void)read_box(p);
    };
    s.run = [aggregate](RunContext &ctx) {
      if (aggregate(ctx.parameters))
        {
          refuse_cohesion(ctx.parameters, "DEM/", "the aggregate");
          const AggregateConfig c = read_aggregate(ctx.parameters, ctx.system);
          on_rank_zero(ctx.comm,
                       [&] { run_aggregate(c, ctx.system, ctx.output, ctx.verbose); });
          return;
        }
      const BoxConfig c = read_box(ctx.parameters);
      // A signal stops the box cleanly after a step, on every rank.
      const InterruptPolling polling;
      on_rank_zero(ctx.comm, [&] { run_box(c, ctx.system, ctx.output, ctx.verbose); });
    };
    return s;
  }
} // namespace cocoa::dem
