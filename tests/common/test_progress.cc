// The time-left estimate of the progress lines, also after a resume.
#include "common/progress.h"

#include <gtest/gtest.h>

using cocoa::Progress;

TEST(Progress, TimeLeftCountsFromTheFirstStepOfThisRun)
{
  // 100 s for steps 0..250 of 1000: 300 s left.
  EXPECT_DOUBLE_EQ(Progress::time_left(100, 0, 250, 1000), 300);
  // Resumed at step 900 of 1000: 10 s for 50 steps, 50 steps left: 10 s
  // (counted from step 0, 10 s for 950 steps would give 0.53 s).
  EXPECT_DOUBLE_EQ(Progress::time_left(10, 900, 950, 1000), 10);
  // Nothing to estimate before the first step, nothing left at the end.
  EXPECT_DOUBLE_EQ(Progress::time_left(5, 900, 900, 1000), 0);
  EXPECT_DOUBLE_EQ(Progress::time_left(5, 0, 1000, 1000), 0);
}
