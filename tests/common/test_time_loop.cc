// The common time loop (src/common/time_loop.h): the order of the stepper,
// the observers, the checkpoints and the signal stop; a restart from a
// checkpoint continues bit for bit; a signal stops after a whole step with
// a checkpoint, never after the last step.
#include "common/time_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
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
  OscillatorStepper        stepper;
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
  EXPECT_EQ(loop.run(stepper), 4u);
  const std::vector<std::string> expected = {
    "before 0",     "step 0",   "after 1", "poll",    "step 1", "after 2", "poll",
    "checkpoint 2", "before 2", "step 2",  "after 3", "poll",   "step 3",  "after 4"};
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
