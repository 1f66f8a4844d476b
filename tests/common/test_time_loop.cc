// The common time loop (src/common/time_loop.h): the order of the stepper,
// the observers, the checkpoints and the signal stop; a restart from a
// checkpoint continues bit for bit; Stepper::observed between the
// observers and the progress line; a signal stops after a whole step with
// a checkpoint, never after the last step.
#include "common/time_loop.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using cocoa::LoopClock;
using cocoa::Schedule;
using cocoa::Stepper;
using cocoa::TimeLoop;

namespace
{
  /// x'' = -x by the leapfrog (kick-drift-kick), a state that round-off
  /// would change if a restart lost a bit.
  struct Oscillator
  {
    double x = 1, v = 0;
  };

  class OscillatorStepper : public Stepper<Oscillator>
  {
  public:
    std::vector<std::string> *log = nullptr;
    Oscillator                s;
    void
    advance(const LoopClock &now, double dt) override
    {
      s.v -= 0.5 * dt * s.x;
      s.x += dt * s.v;
      s.v -= 0.5 * dt * s.x;
      if (log)
        log->push_back("step " + std::to_string(now.step));
    }
    const Oscillator &
    state() const override
    {
      return s;
    }
  };

  /// Logs Stepper::observed too, the end of a step the observers do not
  /// see (the DEM aggregate's closing gravity kick).
  class ObservedOscillator : public OscillatorStepper
  {
  public:
    void
    observed(const LoopClock &c) override
    {
      log->push_back("observed " + std::to_string(c.step));
    }
  };

  struct Stop : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };
} // namespace

TEST(Schedule, EveryIntervalWhenAndOrAt)
{
  EXPECT_FALSE(Schedule().active());
  EXPECT_FALSE(Schedule::every(0).due(0));
  EXPECT_TRUE(Schedule::every(3).due(0));
  EXPECT_TRUE(Schedule::every(3).due(6));
  EXPECT_FALSE(Schedule::every(3).due(7));
  // 0.1 s at 0.03 s: every 3 steps; an interval below one step: every step.
  EXPECT_TRUE(Schedule::interval(0.1, 0.03).due(9));
  EXPECT_FALSE(Schedule::interval(0.1, 0.03).due(10));
  EXPECT_TRUE(Schedule::interval(0.01, 0.03).due(1));
  EXPECT_FALSE(Schedule::interval(0, 0.03).active());
  EXPECT_TRUE(Schedule().or_at(5).due(5));
  EXPECT_FALSE(Schedule().or_at(5).due(4));
  EXPECT_TRUE(Schedule::every(4).or_at(5).due(8));
}

TEST(TimeLoop, OrderOfStepObserversProgressAndCheckpoints)
{
  std::vector<std::string> log;
  ObservedOscillator       stepper;
  stepper.log = &log;
  TimeLoop<Oscillator> loop(4, 0.5);
  loop.before_step(Schedule::every(2), [&](const LoopClock &c, const Oscillator &) {
    log.push_back("before " + std::to_string(c.step));
  });
  loop.after_step(Schedule::every(1), [&](const LoopClock &c, const Oscillator &) {
    log.push_back("after " + std::to_string(c.step));
  });
  // Due at 2 and 4: never after the last step (4).
  loop.checkpoint(Schedule::every(2), false, [&](const LoopClock &c, const Oscillator &) {
    log.push_back("checkpoint " + std::to_string(c.step));
  });
  loop.interrupt(
    [&] {
      log.push_back("poll");
      return 0;
    },
    [](int, const LoopClock &) {});
  cocoa::Progress progress("test", 4, false);
  loop.progress(
    progress,
    [&](const Oscillator &) {
      log.push_back("progress");
      return std::string();
    },
    Schedule::every(2));
  EXPECT_EQ(loop.run(stepper), 4u);
  const std::vector<std::string> expected = {
    "before 0",   "step 0",   "after 1", "observed 1",   "poll",       "step 1",  "after 2",
    "observed 2", "progress", "poll",    "checkpoint 2", "before 2",   "step 2",  "after 3",
    "observed 3", "poll",     "step 3",  "after 4",      "observed 4", "progress"};
  EXPECT_EQ(log, expected);
}

