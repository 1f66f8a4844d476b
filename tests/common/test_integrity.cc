// Integrity of exchange files: SHA-256 against the FIPS 180-4 examples, and
// the checksums a finished stage records, checked by every reader.
#include "common/csv.h"
#include "common/error.h"
#include "common/file_integrity.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/output_directory.h"
#include "common/sha256.h"

#include <gtest/gtest.h>

#include "../common/input_error.h"

#include <filesystem>
#include <fstream>

using namespace cocoa;
using cocoa::testing::input_error_of;
namespace fs = std::filesystem;

TEST(Sha256, StandardExamples)
{
  // FIPS 180-4 examples (NIST CSRC "SHA256.pdf", "SHA2_Additional.pdf").
  EXPECT_EQ(sha256_string(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_string("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_string("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_string(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Fed in uneven pieces, the same digest.
  Sha256            s;
  const std::string m(1000000, 'a');
  for (std::size_t i = 0, k = 1; i < m.size(); i += k, k = k % 97 + 1)
    s.add(m.data() + i, std::min(k, m.size() - i));
  EXPECT_EQ(s.hex(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

namespace
{
  /// A finished stage "writer" in @p dir with a table, an HDF5 file and a
  /// JSON file; returns the manifest's path.
  std::string
  finished_stage(const std::string &dir, bool finish = true)
  {
    fs::remove_all(dir);
    OutputDirectory out(dir, "writer", "set A = 1\n", MPI_COMM_WORLD);
    CsvWriter       t({"time_s", "value_m"});
    t.row({0.5, 1e-3});
    t.write(out.file("table.csv"));
    {
      H5Writer h(out.file("data.h5"));
      h.write("x", std::vector<double>(1000, 1.5), "m");
      h.close();
    }
    write_file_atomically(out.file("summary.json"), JsonObject().add("mass_kg", 2.0).str());
    if (finish)
      out.finish();
    return out.path("writer.run.json");
  }

  /// Flip @p n bytes of @p path from byte @p at on.
  void
  flip(const std::string &path, std::size_t at, std::size_t n)
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    for (std::size_t i = at; i < at + n; ++i)
      {
        f.seekg(i);
        const char c = char(f.get() ^ 0x5a);
        f.seekp(i);
        f.put(c);
      }
  }
} // namespace

TEST(Integrity, FinishedStageRecordsChecksums)
{
  const std::string manifest = finished_stage("integrity_ok");
  const auto        sums     = recorded_checksums(manifest);
  ASSERT_EQ(sums.size(), 3u);
  EXPECT_EQ(sums[0].first, "table.csv");
  EXPECT_EQ(sums[0].second, file_checksum("integrity_ok/table.csv"));
  EXPECT_EQ(sums[0].second.rfind("sha256:", 0), 0u);
  // Intact files read.
  EXPECT_EQ(input_error_of([] { CsvTable("integrity_ok/table.csv"); }), "");
  EXPECT_EQ(input_error_of([] { H5Reader("integrity_ok/data.h5").read("x"); }), "");
  EXPECT_EQ(input_error_of([] { read_flat_json("integrity_ok/summary.json"); }), "");
}

TEST(Integrity, ChangedFilesStopTheReader)
{
  finished_stage("integrity_bad");
  // One changed digit in a table (a hand edit), bytes flipped in the
  // middle of the HDF5 file's data, a JSON value edited.
  {
    std::string text = read_text_file("integrity_bad/table.csv");
    text[text.size() - 2] = '2';
    std::ofstream("integrity_bad/table.csv") << text;
  }
  flip("integrity_bad/data.h5", fs::file_size("integrity_bad/data.h5") / 2, 200);
  std::ofstream("integrity_bad/summary.json") << "{\"mass_kg\": 3}\n";
  for (const char *name : {"table.csv", "data.h5", "summary.json"})
    {
      const std::string path = std::string("integrity_bad/") + name;
      const std::string msg  = input_error_of([&] {
        if (fs::path(path).extension() == ".csv")
          CsvTable t(path);
        else if (fs::path(path).extension() == ".h5")
          H5Reader(path).read("x");
        else
          read_flat_json(path);
      });
      EXPECT_NE(msg.find("'" + path + "' is not the file its stage wrote"), std::string::npos)
        << name << ": " << msg;
      EXPECT_NE(msg.find("stage 'writer'"), std::string::npos) << msg;
      EXPECT_NE(msg.find("writer.run.json"), std::string::npos) << msg;
    }
}

TEST(Integrity, UnfinishedStagesAndOtherFilesAreNotChecked)
{
  // A stage still running records no checksums: its files are not checked.
  finished_stage("integrity_running", false);
  std::ofstream("integrity_running/table.csv") << "time_s,value_m\n0.5,0.002\n";
  EXPECT_EQ(input_error_of([] { CsvTable("integrity_running/table.csv"); }), "");
  // A file no manifest lists (given by the user) is not checked either.
  finished_stage("integrity_other");
  std::ofstream("integrity_other/mine.csv") << "time_s,value_m\n0.5,0.002\n";
  EXPECT_EQ(input_error_of([] { CsvTable("integrity_other/mine.csv"); }), "");
  // A rerun of the same stage in the folder (manifest "running") drops the
  // old record until it finishes.
  {
    OutputDirectory again("integrity_other", "writer", "set A = 1\n", MPI_COMM_WORLD);
    EXPECT_TRUE(recorded_checksums(again.path("writer.run.json")).empty());
  }
}

TEST(Integrity, Fletcher32CatchesDamagedDataWithoutAManifest)
{
  // A file outside any stage's folder: HDF5's own checksum of each chunk.
  fs::remove_all("integrity_loose");
  fs::create_directories("integrity_loose");
  const std::string path = "integrity_loose/data.h5";
  {
    H5Writer h(path);
    h.write("x", std::vector<double>(1000, 1.5), "m");
    h.close();
  }
  const std::string bytes = read_text_file(path);
  const double      v     = 1.5;
  const auto        at    = bytes.find(std::string(reinterpret_cast<const char *>(&v), 8));
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(input_error_of([&] { H5Reader(path).read("x"); }), "");
  flip(path, at + 800, 200);
  const std::string msg = input_error_of([&] { H5Reader(path).read("x"); });
  EXPECT_NE(msg.find("'" + path + "'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Fletcher32"), std::string::npos) << msg;
}
