#include "coupling/collective_error.h"

#include "common/error.h"

#include <stdexcept>

namespace cocoa::coupling
{
  int
  failure_kind(const std::exception &e)
  {
    if (dynamic_cast<const InputError *>(&e))
      return input_failure;
    if (dynamic_cast<const RunError *>(&e))
      return run_failure;
    return other_failure;
  }

  void
  throw_first_failure(int kind, std::string message, MPI_Comm comm)
  {
    int worst = 0, rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    MPI_Allreduce(&kind, &worst, 1, MPI_INT, MPI_MAX, comm);
    if (worst == no_failure)
      return;
    int mine = kind == worst ? rank : size, first = 0;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    int n = int(message.size());
    MPI_Bcast(&n, 1, MPI_INT, first, comm);
    message.resize(n);
    MPI_Bcast(message.data(), n, MPI_CHAR, first, comm);
    if (worst == input_failure)
      throw InputError(message);
    if (worst == run_failure)
      throw RunError(message);
    throw std::runtime_error(message);
  }

  void
  run_collectively(MPI_Comm comm, const std::function<void()> &work)
  {
    int         kind = no_failure;
    std::string message;
    try
      {
        work();
      }
    catch (const std::exception &e)
      {
        kind = failure_kind(e), message = e.what();
      }
    throw_first_failure(kind, message, comm);
  }
} // namespace cocoa::coupling
