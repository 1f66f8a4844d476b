// Coupling/Floor/Source = aggregate (issue 17, item 6): the fixed-width theta
// bins of scattered receivers, the checks of an aggregate run's folder
// (missing files, missing receivers, another stage's file, another body),
// each naming the file, and the report's summary without a wave stage.
#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/output_directory.h"
#include "common/surface_receivers.h"
#include "coupling/aggregate_source.h"
#include "coupling/fixed_width_bins.h"
#include "coupling/run_summary.h"

#include <gtest/gtest.h>

#include "../common/input_error.h"
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <functional>

using namespace cocoa;
using namespace cocoa::coupling;
using cocoa::testing::input_error_of;
namespace fs = std::filesystem;

namespace
{
  const BodyToMatch body{84, 4.83e9, 1.5e7};

  /// An aggregate run's folder: a surface_history.h5 written by @p stage with
  /// 12 receivers spread over theta, and a system.json of the body.
  std::string
  make_run(const std::string &name, const std::string &stage, const BodyToMatch &b)
  {
    const std::string dir = fs::absolute("aggregate_source_test/" + name).string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::size_t     nr = 12;
    cocoa::SurfaceHistory h;
    h.time = {0, 1e-3, 2e-3};
    for (std::size_t r = 0; r < nr; ++r)
      {
        const double th = 180.0 * (r + 0.5) / nr;
        h.theta_deg.push_back(th);
        h.azimuth_deg.push_back(0);
        h.depth.push_back(r % 2 ? 6.0 : 2.0);
        h.position.insert(h.position.end(),
                          {84 * std::sin(th * M_PI / 180), 0, 84 * std::cos(th * M_PI / 180)});
      }
    h.displacement.assign(3 * nr * 3, 0.0);
    h.velocity = h.acceleration = h.displacement;
    h.radial_displacement.assign(3 * nr, 0.0);
    h.radial_velocity = h.radial_acceleration = h.radial_displacement;
    write_surface_history(dir + "/surface_history.h5", h, stage, "test");
    write_file_atomically(dir + "/system.json", JsonObject()
                                                  .add("momentum_kg_m_s", b.momentum_kg_m_s)
                                                  .add("dimorphos_radius_m", b.radius_m)
                                                  .add("dimorphos_mass_kg", b.mass_kg)
                                                  .str());
    return dir;
  }

  bool
  has(const std::string &text, const std::string &part)
  {
    return text.find(part) != std::string::npos;
  }
} // namespace

