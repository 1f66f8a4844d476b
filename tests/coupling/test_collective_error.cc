// throw_first_failure(): a failure on one rank becomes the same exception on
// every rank (run on 2 ranks; on 1 rank it checks the single-rank cases).
#include "common/error.h"
#include "coupling/collective_error.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

using namespace cocoa;
using namespace cocoa::coupling;

namespace
{
  int
  rank()
  {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }
  int
  size()
  {
    int s = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
  }
} // namespace

TEST(CollectiveError, NoFailureThrowsNothing)
{
  EXPECT_NO_THROW(throw_first_failure(no_failure, "", MPI_COMM_WORLD));
}

TEST(CollectiveError, LastRanksRunErrorReachesEveryRank)
{
  const bool failing = rank() == size() - 1;
  const std::string mine = failing ? "rank " + std::to_string(rank()) + " failed" : "";
  try
    {
      throw_first_failure(failing ? run_failure : no_failure, mine, MPI_COMM_WORLD);
      FAIL() << "no exception on rank " << rank();
    }
  catch (const RunError &e)
    {
      EXPECT_EQ(std::string(e.what()), "rank " + std::to_string(size() - 1) + " failed");
    }
}

TEST(CollectiveError, WorstKindWinsWithItsFirstRanksMessage)
{
  // Rank 0 reports bad input, the others a run error: the run error wins,
  // with the message of rank 1 (the first rank that reported it).
  const int kind = rank() == 0 ? input_failure : run_failure;
  const std::string mine = "from rank " + std::to_string(rank());
  if (size() == 1)
    EXPECT_THROW(throw_first_failure(kind, mine, MPI_COMM_WORLD), InputError);
  else
    try
      {
        throw_first_failure(kind, mine, MPI_COMM_WORLD);
        FAIL() << "no exception on rank " << rank();
      }
    catch (const RunError &e)
      {
        EXPECT_EQ(std::string(e.what()), "from rank 1");
      }
}

TEST(CollectiveError, FailureKindOfEachException)
{
  EXPECT_EQ(failure_kind(InputError("bad entry")), input_failure);
  EXPECT_EQ(failure_kind(RunError("blow-up")), run_failure);
  EXPECT_EQ(failure_kind(std::runtime_error("other")), other_failure);
}
