// One time loop for every time-stepping stage (issue 15, item 1).
//
// A Stepper advances its state by one step. Observers read that state at
// their moments and never change it (the loop hands it to them const; they
// keep their own records: histories, tallies, files): before a step
// (the state at t_n), after it (at t_{n+1}). After each whole step the loop
// reports progress and, before the last step, polls for a signal; a
// checkpoint writer runs at its schedule and at a signal, and then the
// stage's stop handler ends the run (it throws). A restart runs the loop
// from the step its checkpoint holds; the schedules count whole steps from
// the start of the run, so a resumed run observes at the same steps as an
// uninterrupted one.
//
// Order within step n -> n+1: the before-step observers due at n (in the
// order they were added), Stepper::advance, the after-step observers due at
// n+1, Stepper::observed, the progress line, then (unless n+1 is the last
// step or the stepper finished) the signal poll, the checkpoint (due at n+1
// or at a signal, then Stepper::checkpointed) and the stop handler (at a
// signal). A BatchStepper (the DEM's, one parallel region for many steps)
// takes the steps itself and hands back after each for the same after-step
// work.
#pragma once

#include "common/progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cocoa
{
  /// Where a run stands: @p step whole steps done, simulated time @p time
  /// = t_0 + step x dt [s].
  struct LoopClock
  {
    unsigned long step = 0;
    double        time = 0;
  };

  /// The steps (counted from the run's start) at which something happens.
  class Schedule
  {
  public:
    /// Never.
    Schedule() = default;

    /// At the steps that are multiples of @p k (0 included); never if k = 0.
    static Schedule
    every(unsigned long k)
    {
      if (k == 0)
        return {};
      return when([k](unsigned long n) { return n % k == 0; });
    }

    /// Every round(@p interval / @p dt) steps (at least 1); never if the
    /// interval is not positive.
    static Schedule
    interval(double interval, double dt)
    {
      if (!(interval > 0))
        return {};
      const long long k = std::llround(interval / dt);
      return every(k < 1 ? 1 : static_cast<unsigned long>(k));
    }

    /// At the steps where @p due is true.
    static Schedule
    when(std::function<bool(unsigned long)> due)
    {
      Schedule s;
      s.predicate = std::move(due);
      return s;
    }

    /// Also at step @p n (for example the last one).
    Schedule
    or_at(unsigned long n) const
    {
      auto p = predicate;
      return when([p, n](unsigned long k) { return k == n || (p && p(k)); });
    }

    bool
    due(unsigned long step) const
    {
      return predicate && predicate(step);
    }

    /// False for a schedule that is never due.
    bool
    active() const
    {
      return static_cast<bool>(predicate);
    }

  private:
    std::function<bool(unsigned long)> predicate;
  };

  /// Advances a state by one time step.
  template <typename State>
  class Stepper
  {
  public:
    virtual ~Stepper() = default;

    /// From step @p now.step (at @p now.time) to the next, over @p dt.
    virtual void
    advance(const LoopClock &now, double dt) = 0;

    /// The state as the observers see it.
    virtual const State &
    state() const = 0;

    /// True once the stepper's own end criterion holds: the loop ends after
    /// this step (no signal poll, no checkpoint after it).
    virtual bool
    finished() const
    {
      return false;
    }

    /// Called after the after-step observers of every step, before the
    /// progress line, the signal poll and the checkpoint: the end of a step
    /// that the observers do not see but a checkpoint holds (the DEM
    /// aggregate's closing gravity kick at the end of a gravity interval,
    /// after its recorders sampled the contact step).
    virtual void
    observed(const LoopClock &)
    {}

    /// Called after a checkpoint of the current step was written: a stepper
    /// whose continued run must equal a resumed one resets here what a
    /// restart starts afresh (for example a neighbour list).
    virtual void
    checkpointed()
    {}
  };

  /// A stepper that takes many steps in one call (for example in one
  /// parallel region) and calls @p step_done after each step with the clock
  /// after it: the loop's after-step work runs there; it returns false when
  /// the run ends (the stepper then returns). Exceptions thrown by
  /// @p step_done must leave advance_steps.
  template <typename State>
  class BatchStepper : public Stepper<State>
  {
  public:
    virtual void
    advance_steps(const LoopClock &now, unsigned long n, double dt,
                  const std::function<bool(const LoopClock &)> &step_done) = 0;

    void
    advance(const LoopClock &now, double dt) override
    {
      advance_steps(now, 1, dt, [](const LoopClock &) { return false; });
    }
  };

  /// Wall time [s] a loop spent in each of its parts, by name: "step" (the
  /// stepper's own work; for a batch stepper its whole call less the
  /// after-step work), each observer's name (unnamed ones count as
  /// "observers"), "progress", "signal poll" and "checkpoint". What the
  /// production run costs beyond its kernel (issue 16, item 6).
  class LoopTimes
  {
  public:
    /// @p seconds more in @p part, and one more call of it (@p calls 0: a
    /// correction of its time, not a call).
    void
    add(const std::string &part, double seconds, unsigned long calls = 1)
    {
      auto it =
        std::find_if(parts.begin(), parts.end(), [&](const auto &p) { return p.first == part; });
      if (it == parts.end())
        {
          parts.emplace_back(part, seconds);
          counts.push_back(calls);
        }
      else
        {
          it->second += seconds;
          counts[it - parts.begin()] += calls;
        }
    }

    /// How often @p part ran (0 if never).
    unsigned long
    calls(const std::string &part) const
    {
      for (std::size_t i = 0; i < parts.size(); ++i)
        if (parts[i].first == part)
          return counts[i];
      return 0;
    }

    /// The parts in the order they first took time.
    const std::vector<std::pair<std::string, double>> &
    all() const
    {
      return parts;
    }

    /// The time of @p part (0 if it never ran).
    double
    of(const std::string &part) const
    {
      for (const auto &p : parts)
        if (p.first == part)
          return p.second;
      return 0;
    }

    /// Every part but "step".
    double
    besides_step() const
    {
      double t = 0;
      for (const auto &p : parts)
        if (p.first != "step")
          t += p.second;
      return t;
    }

  private:
    std::vector<std::pair<std::string, double>> parts;
    std::vector<unsigned long>                  counts;
  };

  /// Runs @p f and adds its wall time to @p part of @p times (also when it
  /// throws).
  template <typename F>
  void
  timed(LoopTimes &times, const std::string &part, F &&f)
  {
    struct Add
    {
      LoopTimes                            &times;
      const std::string                    &part;
      std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
      ~Add()
      {
        try
          {
            times.add(
              part,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
          }
        catch (...) // (never throw from a destructor, during unwinding least)
          {}
      }
    } add{times, part};
    f();
  }

  template <typename State>
  class TimeLoop
  {
  public:
    using Observer = std::function<void(const LoopClock &, const State &)>;

    /// @p n_steps steps of @p dt [s] from @p t0 [s].
    TimeLoop(unsigned long n_steps, double dt, double t0 = 0)
      : n_steps(n_steps)
      , dt(dt)
      , t0(t0)
    {}

    /// @p observe reads the state at t_n before the steps n in @p when; its
    /// wall time counts under @p name in times().
    TimeLoop &
    before_step(Schedule when, Observer observe, std::string name = "observers")
    {
      before.push_back({std::move(when), std::move(observe), std::move(name)});
      return *this;
    }

    /// @p observe reads the state at t_{n+1} after the steps whose end n+1
    /// is in @p when; its wall time counts under @p name in times().
    TimeLoop &
    after_step(Schedule when, Observer observe, std::string name = "observers")
    {
      after.push_back({std::move(when), std::move(observe), std::move(name)});
      return *this;
    }

    /// @p write saves the state after the whole steps in @p when and, if
    /// @p at_signal, after the step at which a signal arrived; never after
    /// the last step (the run's results follow it).
    TimeLoop &
    checkpoint(Schedule when, bool at_signal, Observer write)
    {
      checkpoints.push_back({std::move(when), std::move(write), "checkpoint"});
      checkpoint_at_signal = checkpoint_at_signal || at_signal;
      return *this;
    }

    /// @p poll returns the signal received (0: none; it must give every
    /// process of the stage the same answer), polled after every whole step
    /// but the last; at a signal @p stop is called after the checkpoint and
    /// must end the run (throw).
    TimeLoop &
    interrupt(std::function<int()> poll, std::function<void(int, const LoopClock &)> stop)
    {
      poll_signal = std::move(poll);
      stop_at     = std::move(stop);
      return *this;
    }

    /// A progress line after the steps in @p when (@p extra appended, if
    /// given; Progress itself prints at most every so many seconds).
    TimeLoop &
    progress(Progress &p, std::function<std::string(const State &)> extra = {},
             Schedule when = Schedule::every(1))
    {
      progress_line  = &p;
      progress_extra = std::move(extra);
      progress_when  = std::move(when);
      return *this;
    }

    /// Run the steps from @p first (a restart: the steps its checkpoint
    /// holds) to the end or until the stepper finished; returns the steps
    /// done in this call.
    unsigned long
    run(Stepper<State> &stepper, unsigned long first = 0)
    {
      check_start(first);
      unsigned long n = first;
      while (n < n_steps)
        {
          const LoopClock now = {n, clock_time(n)};
          for (const auto &o : before)
            if (o.when.due(n))
              timed(o.name, [&] { o.observe(now, stepper.state()); });
          timed("step", [&] { stepper.advance(now, dt); });
          ++n;
          if (!step_done({n, clock_time(n)}, stepper))
            break;
        }
      return n - first;
    }

    /// The same with a stepper that takes many steps per call; its clock
    /// (step and time after each step) is the stepper's. No before-step
    /// observers.
    unsigned long
    run(BatchStepper<State> &stepper, unsigned long first = 0)
    {
      check_start(first);
      if (!before.empty())
        throw std::logic_error("TimeLoop: a batch stepper takes no before-step observers");
      unsigned long last = first;
      // The after-step work runs inside the stepper's call: its time comes
      // off "step" again, also when the call ends by an exception (a stop).
      struct Exclude
      {
        LoopTimes   &times;
        bool         on;
        const double besides = times.besides_step();
        ~Exclude()
        {
          try
            {
              if (on)
                times.add("step", -(times.besides_step() - besides), 0);
            }
          catch (...)
            {}
        }
      } exclude{loop_times, accounting};
      if (first < n_steps)
        timed("step", [&] {
          stepper.advance_steps({first, clock_time(first)}, n_steps - first, dt,
                                [&](const LoopClock &next) {
                                  last = next.step;
                                  return step_done(next, stepper);
                                });
        });
      return last - first;
    }

    /// t_0 + n dt [s].
    double
    clock_time(unsigned long n) const
    {
      return t0 + static_cast<double>(n) * dt;
    }

    unsigned long
    steps() const
    {
      return n_steps;
    }

    /// Account the wall time of the parts (off by default: two clock reads
    /// and a lookup per part and step, which a DEM step of microseconds
    /// would feel).
    TimeLoop &
    account_time(bool on = true)
    {
      accounting = on;
      return *this;
    }

    /// Where the wall time of the runs so far went (with account_time()).
    const LoopTimes &
    times() const
    {
      return loop_times;
    }

  private:
    void
    check_start(unsigned long first) const
    {
      if (first > n_steps)
        throw std::logic_error("TimeLoop: the restart step lies after the last step");
    }

    template <typename F>
    void
    timed(const std::string &part, F &&f)
    {
      if (accounting)
        cocoa::timed(loop_times, part, std::forward<F>(f));
      else
        f();
    }

    /// What follows a step, with the clock after it: the after-step
    /// observers, Stepper::observed, the progress line; unless the stepper
    /// finished or this was the last step, the signal poll, the checkpoints
    /// and the stop.
    /// Returns false when the run ends here.
    bool
    step_done(const LoopClock &next, Stepper<State> &stepper)
    {
      for (const auto &o : after)
        if (o.when.due(next.step))
          timed(o.name, [&] { o.observe(next, stepper.state()); });
      stepper.observed(next); // (the stepper's work: counted as "step")
      if (progress_line && progress_when.due(next.step))
        timed("progress", [&] {
          progress_line->update(next.step, next.time,
                                progress_extra ? progress_extra(stepper.state()) : "");
        });
      if (stepper.finished() || next.step >= n_steps)
        return false;
      int signal = 0;
      if (poll_signal)
        timed("signal poll", [&] { signal = poll_signal(); });
      bool written = false;
      for (const auto &c : checkpoints)
        if (c.when.due(next.step) || (signal && checkpoint_at_signal))
          {
            timed(c.name, [&] { c.observe(next, stepper.state()); });
            written = true;
          }
      if (written)
        stepper.checkpointed();
      if (signal && stop_at)
        {
          stop_at(signal, next);
          throw std::logic_error("TimeLoop: the stop handler returned");
        }
      return true;
    }

    struct Scheduled
    {
      Schedule    when;
      Observer    observe;
      std::string name;
    };
    unsigned long                               n_steps;
    double                                      dt, t0;
    std::vector<Scheduled>                      before, after, checkpoints;
    bool                                        checkpoint_at_signal = false;
    std::function<int()>                        poll_signal;
    std::function<void(int, const LoopClock &)> stop_at;
    Progress                                   *progress_line = nullptr;
    std::function<std::string(const State &)>   progress_extra;
    Schedule                                    progress_when;
    LoopTimes                                   loop_times;
    bool                                        accounting = false;
  };
} // namespace cocoa