TEST(FixedWidthBins, EdgesAreasAndReceivers)
{
  EXPECT_TRUE(divides_half_circle(10));
  EXPECT_TRUE(divides_half_circle(180));
  EXPECT_FALSE(divides_half_circle(7));
  EXPECT_FALSE(divides_half_circle(0));
  // theta 30 opens the second bin; 180 falls in the last; one receiver is
  // deeper than the limit.
  const std::vector<double> theta{0, 29.9, 30, 45, 75, 100, 125, 150, 180, 170};
  const std::vector<double> depth{1, 1, 1, 9, 1, 1, 1, 1, 1, 1};
  const auto                bins = fixed_width_bins(theta, depth, 7, 30, 84, "f.h5");
  ASSERT_EQ(bins.size(), 6u);
  double area = 0;
  for (std::size_t b = 0; b < bins.size(); ++b)
    {
      EXPECT_DOUBLE_EQ(bins[b].lo_deg, 30.0 * b);
      EXPECT_DOUBLE_EQ(bins[b].hi_deg, 30.0 * (b + 1));
      EXPECT_DOUBLE_EQ(bins[b].theta_deg, 30.0 * b + 15);
      area += bins[b].area_m2;
    }
  EXPECT_NEAR(area, 4 * M_PI * 84 * 84, 1e-9 * area);
  EXPECT_EQ(bins[0].receivers, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(bins[1].receivers, (std::vector<std::size_t>{2})); // 45 deg is too deep
  EXPECT_EQ(bins[2].receivers, (std::vector<std::size_t>{4}));
  EXPECT_EQ(bins[5].receivers, (std::vector<std::size_t>{7, 8, 9}));
  // A band without a receiver stops, naming the file and the band.
  const std::string e =
    input_error_of([&] { fixed_width_bins(theta, depth, 7, 10, 84, "agg/surface_history.h5"); });
  EXPECT_TRUE(has(e, "'agg/surface_history.h5'")) << e;
  EXPECT_TRUE(has(e, "10-20 deg")) << e;
  EXPECT_TRUE(has(e, "Bin width")) << e;
}

TEST(AggregateSource, AcceptsARunOfThePipelinesBody)
{
  const AggregateRun       run(make_run("good", "dem", body));
  const AggregateReceivers r = check_aggregate_run(run, body);
  EXPECT_EQ(r.theta_deg.size(), 12u);
  EXPECT_DOUBLE_EQ(r.end_time_s, 2e-3);
  EXPECT_EQ(fixed_width_bins(r.theta_deg, r.depth, 7, 30, 84, run.history).size(), 6u);
  // Only the shallow half (2 m deep): one receiver per 30 deg band.
  for (const auto &b : fixed_width_bins(r.theta_deg, r.depth, 3, 30, 84, run.history))
    EXPECT_EQ(b.receivers.size(), 1u);
}

TEST(AggregateSource, RefusesMissingFilesNamingThem)
{
  const std::string missing = fs::absolute("aggregate_source_test/none").string();
  std::string       e = input_error_of([&] { check_aggregate_run(AggregateRun(missing), body); });
  EXPECT_TRUE(has(e, "'" + missing + "' does not exist")) << e;

  const AggregateRun run(make_run("no_system", "dem", body));
  fs::remove(run.system);
  e = input_error_of([&] { check_aggregate_run(run, body); });
  EXPECT_TRUE(has(e, "'" + run.system + "' is missing")) << e;
}

TEST(AggregateSource, RefusesMissingReceiversNamingTheFile)
{
  // A file with times but no receiver datasets.
  const AggregateRun run(make_run("no_receivers", "dem", body));
  {
    H5Writer h5(run.history);
    h5.attribute("stage", "dem");
    h5.write("time", {0, 1e-3, 2e-3}, "s");
  }
  std::string e = input_error_of([&] { check_aggregate_run(run, body); });
  EXPECT_TRUE(has(e, "'" + run.history + "' has no dataset 'receivers/theta_deg'")) << e;

  // No grain near enough to the surface to be a receiver.
  const AggregateRun empty(make_run("zero_receivers", "dem", body));
  {
    H5Writer h5(empty.history);
    h5.attribute("stage", "dem");
    h5.write("time", {0, 1e-3, 2e-3}, "s");
    for (const char *d : {"receivers/theta_deg", "receivers/depth"})
      h5.write(d, {}, {0}, "-");
    for (const char *d : {"radial/velocity", "radial/displacement"})
      h5.write(d, {}, {3, 0}, "-");
  }
  e = input_error_of([&] { check_aggregate_run(empty, body); });
  EXPECT_TRUE(has(e, "'" + empty.history + "' has no receivers")) << e;

  // The wave stage's file is not an aggregate run.
  const AggregateRun wave(make_run("wave", "wave", body));
  e = input_error_of([&] { check_aggregate_run(wave, body); });
  EXPECT_TRUE(has(e, "'" + wave.history + "' was not written by the DEM aggregate")) << e;
}

TEST(AggregateSource, RefusesAnotherBodyNamingTheFileAndTheEntry)
{
  BodyToMatch other = body;
  other.radius_m    = 90;
  const AggregateRun big(make_run("radius", "dem", other));
  std::string        e = input_error_of([&] { check_aggregate_run(big, body); });
  EXPECT_TRUE(has(e, "'" + big.system + "' was made for another body")) << e;
  EXPECT_TRUE(has(e, "System/Dimorphos/Radius")) << e;

  other         = body;
  other.mass_kg = 5e9;
  const AggregateRun heavy(make_run("mass", "dem", other));
  e = input_error_of([&] { check_aggregate_run(heavy, body); });
  EXPECT_TRUE(has(e, "System/Dimorphos/Mass")) << e;

  other                 = body;
  other.momentum_kg_m_s = 3e7;
  const AggregateRun hit(make_run("momentum", "dem", other));
  e = input_error_of([&] { check_aggregate_run(hit, body); });
  EXPECT_TRUE(has(e, "System/Projectile")) << e;
}

TEST(AggregateSource, SummaryTakesTheWaveNumbersFromTheFloor)
{
  // A run's folder with the files summary_json reads, the floor fed by an
  // aggregate (no wave folder).
  const std::string root = fs::absolute("aggregate_source_test/summary").string();
  fs::remove_all(root);
  for (const char *d : {"ejecta", "floor", "photometry"})
    fs::create_directories(root + "/" + d);
  write_file_atomically(root + "/ejecta/ejecta_summary.json",
                        JsonObject()
                          .add("lofted_mass_kg", 2.0)
                          .add("fraction_above_escape", 0.5)
                          .add("fraction_above_system_escape", 0.25)
                          .add("escape_speed_m_s", 0.09)
                          .add("n_macro_particles", 10.0)
                          .str());
  write_file_atomically(root + "/floor/floor_summary.json",
                        JsonObject()
                          .add("source", "aggregate")
                          .add("aggregate_run", "/some/aggregate")
                          .add("max_peak_vr_m_s", 0.078)
                          .add("n_bins", 6.0)
                          .add("n_bins_run", 5.0)
                          .add("n_bins_truncated", 6.0)
                          .add("record_end_s", 1.2)
                          .str());
  write_file_atomically(root + "/photometry/optical_depth.csv",
                        "time_s,height_m,tau,transmission\n100,1,0.1,0.9\n200,1,0.3,0.7\n");
  write_file_atomically(root + "/photometry/lightcurve.csv",
                        "days_after_impact,delta_mag\n1,-0.5\n2,-0.1\n");
  const std::string text = summary_json(root);
  const auto        j    = nlohmann::json::parse(text);
  EXPECT_DOUBLE_EQ(j["max_peak_vr_m_s"].get<double>(), 0.078);
  EXPECT_DOUBLE_EQ(j["wave_end_time_s"].get<double>(), 1.2);
  EXPECT_TRUE(j["shaken_area_m2"].is_null());
  EXPECT_EQ(j["floor_source"].get<std::string>(), "aggregate");
  EXPECT_EQ(j["aggregate_run"].get<std::string>(), "/some/aggregate");
  EXPECT_DOUBLE_EQ(j["peak_brightening_mag"].get<double>(), -0.5);
  EXPECT_NEAR(j["optical_depth_layer"].get<double>(), 0.234, 1e-12);
}