TEST(TimeLoop, ARestartFromACheckpointContinuesBitForBit)
{
  // Uninterrupted: 100 steps, x recorded after every 10th.
  std::vector<double>  whole, resumed;
  OscillatorStepper    a;
  TimeLoop<Oscillator> la(100, 0.1);
  la.after_step(Schedule::every(10),
                [&](const LoopClock &, const Oscillator &s) { whole.push_back(s.x); });
  la.run(a);

  // Interrupted at a signal after step 37 (no periodic checkpoint), resumed
  // from the state its checkpoint wrote.
  OscillatorStepper    b;
  Oscillator           saved;
  unsigned long        saved_step = 0;
  TimeLoop<Oscillator> lb(100, 0.1);
  lb.after_step(Schedule::every(10),
                [&](const LoopClock &, const Oscillator &s) { resumed.push_back(s.x); });
  lb.checkpoint(Schedule(), true, [&](const LoopClock &c, const Oscillator &s) {
    saved      = s;
    saved_step = c.step;
  });
  unsigned long polls = 0;
  lb.interrupt([&] { return ++polls == 37 ? 15 : 0; },
               [](int signal, const LoopClock &c) {
                 throw Stop("signal " + std::to_string(signal) + " after step " +
                            std::to_string(c.step));
               });
  EXPECT_THROW(lb.run(b), Stop);
  EXPECT_EQ(saved_step, 37u);
  EXPECT_EQ(resumed.size(), 3u);

  OscillatorStepper c;
  c.s = saved;
  lb.interrupt({}, {});
  EXPECT_EQ(lb.run(c, saved_step), 63u);
  ASSERT_EQ(resumed.size(), whole.size());
  for (std::size_t k = 0; k < whole.size(); ++k)
    EXPECT_EQ(resumed[k], whole[k]) << "record " << k; // bit for bit
  EXPECT_EQ(c.s.x, a.s.x);
  EXPECT_EQ(c.s.v, a.s.v);
  // And the loop took every step once: the leapfrog's discrete solution is
  // x_n = cos(n theta), cos theta = 1 - dt^2 / 2 (x_1 = 1 - dt^2 / 2 and
  // x_{n+1} - 2 x_n + x_{n-1} = -dt^2 x_n).
  EXPECT_NEAR(a.s.x, std::cos(100 * std::acos(1 - 0.5 * 0.1 * 0.1)), 1e-12);
}

TEST(TimeLoop, NoSignalPollOrCheckpointAfterTheLastStep)
{
  OscillatorStepper    s;
  TimeLoop<Oscillator> loop(5, 0.1);
  unsigned long        polls = 0, written = 0;
  loop.checkpoint(Schedule::every(1), true,
                  [&](const LoopClock &, const Oscillator &) { ++written; });
  loop.interrupt(
    [&] {
      ++polls;
      return 0;
    },
    [](int, const LoopClock &) {});
  loop.run(s);
  EXPECT_EQ(polls, 4u);
  EXPECT_EQ(written, 4u);
  // A restart at the end does nothing; one beyond it is a programming error.
  EXPECT_EQ(loop.run(s, 5), 0u);
  EXPECT_THROW(loop.run(s, 6), std::logic_error);
}

TEST(TimeLoop, AStopHandlerThatReturnsIsAnError)
{
  OscillatorStepper    s;
  TimeLoop<Oscillator> loop(5, 0.1);
  loop.interrupt([] { return 2; }, [](int, const LoopClock &) {});
  EXPECT_THROW(loop.run(s), std::logic_error);
}

namespace
{
  /// The same oscillator, many steps per call (as the DEM's parallel region
  /// does), ending itself once x first falls below @p end_below.
  class BatchOscillator : public cocoa::BatchStepper<Oscillator>
  {
  public:
    Oscillator    s;
    double        end_below   = -2; // never
    unsigned long calls       = 0;
    unsigned long checkpoints = 0;
    void
    advance_steps(const LoopClock &now, unsigned long n, double dt,
                  const std::function<bool(const LoopClock &)> &step_done) override
    {
      ++calls;
      for (unsigned long k = 0; k < n; ++k)
        {
          s.v -= 0.5 * dt * s.x;
          s.x += dt * s.v;
          s.v -= 0.5 * dt * s.x;
          if (!step_done({now.step + k + 1, (now.step + k + 1) * dt}))
            return;
        }
    }
    const Oscillator &
    state() const override
    {
      return s;
    }
    bool
    finished() const override
    {
      return s.x < end_below;
    }
    void
    checkpointed() override
    {
      ++checkpoints;
    }
  };
} // namespace

TEST(TimeLoop, ABatchStepperEqualsTheStepByStepOne)
{
  std::vector<double>  one, batch;
  OscillatorStepper    a;
  TimeLoop<Oscillator> la(50, 0.1);
  la.after_step(Schedule::every(5),
                [&](const LoopClock &, const Oscillator &s) { one.push_back(s.x); });
  la.run(a);
  BatchOscillator      b;
  TimeLoop<Oscillator> lb(50, 0.1);
  lb.after_step(Schedule::every(5),
                [&](const LoopClock &, const Oscillator &s) { batch.push_back(s.x); });
  unsigned long written = 0;
  lb.checkpoint(Schedule::every(20), false,
                [&](const LoopClock &, const Oscillator &) { ++written; });
  EXPECT_EQ(lb.run(b), 50u);
  EXPECT_EQ(b.calls, 1u); // one call for all steps
  EXPECT_EQ(batch, one);  // bit for bit
  EXPECT_EQ(written, 2u); // steps 20 and 40
  EXPECT_EQ(b.checkpoints, 2u);
  // Before-step observers need a step-by-step stepper.
  lb.before_step(Schedule::every(1), [](const LoopClock &, const Oscillator &) {});
  EXPECT_THROW(lb.run(b), std::logic_error);
}

