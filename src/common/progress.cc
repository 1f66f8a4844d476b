#include "common/progress.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace cocoa
{
  Progress::Progress(const std::string &label,
                     unsigned long      total_steps,
                     bool               print,
                     double             interval_s,
                     unsigned long      first_step)
    : label(label)
    , total(total_steps)
    , first(first_step)
    , print(print)
    , interval(interval_s)
    , start(std::chrono::steady_clock::now())
  {}

  double
  Progress::elapsed() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start)
      .count();
  }

  std::string
  Progress::format_duration(double s)
  {
    char buf[64];
    if (s < 60)
      std::snprintf(buf, sizeof buf, "%.1fs", s);
    else if (s < 3600)
      std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
    else
      std::snprintf(buf, sizeof buf, "%dh%02dm%02ds", int(s) / 3600,
                    (int(s) / 60) % 60, int(s) % 60);
    return buf;
  }

  double
  Progress::time_left(double wall, unsigned long first, unsigned long step, unsigned long total)
  {
    if (step <= first || step >= total)
      return 0.0;
    return wall * double(total - step) / double(step - first);
  }

  void
  Progress::update(unsigned long step, double t, const std::string &extra)
  {
    if (!print)
      return;
    const double wall = elapsed();
    const bool   last = (total > 0 && step >= total);
    if (!(last || step <= first + 1 || wall - last_print >= interval))
      return;
    last_print = wall;
    char buf[256];
    if (total > 0)
      {
        const double left = time_left(wall, first, step, total);
        std::snprintf(buf, sizeof buf,
                      "%s: step %lu/%lu (%5.1f%%)  t = %.6g s  wall %s  left %s",
                      label.c_str(), step, total, 100.0 * step / total, t,
                      format_duration(wall).c_str(),
                      format_duration(left).c_str());
      }
    else
      std::snprintf(buf, sizeof buf, "%s: step %lu  t = %.6g s  wall %s",
                    label.c_str(), step, t, format_duration(wall).c_str());
    std::cout << buf << (extra.empty() ? "" : "  " + extra) << std::endl;
  }
} // namespace cocoa
