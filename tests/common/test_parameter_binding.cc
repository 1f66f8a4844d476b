// ParameterBinding (common/parameter_binding.h): one call declares an entry
// with its field's value as the default, reads it back into the field with
// the checks of its bounds, and lists it; number_text spells defaults as the
// .prm files do and reads back exactly.
#include "common/error.h"
#include "common/parameter_binding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>

using namespace cocoa;

namespace
{
  enum class Law
  {
    hertz,
    linear
  };

  struct Settings
  {
    double              young = 1e10;
    double              e     = 0.3;
    unsigned int        bins  = 50;
    bool                lid   = false;
    Law                 law   = Law::linear;
    std::string         file  = "a.csv";
    std::vector<double> times = {1, 2.5};
    Vec3                g     = {0, 0, -1e-3};
  };

  void
  bind(ParameterBinding &b, Settings &s)
  {
    b.number("A/Young modulus", s.young, positive("a modulus must be positive"), "Pa", "Y.");
    b.number("A/Restitution", s.e, open(0.14, 1), "-", "e.");
    b.integer("A/Bins", s.bins, Patterns::Integer(1), "-", "Bins.");
    b.flag("A/Lid", s.lid, "-", "Lid.");
    b.choice("A/Law", s.law, {{"hertz", Law::hertz}, {"linear", Law::linear}}, "-", "Law.");
    b.text("A/File", s.file, "path", "File.");
    b.numbers("A/Times", s.times, non_negative(), "s", "Times.");
    b.vector3("A/Gravity", s.g, "m/s^2", "g.");
  }

  struct Handler
  {
    ParameterHandler prm;
    ParameterSource  source;
    explicit Handler(const std::vector<std::string> &overrides)
    {
      ParameterBinding b(prm);
      Settings         defaults;
      bind(b, defaults);
      source.read(prm, "", overrides);
    }
    Settings
    read() const
    {
      const Parameters p(prm, source);
      ParameterBinding b(p);
      Settings         s;
      s.young = 0, s.e = 0, s.bins = 0, s.lid = true, s.law = Law::hertz, s.file.clear();
      s.times.clear(), s.g = {};
      bind(b, s);
      return s;
    }
  };

  std::string
  message_of(const Handler &h)
  {
    try
      {
        (void)h.read();
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(NumberText, SpelledAsThePrmFilesAndExact)
{
  EXPECT_EQ(number_text(2e-4), "2e-4");
  EXPECT_EQ(number_text(0.01), "0.01");
  EXPECT_EQ(number_text(3000), "3000");
  EXPECT_EQ(number_text(1e4), "1e4");
  EXPECT_EQ(number_text(-3.5), "-3.5");
  EXPECT_EQ(number_text(4.83e9), "4.83e9");
  EXPECT_EQ(number_text(0.2857142857), "0.2857142857");
  EXPECT_EQ(number_text(-1e-3), "-1e-3");
  EXPECT_EQ(number_text(0), "0");
  std::mt19937_64                        rng(7);
  std::uniform_real_distribution<double> mantissa(-10, 10), exponent(-30, 30);
  for (int i = 0; i < 10000; ++i)
    {
      const double x = mantissa(rng) * std::pow(10.0, std::floor(exponent(rng)));
      EXPECT_EQ(std::strtod(number_text(x).c_str(), nullptr), x) << number_text(x);
    }
}

TEST(ParameterBinding, DefaultsAreTheFieldsAndReadBack)
{
  const Handler    h({});
  const Parameters p(h.prm, h.source);
  EXPECT_EQ(p.get("A/Young modulus"), "1e10");
  EXPECT_EQ(p.get("A/Law"), "linear");
  EXPECT_EQ(p.get("A/Times"), "1, 2.5");
  EXPECT_EQ(p.get("A/Gravity"), "0, 0, -1e-3");
  const Settings s = h.read(), plain;
  EXPECT_EQ(s.young, plain.young);
  EXPECT_EQ(s.e, plain.e);
  EXPECT_EQ(s.bins, plain.bins);
  EXPECT_EQ(s.lid, plain.lid);
  EXPECT_EQ(s.law, plain.law);
  EXPECT_EQ(s.file, plain.file);
  EXPECT_EQ(s.times, plain.times);
  EXPECT_EQ(s.g.z, plain.g.z);
}

TEST(ParameterBinding, OverridesAreRead)
{
  const Handler  h({"A/Law=hertz", "A/Bins=7", "A/Times=0.5", "A/Lid=true"});
  const Settings s = h.read();
  EXPECT_EQ(s.law, Law::hertz);
  EXPECT_EQ(s.bins, 7u);
  EXPECT_EQ(s.times, std::vector<double>{0.5});
  EXPECT_TRUE(s.lid);
}

TEST(ParameterBinding, StrictBoundsNameTheEntryValueOriginAndReason)
{
  const std::string m = message_of(Handler({"A/Young modulus=0"}));
  EXPECT_NE(m.find("Entry 'A/Young modulus' = '0' (--set override 'A/Young modulus=0'): "
                   "a modulus must be positive"),
            std::string::npos)
    << m;
  const std::string r = message_of(Handler({"A/Restitution=1"}));
  EXPECT_NE(r.find("Entry 'A/Restitution' = '1'"), std::string::npos) << r;
  EXPECT_NE(r.find("must lie in (0.14, 1)"), std::string::npos) << r;
  // The pattern's closed bounds are the parser's.
  EXPECT_THROW(Handler({"A/Times=1, -2"}), InputError);
  EXPECT_THROW(Handler({"A/Bins=0"}), InputError);
}

TEST(ParameterBinding, PrintedWithBounds)
{
  const Handler      h({});
  std::ostringstream os;
  h.prm.print_parameters(os, ParameterHandler::PRM);
  const std::string s = os.str();
  EXPECT_NE(s.find("[Pa] Y. Values: [Double 0...MAX_DOUBLE (inclusive)]; v > 0."),
            std::string::npos)
    << s;
  EXPECT_NE(s.find("[-] e. Values: [Double 0.14...1 (inclusive)]; 0.14 < v < 1."),
            std::string::npos)
    << s;
  std::map<std::string, BoundEntry> l;
  ParameterBinding                  b(l);
  Settings                          plain;
  bind(b, plain);
  EXPECT_EQ(l.at("A/Restitution").value, "0.3");
  EXPECT_EQ(l.at("A/Restitution").values, "[Double 0.14...1 (inclusive)]; 0.14 < v < 1");
  EXPECT_EQ(l.at("A/File").values, "");
}

TEST(ParameterBinding, OneEntryOneDefault)
{
  ParameterHandler prm;
  ParameterBinding b(prm);
  double           x = 1, y = 1, z = 2;
  b.number("A/X", x, any_number(), "-", "X.");
  b.number("A/X", y, any_number(), "-", "X."); // shared, same default: declared once
  EXPECT_THROW(b.number("A/X", z, any_number(), "-", "X."), std::logic_error);
  double w = 0.01;
  EXPECT_THROW(b.number("A/W", w, any_number(), "-", "W.", "1e-3"), std::logic_error);
  b.number("A/W", w, any_number(), "-", "W.", "1e-2");
  EXPECT_EQ(prm.get(std::vector<std::string>{"A"}, "W"), "1e-2");
  Law bad = static_cast<Law>(5);
  EXPECT_THROW(b.choice("A/L", bad, {{"hertz", Law::hertz}}, "-", "L."), std::logic_error);
}
