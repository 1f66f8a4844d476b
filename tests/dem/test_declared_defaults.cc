// Issue 15, item 3: every DEM entry is bound to one field
// (common/parameter_binding.h), and every bound field's default is the
// entry's declared default.
//
// - Every DEM entry the handler holds is bound (by the box or the
//   aggregate): an entry declared some other way, with a default of its own,
//   fails here.
// - A .prm that sets nothing is read (read_box, read_aggregate), and every
//   bound field of the result equals that of a default-constructed struct
//   (compared as the declared text, which reads back exactly): a read that
//   overwrites a bound field, or an aggregate default of a shared entry that
//   differs from the box's (which declares it), fails here. (box_config.h
//   once had deposition gravity 10 / drag 20 / maximum time 1 against the
//   declared 100 / 50 / 2.)
// - --print-parameters shows each entry's bounds: the pattern and the strict
//   bound a read checks ("; v > 0").
//
// Not bound, because no single entry sets them: the thread count in use, the
// time step in use and its limits, the collision speed, the packing hash, the
// aggregate's body, mean grain diameter, impact direction, wall law and
// projectile (System's). The engine's own Domain and SimulationSettings keep
// the defaults the unit tests build small systems with; read_box copies the
// box's footprint, boundaries, lid and ballistic height into them.
#include "common/parameter_binding.h"
#include "common/parameters.h"
#include "common/system.h"
#include "dem/aggregate_config.h"
#include "dem/box_config.h"

#include <gtest/gtest.h>

#include "../common/declared_handler.h"
#include "../common/printed_parameters.h"

#include <set>
#include <sstream>

using namespace cocoa;
using namespace cocoa::dem;

namespace
{
  using Listing = std::map<std::string, BoundEntry>;

  /// System's, the box's and the aggregate's entries at their defaults.
  struct Declared : cocoa::testing::DeclaredHandler
  {
    Declared()
      : DeclaredHandler({}, declare_box, declare_aggregate)
    {}
  };

  Listing
  listing(BoxConfig &c)
  {
    Listing          l;
    ParameterBinding b(l);
    bind_box(b, c);
    return l;
  }

  Listing
  listing(AggregateConfig &c)
  {
    Listing          l;
    ParameterBinding b(l);
    bind_aggregate_shared(b, c);
    bind_aggregate(b, c);
    return l;
  }

  using cocoa::testing::printed_docs;

  /// Every bound field of @p read equals that of @p plain, and its declared
  /// default (the handler's value after reading nothing) is @p plain's.
  void
  expect_same(const Listing &read, const Listing &plain, const Parameters &p)
  {
    ASSERT_EQ(read.size(), plain.size());
    for (const auto &[path, entry] : plain)
      {
        EXPECT_EQ(read.at(path).value, entry.value) << path << " is changed by the read";
        EXPECT_EQ(p.get(path), entry.value) << path << ": declared default != struct default";
      }
  }
} // namespace

TEST(DeclaredDefaults, Box)
{
  const Declared d;
  BoxConfig      read = read_box(d.parameters());
  BoxConfig      plain{};
  const Listing  l = listing(plain);
  EXPECT_GT(l.size(), 60u);
  expect_same(listing(read), l, d.parameters());
}

TEST(DeclaredDefaults, Aggregate)
{
  const Declared   d;
  const Parameters p      = d.parameters();
  const System     system = System::from_parameters(p);
  AggregateConfig  read   = read_aggregate(p, system);
  AggregateConfig  plain{};
  const Listing    l = listing(plain);
  EXPECT_GT(l.size(), 50u);
  expect_same(listing(read), l, p);
}

TEST(DeclaredDefaults, EveryDemEntryIsBound)
{
  const Declared        d;
  BoxConfig             box{};
  AggregateConfig       aggregate{};
  std::set<std::string> bound;
  for (const auto &[path, e] : listing(box))
    bound.insert(path);
  for (const auto &[path, e] : listing(aggregate))
    bound.insert(path);
  std::size_t dem = 0;
  for (const auto &[path, doc] : printed_docs(d.prm))
    if (path.rfind("DEM/", 0) == 0)
      {
        ++dem;
        EXPECT_EQ(bound.count(path), 1u) << path << " is declared but bound to no field";
      }
  EXPECT_EQ(dem, bound.size());
}

TEST(DeclaredDefaults, PrintedWithBounds)
{
  const Declared  d;
  const auto      docs = printed_docs(d.prm);
  BoxConfig       box{};
  AggregateConfig aggregate{};
  for (Listing l : {listing(box), listing(aggregate)})
    for (const auto &[path, e] : l)
      if (!e.values.empty())
        EXPECT_NE(docs.at(path).find("Values: " + e.values + "."), std::string::npos)
          << path << ": " << docs.at(path);
  // The bounds themselves, as a user reads them.
  EXPECT_NE(docs.at("DEM/Contact/Restitution coefficient")
              .find("Values: [Double 0.14...1 (inclusive)]; 0.14 < v < 1."),
            std::string::npos);
  EXPECT_NE(
    docs.at("DEM/Grains/Density").find("Values: [Double 0...MAX_DOUBLE (inclusive)]; v > 0."),
    std::string::npos);
  EXPECT_NE(docs.at("DEM/Floor/Delay").find("Values: [Double 0...MAX_DOUBLE (inclusive)]."),
            std::string::npos);
  EXPECT_NE(docs.at("DEM/Aggregate/Gravity/Leaf size")
              .find("Values: [Integer range 1...1000 (inclusive)]."),
            std::string::npos);
  EXPECT_NE(docs.at("DEM/Aggregate/Receivers/Cross-section times")
              .find("Values: [List of <[Double 0...MAX_DOUBLE (inclusive)]>"),
            std::string::npos);
  EXPECT_NE(docs.at("DEM/Mode").find("Values: [Selection box|aggregate ]."), std::string::npos);
}
