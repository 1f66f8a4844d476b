// Exchange-file I/O: round trips and the checks on malformed files.
#include "common/csv.h"
#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/output_directory.h"
#include "common/surface_receivers.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <iterator>
#include <thread>

#include <filesystem>
#include <fstream>

using namespace cocoa;

TEST(Csv, RoundTripAndTruncation)
{
  CsvWriter w({"time_s", "value_m"});
  w.row({0.5, 1e-3});
  w.row({1.0, 2e-3});
  w.write("t.csv");
  CsvTable t("t.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(t.column("value_m")[1], 2e-3);
  EXPECT_THROW(t.column("nope"), InputError);
  std::ofstream("bad.csv") << "a,b\n1,2\n3\n";
  EXPECT_THROW(CsvTable("bad.csv"), InputError);
}

TEST(Hdf5, RoundTripAndMissingDataset)
{
  {
    H5Writer w("t.h5");
    w.write("group/x", {1, 2, 3, 4, 5, 6}, {2, 3}, "m");
    w.attribute("stage", "test");
    w.close();
  }
  H5Reader r("t.h5");
  const Array a = r.read("group/x", 2);
  ASSERT_EQ(a.shape.size(), 2u);
  EXPECT_EQ(a.shape[1], 3u);
  EXPECT_DOUBLE_EQ(a.data[4], 5);
  EXPECT_EQ(r.string_attribute("stage"), "test");
  EXPECT_THROW(r.read("group/y"), InputError);
  EXPECT_THROW(r.read("group/x", 3), InputError);
  std::ofstream("fake.h5") << "not hdf5";
  EXPECT_THROW(H5Reader("fake.h5"), InputError);
}

TEST(SurfaceReceivers, RoundTripAndMalformedFiles)
{
  // Two receivers, three samples.
  SurfaceHistory h;
  h.time        = {0, 0.1, 0.2};
  h.position    = {84, 0, 0, 0, 84, 0};
  h.theta_deg   = {0, 90};
  h.azimuth_deg = {0, 0};
  h.depth       = {0, 1};
  h.velocity    = {0, 0, 0, 0, 0, 0, 2e-3, 0, 0, 0, 5e-4, 0, 1e-3, 0, 0, 0, 2e-3, 0};
  h.displacement.assign(18, 0.0);
  h.acceleration.assign(18, 1.0);
  h.project_radial({1, 0, 0, 0, 1, 0});
  EXPECT_DOUBLE_EQ(h.radial_velocity[2 * 2 + 1], 2e-3);
  const ReceiverSummary s = summarize(h, ReceiverThresholds{});
  EXPECT_DOUBLE_EQ(s.peak_vr[0], 2e-3);
  write_surface_history("sh.h5", h, "test", "two receivers");
  write_surface_summary("ss.csv", h, s);
  const SurfaceHistory r = read_surface_history("sh.h5");
  EXPECT_EQ(r.velocity, h.velocity);
  EXPECT_EQ(r.radial_velocity, h.radial_velocity);
  EXPECT_EQ(read_surface_summary("ss.csv").column("peak_vr_m_s")[1], 2e-3);
  // A wrong shape, a missing dataset and times that do not increase are
  // refused, naming the dataset.
  auto expect_refused = [](const std::string &path, const std::string &what) {
    try
      {
        (void)read_surface_history(path);
        ADD_FAILURE() << path << " was accepted";
      }
    catch (const InputError &e)
      {
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      }
  };
  SurfaceHistory bad = h;
  bad.time = {0, 0.2, 0.1};
  write_surface_history("bad_time.h5", bad, "test", "");
  expect_refused("bad_time.h5", "'time'");
  {
    H5Writer w("bad_shape.h5");
    w.write("time", h.time, "s");
    w.write("receivers/theta_deg", h.theta_deg, "deg");
    w.write("receivers/position", h.position, {3, 2}, "m");
    w.close();
  }
  expect_refused("bad_shape.h5", "receivers/position");
  {
    H5Writer w("missing.h5");
    w.write("time", h.time, "s");
    w.write("receivers/theta_deg", h.theta_deg, "deg");
    w.write("receivers/position", h.position, {2, 3}, "m");
    w.close();
  }
  expect_refused("missing.h5", "receivers/azimuth_deg");
  std::ofstream("no_columns.csv") << "theta_deg,depth_m\n1,2\n";
  EXPECT_THROW(read_surface_summary("no_columns.csv"), InputError);
}

TEST(Json, FlatRoundTrip)
{
  JsonObject j;
  j.add("a_m", 1.5).add("name", "x\"y");
  write_file_atomically("t.json", j.str());
  const auto kv = read_flat_json("t.json");
  ASSERT_EQ(kv.size(), 3u); // and the provenance
  EXPECT_EQ(kv[2].first, "provenance");
  EXPECT_EQ(kv[0].second, "1.5");
  EXPECT_EQ(kv[1].second, "x\"y");
}

TEST(OutputDirectory, RefusesToMixRuns)
{
  namespace fs = std::filesystem;
  fs::remove_all("outdir");
  {
    OutputDirectory o("outdir", "test", "set A = 1\n", MPI_COMM_WORLD);
    write_file_atomically(o.file("result.txt"), "first");
    o.finish();
  }
  // Same parameters: allowed (the run is repeated), and complete when done.
  {
    OutputDirectory o("outdir", "test", "set A = 1\n", MPI_COMM_WORLD);
    EXPECT_FALSE(OutputDirectory::is_complete("outdir", "test", o.parameter_hash()));
    o.finish();
    EXPECT_TRUE(OutputDirectory::is_complete("outdir", "test", o.parameter_hash()));
  }
  // Different parameters: refused, and the earlier result is untouched.
  EXPECT_THROW(OutputDirectory("outdir", "test", "set A = 2\n", MPI_COMM_WORLD),
               InputError);
  EXPECT_TRUE(fs::exists("outdir/result.txt"));
  // With overwrite, the old run's listed outputs are removed first.
  {
    OutputDirectory o("outdir", "test", "set A = 2\n", MPI_COMM_WORLD, true);
    EXPECT_FALSE(fs::exists("outdir/result.txt"));
  }
}

TEST(AtomicFile, UncommittedLeavesNothing)
{
  namespace fs = std::filesystem;
  {
    AtomicFile f("atomic.txt");
    std::ofstream(f.temp()) << "partial";
  }
  EXPECT_FALSE(fs::exists("atomic.txt"));
}

TEST(OutputDirectory, RemovesTheTemporaryOfAZombieAndKeepsALiveOnes)
{
  // A child that has exited but is not reaped (a zombie, as a killed MPI
  // rank is until its parent reaps it) writes nothing any more: its
  // temporary goes; that of a live process (the parent of this test) stays.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0)
    ::_exit(0);
  for (int k = 0; k < 500; ++k) // until it is a zombie (at most 5 s)
    {
      std::ifstream stat("/proc/" + std::to_string(child) + "/stat");
      std::string   text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
      if (text.find(") Z") != std::string::npos)
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  std::filesystem::remove_all("zombie_dir");
  std::filesystem::create_directories("zombie_dir");
  const std::string dead = "zombie_dir/a.h5.tmp-" + std::to_string(child);
  const std::string live = "zombie_dir/b.h5.tmp-" + std::to_string(::getppid());
  std::ofstream(dead) << "half";
  std::ofstream(live) << "half";
  {
    OutputDirectory o("zombie_dir", "test", "set A = 1\n", MPI_COMM_WORLD);
  }
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(live));
  ::waitpid(child, nullptr, 0);
}
