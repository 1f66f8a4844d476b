#include "common/interrupt.h"

#include "common/json.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

namespace cocoa
{
  namespace
  {
    // Everything the handler touches is static storage, written before the
    // signal can need it; the handler calls only async-signal-safe
    // functions (unlink, open, write, close, _exit).
    constexpr int          max_temporaries = 64;
    constexpr std::size_t  max_path        = 4096;
    char                   temporaries[max_temporaries][max_path];
    volatile sig_atomic_t  temporary_used[max_temporaries];
    char                   record_path[max_path];
    char                   record_head[8192]; // the record's text before the signal's number
    char                   record_tail[8192]; // and after it
    char                   message_tail[8192]; // the message at an immediate exit, after the number
    volatile sig_atomic_t  record_set = 0;
    volatile sig_atomic_t  received   = 0;
    std::atomic<int>       polling{0};
    bool                   installed = false;

    /// The decimal digits of @p signal in @p digits; returns their count.
    int
    decimal(int signal, char *digits)
    {
      char number[16];
      int  n = 0;
      for (int s = signal; s > 0 || n == 0; s /= 10)
        number[n++] = char('0' + s % 10);
      for (int i = 0; i < n; ++i)
        digits[i] = number[n - 1 - i];
      return n;
    }

    /// The message of an immediate exit, to stderr.
    void
    write_message(int signal)
    {
      if (!record_set || message_tail[0] == 0)
        return;
      static const char head[] = "cocoa: interrupted by signal ";
      char              digits[16];
      const int         n       = decimal(signal, digits);
      ssize_t           ignored = ::write(2, head, sizeof head - 1);
      ignored                   = ::write(2, digits, n);
      ignored                   = ::write(2, message_tail, std::strlen(message_tail));
      (void)ignored;
    }

    void
    write_record(int signal)
    {
      if (!record_set)
        return;
      const int fd = ::open(record_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0)
        return;
      char      digits[16];
      const int n       = decimal(signal, digits);
      ssize_t ignored = ::write(fd, record_head, std::strlen(record_head));
      ignored         = ::write(fd, digits, n);
      ignored         = ::write(fd, record_tail, std::strlen(record_tail));
      (void)ignored;
      ::close(fd);
    }

    extern "C" void
    on_signal(int signal)
    {
      received = signal;
      if (polling.load() > 0)
        return;
      for (int i = 0; i < max_temporaries; ++i)
        if (temporary_used[i])
          ::unlink(temporaries[i]);
      write_record(signal);
      write_message(signal);
      ::_exit(128 + signal);
    }
  } // namespace

  void
  install_interrupt_handlers()
  {
    if (installed)
      return;
    installed = true;
    struct sigaction action;
    std::memset(&action, 0, sizeof action);
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGTERM, &action, nullptr);
    sigaction(SIGINT, &action, nullptr);
  }

  int
  interrupt_signal()
  {
    return received;
  }

  int
  agreed_interrupt_signal(MPI_Comm comm)
  {
    int mine = received, any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm);
    if (any && !received)
      received = any;
    return any;
  }

  PipelinedSignalPoll::PipelinedSignalPoll(MPI_Comm comm)
    : comm(comm)
  {}

  PipelinedSignalPoll::~PipelinedSignalPoll()
  {
    if (request != MPI_REQUEST_NULL)
      MPI_Wait(&request, MPI_STATUS_IGNORE);
  }

  int
  PipelinedSignalPoll::operator()()
  {
    int agreed = 0;
    if (request != MPI_REQUEST_NULL)
      {
        MPI_Wait(&request, MPI_STATUS_IGNORE);
        agreed = any;
      }
    if (agreed && !received)
      received = agreed;
    mine = received;
    any  = 0;
    MPI_Iallreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm, &request);
    return agreed;
  }

  int
  interrupt_exit_code(int signal)
  {
    return 128 + signal;
  }

  void
  throw_if_interrupted(const std::string &where)
  {
    if (received)
      throw Interrupted("interrupted by signal " + std::to_string(int(received)) +
                        (received == SIGTERM ? " (SIGTERM)"
                         : received == SIGINT ? " (SIGINT)"
                                              : "") +
                        ": " + where);
  }

  InterruptPolling::InterruptPolling()
  {
    ++polling;
  }

  InterruptPolling::~InterruptPolling()
  {
    --polling;
  }

  void
  register_temporary(const std::string &path)
  {
    if (path.size() >= max_path)
      return;
    for (int i = 0; i < max_temporaries; ++i)
      if (!temporary_used[i])
        {
          std::memcpy(temporaries[i], path.c_str(), path.size() + 1);
          temporary_used[i] = 1;
          return;
        }
  }

  void
  unregister_temporary(const std::string &path)
  {
    for (int i = 0; i < max_temporaries; ++i)
      if (temporary_used[i] && path == temporaries[i])
        {
          temporary_used[i] = 0;
          return;
        }
  }

  void
  set_interrupt_record(const std::string &path, const JsonObject &record,
                       const std::string &at_once)
  {
    record_set = 0;
    // A string no member holds marks where the number goes.
    const std::string marker = "\"cocoa-interrupt-record-signal-number\"";
    JsonObject        r      = record;
    r.add("signal", marker.substr(1, marker.size() - 2));
    const std::string text = r.str() + "\n";
    const std::size_t at   = text.find(marker);
    const std::string head = text.substr(0, at), tail = text.substr(at + marker.size());
    if (path.empty() || path.size() >= max_path || head.size() >= sizeof record_head ||
        tail.size() >= sizeof record_tail)
      return;
    const std::string message = at_once.empty() ? std::string() : ": " + at_once + "\n";
    if (message.size() >= sizeof message_tail)
      return;
    std::memcpy(message_tail, message.c_str(), message.size() + 1);
    std::memcpy(record_path, path.c_str(), path.size() + 1);
    std::memcpy(record_head, head.c_str(), head.size() + 1);
    std::memcpy(record_tail, tail.c_str(), tail.size() + 1);
    record_set = 1;
  }

  void
  clear_interrupt_record()
  {
    record_set = 0;
  }

  void
  write_interrupt_record(int signal)
  {
    write_record(signal);
  }
} // namespace cocoa
