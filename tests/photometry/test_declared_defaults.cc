// Issue 15, item 3: every dispersion and photometry entry is bound to one
// field (common/parameter_binding.h), and every bound field's default is the
// entry's declared default.
//
// - Every Dispersion/ and Photometry/ entry the handler holds is bound by
//   one of the structs below: an entry declared some other way, with a
//   default of its own, fails here.
// - Read from a file that sets nothing, every bound field of each struct
//   equals that of a default-constructed one (compared as the declared
//   text, which reads back exactly), and the handler's value is that text.
//
// Not bound, because no single entry sets them: what the stages derive from
// the entries (the phase functions, the speed distribution's object, the
// layer's size law, the pole's direction, angles in radians).
#include "common/bound_struct.h"
#include "common/parameters.h"
#include "common/system.h"
#include "dispersion/dispersion_stage.h"
#include "dispersion/early_phase.h"
#include "dispersion/late_checkpoint.h"
#include "dispersion/late_phase.h"
#include "dispersion/parametric_ejecta.h"
#include "photometry/photometry_settings.h"
#include "photometry/photometry_stage.h"

#include <gtest/gtest.h>

#include "../common/declared_handler.h"
#include "../common/printed_parameters.h"

#include <set>
#include <sstream>

using namespace cocoa;

namespace
{
  using Listing = std::map<std::string, BoundEntry>;

  /// System's, the dispersion's and the photometry's entries at their
  /// defaults.
  struct Declared : cocoa::testing::DeclaredHandler
  {
    Declared()
      : DeclaredHandler({}, dispersion::declare_parameters, photometry::declare_parameters)
    {}
  };

  template <class T>
  Listing
  listing(T t)
  {
    Listing          l;
    ParameterBinding b(l);
    t.bind(b);
    return l;
  }

  /// A struct read from the declared defaults lists as a default one, whose
  /// texts are the handler's values.
  template <class T>
  void
  expect_declared_defaults(const Parameters &p, std::set<std::string> &bound)
  {
    const Listing plain = listing(T{});
    const Listing read  = listing(read_bound<T>(p));
    ASSERT_EQ(read.size(), plain.size());
    for (const auto &[path, entry] : plain)
      {
        EXPECT_EQ(read.at(path).value, entry.value) << path << " is changed by the read";
        EXPECT_EQ(p.get(path), entry.value) << path << ": declared default != struct default";
        bound.insert(path);
      }
  }

  /// Every entry's full path in @p prm.
  std::set<std::string>
  declared_paths(const ParameterHandler &prm)
  {
    std::set<std::string> paths;
    for (const auto &entry : cocoa::testing::printed_docs(prm))
      paths.insert(entry.first);
    return paths;
  }
} // namespace

TEST(DeclaredDefaults, DispersionAndPhotometryEntriesAreBound)
{
  const Declared        d;
  const Parameters      p = d.parameters();
  std::set<std::string> bound;
  expect_declared_defaults<dispersion::EjectaEntries>(p, bound);
  expect_declared_defaults<dispersion::EarlyPhase>(p, bound);
  expect_declared_defaults<dispersion::LatePhase>(p, bound);
  expect_declared_defaults<dispersion::CheckpointSettings>(p, bound);
  expect_declared_defaults<dispersion::FrameEntries>(p, bound);
  expect_declared_defaults<photometry::Settings>(p, bound);
  std::size_t n = 0;
  for (const std::string &path : declared_paths(d.prm))
    if (path.rfind("Dispersion/", 0) == 0 || path.rfind("Photometry/", 0) == 0)
      {
        ++n;
        EXPECT_EQ(bound.count(path), 1u) << path << " is declared but bound to no field";
      }
  EXPECT_EQ(n, bound.size());
  EXPECT_EQ(n, 97u); // 51 Dispersion/, 46 Photometry/ entries
}

TEST(DeclaredDefaults, ListDefaultsKeepTheirText)
{
  // Lists whose numbers number_text would spell otherwise keep the text the
  // run hashes were made of ("86400", not "8.64e4").
  const Declared   d;
  const Parameters p = d.parameters();
  EXPECT_EQ(p.get("Photometry/Sky image/Times"), "86400");
  EXPECT_EQ(p.get("Dispersion/Late phase/Output times").substr(0, 19), "3600, 7200, 10800, ");
  EXPECT_EQ(p.get("Photometry/Spacecraft/Closest approach distance"), "51e3");
  EXPECT_EQ(p.get("Photometry/Nucleus/Slope parameter G"), "0.20");
}