TEST(TimeLoop, AFinishedStepperEndsTheRunWithoutACheckpointAfterIt)
{
  // x = cos(n theta) first falls below 0 at step 16 for dt = 0.1.
  BatchOscillator b;
  b.end_below = 0;
  TimeLoop<Oscillator>       loop(100, 0.1);
  std::vector<unsigned long> seen, written;
  unsigned long              progress_steps = 0;
  loop.after_step(Schedule::every(1),
                  [&](const LoopClock &c, const Oscillator &) { seen.push_back(c.step); });
  loop.checkpoint(Schedule::every(16), true,
                  [&](const LoopClock &c, const Oscillator &) { written.push_back(c.step); });
  loop.interrupt([] { return 0; }, [](int, const LoopClock &) {});
  cocoa::Progress progress("test", 100, false);
  loop.progress(
    progress,
    [&](const Oscillator &) {
      ++progress_steps;
      return std::string();
    },
    Schedule::every(4));
  const unsigned long done = loop.run(b);
  EXPECT_EQ(done, 16u);
  EXPECT_EQ(seen.size(), 16u);
  EXPECT_LT(b.s.x, 0);
  EXPECT_TRUE(written.empty());  // due at 16, but the run ended there
  EXPECT_EQ(progress_steps, 4u); // steps 4, 8, 12, 16
}

TEST(TimeLoop, WallTimeGoesToTheNamedPartsAndNotToTheBatchStepper)
{
  // An after-step observer that sleeps 10 ms at each of 5 steps: at least
  // 50 ms under its name; a batch stepper's own time excludes it (the
  // oscillator's 50 steps take microseconds); unnamed observers share a name.
  const auto nap = [](const LoopClock &, const Oscillator &) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  };
  for (const bool batch : {false, true})
    {
      TimeLoop<Oscillator> loop(50, 0.1);
      loop.account_time();
      loop.after_step(Schedule::every(10), nap, "napping");
      loop.after_step(Schedule::every(25), nap);
      loop.interrupt([] { return 0; }, [](int, const LoopClock &) {});
      BatchOscillator   b;
      OscillatorStepper a;
      if (batch)
        loop.run(b);
      else
        loop.run(a);
      const cocoa::LoopTimes &t = loop.times();
      EXPECT_GE(t.of("napping"), 0.05) << (batch ? "batch" : "step by step");
      EXPECT_GE(t.of("observers"), 0.02);
      EXPECT_GE(t.of("step"), 0.0);
      EXPECT_LT(t.of("step"), 0.02); // not the observers' 70 ms
      EXPECT_GE(t.of("signal poll"), 0.0);
      EXPECT_EQ(t.of("checkpoint"), 0.0); // never ran
      EXPECT_EQ(t.calls("napping"), 5u);
      EXPECT_EQ(t.calls("observers"), 2u);
      EXPECT_EQ(t.calls("step"), batch ? 1u : 50u);
      EXPECT_NEAR(t.besides_step(), t.of("napping") + t.of("observers") + t.of("signal poll"),
                  1e-12);
      // The parts in the order they first took time (a batch stepper's once
      // its call returned).
      EXPECT_EQ(batch ? t.all().back().first : t.all().front().first, "step");
    }
}

TEST(TimeLoop, WithoutAccountingNoPartIsTimed)
{
  TimeLoop<Oscillator> loop(10, 0.1);
  loop.after_step(
    Schedule::every(1), [](const LoopClock &, const Oscillator &) {}, "named");
  OscillatorStepper a;
  loop.run(a);
  EXPECT_TRUE(loop.times().all().empty());
}

TEST(TimeLoop, ABatchStepperStoppedBySignalKeepsItsStepTimeApart)
{
  // A stop (it throws out of the stepper's call) after a 20 ms checkpoint:
  // the checkpoint's time is its own, not the step's.
  TimeLoop<Oscillator> loop(50, 0.1);
  loop.account_time();
  loop.checkpoint(Schedule(), true, [](const LoopClock &, const Oscillator &) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  });
  loop.interrupt([] { return 15; }, [](int, const LoopClock &) { throw Stop("stop"); });
  BatchOscillator b;
  EXPECT_THROW(loop.run(b), Stop);
  EXPECT_GE(loop.times().of("checkpoint"), 0.02);
  EXPECT_LT(loop.times().of("step"), 0.01);
}
