// Parameter reading: overrides, origins and the messages for bad input.
#include "common/epoch.h"
#include "common/error.h"
#include "common/parameters.h"
#include "common/system.h"

#include <gtest/gtest.h>

#include "../common/input_error.h"

#include <fstream>
#include <sstream>

using namespace cocoa;
using cocoa::testing::input_error_of;

namespace
{
  std::string
  write_prm(const std::string &name, const std::string &text)
  {
    std::ofstream(name) << text;
    return name;
  }

  /// A .prm that sets one entry of System/Dimorphos: @p set ("set Mass =
  /// 5e9") on its line 3.
  std::string
  write_dimorphos_prm(const std::string &name, const std::string &set)
  {
    const std::string head = "subsection System\n  subsection Dimorphos\n    ";
    return write_prm(name, head + set + "\n  end\nend\n");
  }
} // namespace

TEST(Parameters, FileThenOverrides)
{
  ParameterHandler prm;
  System::declare(prm);
  const auto      file = write_dimorphos_prm("p1.prm", "set Mass = 5e9");
  ParameterSource src;
  src.read(prm, file, {"System/Dimorphos/Radius=80", "System/Dimorphos/Mass=6e9"});
  const Parameters p(prm, src);
  EXPECT_DOUBLE_EQ(p.get_double("System/Dimorphos/Radius"), 80);
  EXPECT_DOUBLE_EQ(p.get_double("System/Dimorphos/Mass"), 6e9);
  EXPECT_NE(src.origin("System/Dimorphos/Mass").find("--set"), std::string::npos);
  EXPECT_EQ(src.origin("System/Didymos/Mass"), "default value");
}

TEST(Parameters, OriginNamesFileAndLine)
{
  ParameterHandler prm;
  System::declare(prm);
  const auto      file = write_dimorphos_prm("p2.prm", "set Mass = -1");
  ParameterSource src;
  src.read(prm, file, {});
  const Parameters  p(prm, src);
  const std::string m = input_error_of([&] { System::from_parameters(p); });
  EXPECT_NE(m.find("System/Dimorphos/Mass"), std::string::npos) << m;
  EXPECT_NE(m.find("'-1'"), std::string::npos) << m;
  EXPECT_NE(m.find("p2.prm', line 3"), std::string::npos) << m;
  EXPECT_NE(m.find("positive"), std::string::npos) << m;
}

TEST(Parameters, UnknownEntryAndBadType)
{
  {
    ParameterHandler prm;
    System::declare(prm);
    const auto        file = write_dimorphos_prm("p3.prm", "set Radiuss = 3");
    ParameterSource   src;
    const std::string m = input_error_of([&] { src.read(prm, file, {}); });
    EXPECT_NE(m.find("Radiuss"), std::string::npos) << m;
    EXPECT_NE(m.find("p3.prm"), std::string::npos) << m;
    EXPECT_NE(m.find("Line <3>"), std::string::npos) << m;
  }
  {
    ParameterHandler prm;
    System::declare(prm);
    ParameterSource   src;
    const std::string m =
      input_error_of([&] { src.read(prm, "", {"System/Dimorphos/Mass=heavy"}); });
    EXPECT_NE(m.find("heavy"), std::string::npos) << m;
    EXPECT_NE(m.find("Mass"), std::string::npos) << m;
  }
  {
    ParameterHandler  prm;
    ParameterSource   src;
    const std::string m = input_error_of([&] { src.read(prm, "", {"No/Such=1"}); });
    EXPECT_NE(m.find("does not exist"), std::string::npos) << m;
  }
}

// --print-parameters prints the doc strings: they carry the unit and the
// pattern's bounds or choices.
TEST(Parameters, PrintedWithUnitAndBounds)
{
  ParameterHandler prm;
  declare(prm, "A/Restitution", "0.3", Patterns::Double(0.14, 1), "-", "Restitution.");
  declare(prm, "A/Law", "hertz", Patterns::Selection("hertz|linear"), "-", "Contact law.");
  declare(prm, "A/File", "", Patterns::Anything(), "path", "A file.");
  std::ostringstream os;
  prm.print_parameters(os, ParameterHandler::PRM);
  const std::string s = os.str();
  EXPECT_NE(s.find("[-] Restitution. Values: [Double 0.14...1 (inclusive)]."), std::string::npos)
    << s;
  EXPECT_NE(s.find("hertz|linear"), std::string::npos) << s;
  EXPECT_NE(s.find("[path] A file.\n"), std::string::npos) << s;
}

TEST(Epoch, ParseAndArithmetic)
{
  const Epoch e = Epoch::parse("2022-09-26 23:14:00 UTC");
  // JD of 2022-09-26 23:14 UTC = 2459849.468056 (USNO converter).
  EXPECT_NEAR(e.julian_date(), 2459849.4680556, 1e-6);
  const Epoch f = e.plus_seconds(86400.0 * 30 + 1800);
  EXPECT_EQ(f.month, 10);
  EXPECT_EQ(f.day, 26);
  EXPECT_EQ(f.hour, 23);
  EXPECT_EQ(f.minute, 44);
  EXPECT_NEAR(f.seconds_since(e), 86400.0 * 30 + 1800, 1e-9);
  EXPECT_THROW(Epoch::parse("2022-02-30 00:00"), InputError);
  EXPECT_THROW(Epoch::parse("yesterday"), InputError);
}

TEST(Parameters, OneListParserForEveryList)
{
  ParameterHandler prm;
  prm.declare_entry("List", "", Patterns::Anything(), "a list");
  ParameterSource src;
  const auto      file = write_prm("p_list.prm", "set List = 1, 2.5 ,, 3e-1 \n");
  src.read(prm, file, {});
  const Parameters p(prm, src);
  EXPECT_EQ(p.get_list("List"), (std::vector<std::string>{"1", "2.5", "3e-1"}));
  EXPECT_EQ(p.get_doubles("List"), (std::vector<double>{1, 2.5, 0.3}));
  EXPECT_EQ(p.non_negative_doubles("List"), (std::vector<double>{1, 2.5, 0.3}));

  ParameterSource bad;
  bad.read(prm, file, {"List=1, -2"});
  const Parameters q(prm, bad);
  EXPECT_NE(input_error_of([&] { q.non_negative_doubles("List"); }).find("must not be negative"),
            std::string::npos);
  EXPECT_EQ(q.get_doubles("List"), (std::vector<double>{1, -2}));
  ParameterSource word;
  word.read(prm, file, {"List=1, two"});
  const Parameters r(prm, word);
  EXPECT_NE(input_error_of([&] { r.get_doubles("List"); }).find("'two' is not a number"),
            std::string::npos);
  ParameterSource nan;
  nan.read(prm, file, {"List=nan"});
  EXPECT_NE(input_error_of([&] {
              Parameters(prm, nan).non_negative_doubles("List");
            }).find("must not be negative"),
            std::string::npos);
}
