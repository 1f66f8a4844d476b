// JSON files on nlohmann-json and the provenance of every result file: what
// is recorded, and that content_hash() ignores it but nothing else.
#include "common/error.h"
#include "common/hash.h"
#include "common/hdf5_file.h"
#include "common/interrupt.h"
#include "common/json.h"
#include "common/output_directory.h"
#include "common/provenance.h"
#include "common/version.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

using namespace cocoa;

TEST(Json, StringArraysEscapesAndNull)
{
  const std::string odd = "quote \" backslash \\ newline \n tab \t bell \a \xc3\xa9";
  JsonObject        inner;
  inner.add("depth_m", 2.0);
  JsonObject j;
  j.add("a_m", 0.1)
    .add("name", odd)
    .add("files", std::vector<std::string>{"a.h5", "b \"c\".csv", ""})
    .add("values", std::vector<double>{1.0 / 3.0, std::nan("")})
    .add("ok", true)
    .add("inner", inner);
  write_file_atomically("j.json", j.str());
  const auto r = read_json("j.json");
  EXPECT_EQ(r["a_m"].get<double>(), 0.1); // round trip to the last bit
  EXPECT_EQ(r["name"].get<std::string>(), odd);
  EXPECT_EQ(r["files"].get<std::vector<std::string>>(),
            (std::vector<std::string>{"a.h5", "b \"c\".csv", ""}));
  EXPECT_EQ(r["values"][0].get<double>(), 1.0 / 3.0);
  EXPECT_TRUE(r["values"][1].is_null());
  EXPECT_EQ(r["inner"]["depth_m"].get<double>(), 2.0);
  // The members in the order added, then the provenance.
  std::vector<std::string> keys;
  for (const auto &[k, v] : r.items())
    keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"a_m", "name", "files", "values", "ok", "inner",
                                            "provenance"}));
  const auto kv = read_flat_json("j.json");
  EXPECT_EQ(kv[1].second, odd);
  EXPECT_EQ(std::stod(kv[0].second), 0.1);
}

TEST(Json, TruncatedFileIsNamed)
{
  std::ofstream("cut.json") << "{\n  \"a\": 1,\n  \"b\": \"x";
  try
    {
      read_json("cut.json");
      FAIL() << "a truncated file was accepted";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("cut.json"), std::string::npos) << e.what();
    }
}

TEST(Provenance, RecordedInJsonAndHdf5)
{
  set_parameters_hash("0123456789abcdef");
  JsonObject j;
  j.add("x", 1.0);
  write_file_atomically("p.json", j.str());
  const auto p = read_json("p.json")["provenance"];
  EXPECT_EQ(p["cocoa_version"].get<std::string>(), version());
  EXPECT_EQ(p["cocoa_revision"].get<std::string>(), revision());
  EXPECT_FALSE(std::string(revision()).empty());
  EXPECT_EQ(p["parameters_hash"].get<std::string>(), "0123456789abcdef");
  EXPECT_TRUE(std::regex_match(p["created_utc"].get<std::string>(),
                               std::regex(R"(20\d\d-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  {
    H5Writer w("p.h5");
    w.write("x_m", {1.0, 2.0}, "m");
    w.close();
  }
  H5Reader r("p.h5");
  EXPECT_EQ(r.string_attribute("cocoa_version"), version());
  EXPECT_EQ(r.string_attribute("cocoa_revision"), revision());
  EXPECT_EQ(r.string_attribute("parameters_hash"), "0123456789abcdef");
  EXPECT_EQ(r.string_attribute("created_utc").size(), 20u);
  EXPECT_EQ(version_line("cocoa-x"), std::string("cocoa-x ") + version() + " (git " +
                                       revision() + ")");
}

namespace
{
  void
  write_h5(const std::string &path, const std::string &params_hash, double value,
           const std::string &unit = "m")
  {
    set_parameters_hash(params_hash);
    H5Writer w(path);
    w.write("group/x", {1.0, value}, unit);
    w.write_int("n", {3}, {1}, "-");
    w.attribute("period_s", 2.5);
    w.close();
  }
} // namespace

TEST(Provenance, ContentHashIgnoresOnlyProvenance)
{
  write_h5("a.h5", "aaaa", 2.0);
  write_h5("b.h5", "bbbb", 2.0); // other provenance, same content
  EXPECT_NE(hash_file("a.h5"), hash_file("b.h5")); // the bytes differ
  EXPECT_EQ(content_hash("a.h5"), content_hash("b.h5"));
  write_h5("c.h5", "aaaa", 2.0 + 1e-15); // one value differs in its last bits
  EXPECT_NE(content_hash("a.h5"), content_hash("c.h5"));
  write_h5("d.h5", "aaaa", 2.0, "km"); // a dataset's attribute differs
  EXPECT_NE(content_hash("a.h5"), content_hash("d.h5"));

  JsonObject j;
  j.add("x", 1.0).add("list", std::vector<std::string>{"a"});
  set_parameters_hash("aaaa");
  write_file_atomically("a.json", j.str());
  set_parameters_hash("bbbb");
  write_file_atomically("b.json", j.str());
  EXPECT_NE(hash_file("a.json"), hash_file("b.json"));
  EXPECT_EQ(content_hash("a.json"), content_hash("b.json"));
  j.add("y", 0.0);
  write_file_atomically("c.json", j.str());
  EXPECT_NE(content_hash("a.json"), content_hash("c.json"));
  EXPECT_THROW(content_hash("no_such.h5"), InputError);
}

TEST(Json, InterruptRecordIsJsonWithSignalAndProvenance)
{
  // What a signal writes (common/interrupt.h): prepared through JsonObject,
  // the number written by the handler between the prepared texts.
  set_interrupt_record("interrupted.json", JsonObject().add("stage", "dem").add("folder", "a \"b\"\\c"));
  write_interrupt_record(15);
  const auto r = read_json("interrupted.json");
  std::vector<std::string> keys;
  for (const auto &[k, v] : r.items())
    keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"stage", "folder", "signal", "provenance"}));
  EXPECT_EQ(r["stage"].get<std::string>(), "dem");
  EXPECT_EQ(r["folder"].get<std::string>(), "a \"b\"\\c");
  EXPECT_EQ(r["signal"].get<int>(), 15);
  EXPECT_EQ(r["provenance"]["cocoa_revision"].get<std::string>(), revision());
  clear_interrupt_record();
  std::filesystem::remove("interrupted.json");
  write_interrupt_record(2);
  EXPECT_FALSE(std::filesystem::exists("interrupted.json")) << "a cleared record is not written";
}
