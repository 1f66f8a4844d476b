// A run's identity: the same physics in other folders or on other thread
// counts is the same run; any physical entry or input changes it.
#include "common/run_identity.h"

#include <gtest/gtest.h>

#include <algorithm>

using cocoa::run_identity;

namespace
{
  std::string
  box(const std::string &root, int threads, double young = 1e7, const std::string &table = "ab")
  {
    return "set Output directory = " + root + "/dem/theta_030.0\n"
           "subsection DEM\n"
           "  set Threads = " + std::to_string(threads) + "\n"
           "  subsection Contact\n"
           "    set Young modulus = " + std::to_string(young) + "\n"
           "  end\n"
           "  subsection Floor\n"
           "    set Table file    = " + root + "/floor/theta_030.0.csv\n"
           "  end\n"
           "end\n"
           "# input " + root + "/floor/theta_030.0.csv " + table + "\n";
  }

  std::string
  identity(const std::string &text, const std::string &root)
  {
    return run_identity(text, {{root, "<output>"}});
  }
} // namespace

TEST(RunIdentity, FoldersAndThreadsDoNotCount)
{
  const std::string a = identity(box("/scratch/a/results", 1), "/scratch/a/results");
  EXPECT_EQ(a, identity(box("/home/u/run2", 8), "/home/u/run2"));
  EXPECT_EQ(a.find("Threads"), std::string::npos);
  EXPECT_NE(a.find("set Table file    = <output>/floor/theta_030.0.csv"), std::string::npos) << a;
  EXPECT_NE(a.find("# input <output>/floor/theta_030.0.csv ab"), std::string::npos) << a;
  // A folder that only starts like the root is not the root.
  EXPECT_NE(identity("set File = /scratch/a/results2/x\n", "/scratch/a/results"),
            identity("set File = /scratch/b/results2/x\n", "/scratch/b/results"));
}

TEST(RunIdentity, PhysicsAndInputsCount)
{
  const std::string a = identity(box("r", 1), "r");
  EXPECT_NE(a, identity(box("r", 1, 2e7), "r"));      // a contact modulus
  EXPECT_NE(a, identity(box("r", 1, 1e7, "cd"), "r")); // the table's contents
  // A Threads entry of another section is physics as far as we know.
  EXPECT_NE(identity("subsection Wave\n  set Threads = 1\nend\n", "r"),
            identity("subsection Wave\n  set Threads = 2\nend\n", "r"));
}

TEST(RunIdentity, WaveCheckpointsDoNotCount)
{
  // When the wave checkpoints leaves its results bit for bit as they are
  // (wave.checkpoint), so a resubmission with another interval reuses them.
  auto wave = [](const std::string &interval, const std::string &at_signal, double end) {
    return identity("subsection Wave\n  subsection Checkpoint\n    set At signal = " +
                      at_signal + "\n    set Interval = " + interval +
                      "\n  end\n  subsection Time stepping\n    set End time = " +
                      std::to_string(end) + "\n  end\nend\n",
                    "r");
  };
  EXPECT_EQ(wave("0", "true", 3), wave("0.5", "false", 3));
  EXPECT_NE(wave("0", "true", 3), wave("0", "true", 4)); // the end time is physics
}

TEST(RunIdentity, DispersionCheckpointsDoNotCount)
{
  // When the dispersion checkpoints leaves its results bit for bit as they
  // are (dispersion.checkpoint), so a resubmission with another interval
  // reuses them (and its checkpoint); Resume and the physics count.
  auto dispersion = [](const std::string &interval, const std::string &at_signal,
                       const std::string &tolerance) {
    return identity("subsection Dispersion\n  subsection Checkpoint\n    set At signal = " +
                      at_signal + "\n    set Interval = " + interval +
                      "\n  end\n  subsection Late phase\n    set Tolerance = " + tolerance +
                      "\n  end\nend\n",
                    "r");
  };
  EXPECT_EQ(dispersion("0", "true", "1e-9"), dispersion("30", "false", "1e-9"));
  EXPECT_EQ(dispersion("0", "true", "1e-9").find("Interval"), std::string::npos);
  EXPECT_NE(dispersion("0", "true", "1e-9"), dispersion("0", "true", "1e-10"));
}

TEST(RunIdentity, TheOneListOfNonPhysicsEntries)
{
  // The standalone apps (common/application.cc) and the pipeline leave out
  // the same entries: the default of run_identity() is that list.
  const auto &list = cocoa::non_physics_entries();
  for (const std::string e : {"DEM/Threads", "Wave/Checkpoint/Interval",
                              "Wave/Time stepping/Progress interval",
                              "DEM/Output/Progress interval", "Dispersion/Checkpoint/Interval"})
    EXPECT_NE(std::find(list.begin(), list.end(), e), list.end()) << e;
  for (const std::string e : {"Wave/Checkpoint/Resume", "DEM/Checkpoint/Interval"})
    EXPECT_EQ(std::find(list.begin(), list.end(), e), list.end()) << e;
  auto wave = [](const std::string &progress, const std::string &end) {
    return identity("set Output directory = r/wave\nsubsection Wave\n  subsection Time stepping\n"
                    "    set End time = " + end + "\n    set Progress interval = " + progress +
                      "\n  end\nend\n",
                    "r");
  };
  EXPECT_EQ(wave("10", "3"), wave("0.5", "3"));
  EXPECT_NE(wave("10", "3"), wave("10", "4"));
}
