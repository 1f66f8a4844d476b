// A failure on some ranks of a collective step, made the same exception on
// every rank, so that no rank is left waiting in a later collective.
#pragma once

#include <mpi.h>

#include <exception>
#include <functional>
#include <string>

namespace cocoa::coupling
{
  /// What a rank caught: 0 nothing, 1 InputError, 2 RunError, 3 another
  /// std::exception.
  enum FailureKind : int
  {
    no_failure    = 0,
    input_failure = 1,
    run_failure   = 2,
    other_failure = 3
  };

  /// The kind of a caught exception: input_failure for an InputError,
  /// run_failure for a RunError, other_failure for anything else.
  int
  failure_kind(const std::exception &e);

  /// Collective over @p comm: if any rank reports a failure, every rank
  /// throws the worst kind (InputError, RunError, std::runtime_error) with
  /// the message of the first rank that reported that kind.
  void
  throw_first_failure(int kind, std::string message, MPI_Comm comm);

  /// Collective over @p comm: run @p work; an exception it throws on any
  /// rank is thrown on every rank as throw_first_failure does (the others
  /// do not wait for that rank in a later collective).
  void
  run_collectively(MPI_Comm comm, const std::function<void()> &work);
} // namespace cocoa::coupling
