// SIGTERM and SIGINT (what a batch system sends before it kills a job, and
// Ctrl-C). Outside a stage that can stop cleanly, a signal removes the
// temporaries of the files being written, writes the prepared record of
// what was interrupted and ends the process at once with exit code
// 128 + signal (143 for SIGTERM, 130 for SIGINT). Inside an
// InterruptPolling scope the signal only sets a flag: the stage polls it at
// safe points, writes its checkpoint and throws Interrupted, and the program
// exits with the same code after recording the interruption.
#pragma once

#include "common/error.h"

#include <mpi.h>

#include <string>

namespace cocoa
{
  /// Install the handlers (once, at the start of main; idempotent).
  void
  install_interrupt_handlers();

  /// The signal received so far (0: none).
  int
  interrupt_signal();

  /// The signal received so far by any rank of @p comm (collective; 0:
  /// none); a rank that got none takes it as its own, so that every rank
  /// stops alike.
  int
  agreed_interrupt_signal(MPI_Comm comm);

  /// agreed_interrupt_signal() one poll late, without making any rank wait
  /// for the others: each call completes the non-blocking reduction the
  /// previous call started (by then every rank has started it: a time step
  /// with its ghost exchange lies between) and starts the next, so a signal
  /// received before poll k stops every rank alike at poll k + 1. Every
  /// rank must poll equally often (collective); the reduction still in
  /// flight is completed on destruction.
  class PipelinedSignalPoll
  {
  public:
    explicit PipelinedSignalPoll(MPI_Comm comm);
    ~PipelinedSignalPoll();
    PipelinedSignalPoll(const PipelinedSignalPoll &) = delete;
    PipelinedSignalPoll &
    operator=(const PipelinedSignalPoll &) = delete;

    /// The signal any rank had received by the previous call (0: none, and
    /// at the first call).
    int
    operator()();

  private:
    MPI_Comm    comm;
    MPI_Request request = MPI_REQUEST_NULL;
    int         mine = 0, any = 0;
  };

  /// The exit code of a run ended by @p signal: 128 + signal.
  int
  interrupt_exit_code(int signal);

  /// Thrown by a stage that stopped at a signal (after its checkpoint).
  class Interrupted : public RunError
  {
  public:
    explicit Interrupted(const std::string &message)
      : RunError(message)
    {}
  };

  /// If a signal was received, throw Interrupted ("interrupted by signal
  /// 15 (SIGTERM): " and @p where).
  void
  throw_if_interrupted(const std::string &where);

  /// While alive, a signal only sets the flag (the code in the scope polls
  /// it); scopes nest.
  class InterruptPolling
  {
  public:
    InterruptPolling();
    ~InterruptPolling();
    InterruptPolling(const InterruptPolling &) = delete;
    InterruptPolling &
    operator=(const InterruptPolling &) = delete;
  };

  /// A temporary file that the immediate exit removes (AtomicFile registers
  /// its temporaries). At most a few dozen are open at a time.
  void
  register_temporary(const std::string &path);
  void
  unregister_temporary(const std::string &path);

  /// The file written when a signal ends the run (at once or after a
  /// checkpoint): @p path gets the JSON object @p record, its members, then
  /// "signal" (the signal's number), then its provenance (JsonObject::str(),
  /// rendered now: created_utc is the time of this call). The handler only
  /// writes the prepared text around the number. When the signal ends the
  /// process at once, it also writes to stderr "cocoa: interrupted by
  /// signal N: " and @p at_once (if not empty) and a newline.
  class JsonObject; // common/json.h
  void
  set_interrupt_record(const std::string &path, const JsonObject &record,
                       const std::string &at_once = "");

  /// No record to write (a run that ended normally).
  void
  clear_interrupt_record();

  /// Write the record now, for @p signal (after a stage stopped cleanly).
  void
  write_interrupt_record(int signal);
} // namespace cocoa
