// Progress lines for long runs: step, simulated time, wall time, time left.
#pragma once

#include <chrono>
#include <string>

namespace cocoa
{
  class Progress
  {
  public:
    /// @p label prefixes each line; @p total_steps may be 0 if unknown.
    /// Lines are printed by the process with @p print set, at most every
    /// @p interval_s seconds of wall time (and at the first and last step).
    /// A run resumed at step @p first_step counts its rate (and so the time
    /// left) from there.
    Progress(const std::string &label,
             unsigned long      total_steps,
             bool               print,
             double             interval_s = 10.0,
             unsigned long      first_step = 0);

    /// Wall time left [s] after @p wall seconds spent on the steps from
    /// @p first to @p step of @p total, at the rate so far (0 before a step).
    static double
    time_left(double wall, unsigned long first, unsigned long step, unsigned long total);

    /// Report step @p step at simulated time @p t [s]; @p extra is appended.
    void
    update(unsigned long step, double t, const std::string &extra = "");

    /// Wall time since construction [s].
    double
    elapsed() const;

    /// "1h02m03s"-style duration.
    static std::string
    format_duration(double seconds);

  private:
    std::string                           label;
    unsigned long                         total;
    unsigned long                         first;
    bool                                  print;
    double                                interval;
    std::chrono::steady_clock::time_point start;
    double                                last_print = -1e30;
  };
} // namespace cocoa
