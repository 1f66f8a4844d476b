// The signal poll every rank agrees on (src/common/interrupt.h), on 2 ranks:
// the blocking one answers at once; the pipelined one (the wave's, which
// makes no rank wait for the others at every step) answers one poll later,
// the same on every rank, and the rank that got no signal takes it as its
// own.
#include "common/interrupt.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <mpi.h>

#include <csignal>
#include <vector>

TEST(PipelinedSignalPoll, EveryRankSeesTheSignalOnePollLater)
{
  cocoa::install_interrupt_handlers();
  cocoa::InterruptPolling    polling; // a signal only sets the flag here
  cocoa::PipelinedSignalPoll poll(MPI_COMM_WORLD);
  std::vector<int>           seen;
  for (int k = 0; k < 6; ++k)
    {
      if (k == 2 && dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 1)
        std::raise(SIGTERM); // before poll 2, on rank 1 only
      seen.push_back(poll());
    }
  // Polls 0-2 see nothing (the reduction started at poll 2 holds it), polls
  // 3-5 the signal, on both ranks.
  EXPECT_EQ(seen, (std::vector<int>{0, 0, 0, SIGTERM, SIGTERM, SIGTERM}));
  EXPECT_EQ(cocoa::interrupt_signal(), SIGTERM); // rank 0 took it as its own
  EXPECT_EQ(cocoa::agreed_interrupt_signal(MPI_COMM_WORLD), SIGTERM);
}
