// The XDMF text of a point time series (common/xdmf.h): one Uniform grid
// per time with the time value, hyperslabs that select step k of the
// [nt x n (x c)] datasets, whole datasets for constant fields, and errors
// for series ParaView could not show.
#include "common/xdmf.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

using namespace cocoa;

namespace
{
  XdmfPointSeries
  series()
  {
    XdmfPointSeries s;
    s.h5_file  = "run.h5";
    s.name     = "pts";
    s.times    = {0.5, 1.25, 2};
    s.n_points = 7;
    s.geometry = {"position", "p", 3, true};
    s.fields   = {{"v", "vel", 3, true}, {"s", "status", 1, true}, {"m", "mass", 1, false}};
    return s;
  }

  std::size_t
  count(const std::string &text, const std::string &what)
  {
    std::size_t n = 0;
    for (auto i = text.find(what); i != std::string::npos; i = text.find(what, i + 1))
      ++n;
    return n;
  }
} // namespace

TEST(Xdmf, OneGridPerTimeWithHyperslabsOfEachStep)
{
  const std::string x = xdmf_point_series(series());
  EXPECT_EQ(count(x, "GridType=\"Uniform\""), 3u);
  EXPECT_NE(x.find("<Time Value=\"1.25\"/>"), std::string::npos);
  EXPECT_EQ(count(x, "NumberOfElements=\"7\""), 3u);
  // step 2 of the [3 x 7 x 3] velocity: start (2, 0, 0), stride 1, count (1, 7, 3)
  EXPECT_NE(x.find(">2 0 0  1 1 1  1 7 3</DataItem>"), std::string::npos);
  EXPECT_NE(x.find("Dimensions=\"3 7 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">run.h5:/vel<"),
            std::string::npos);
  // a scalar per step: rank-2 hyperslab of [3 x 7]
  EXPECT_NE(x.find(">1 0  1 1  1 7</DataItem>"), std::string::npos);
  // a constant field: the whole [7] dataset at every step
  EXPECT_EQ(count(x, ">run.h5:/mass</DataItem>"), 3u);
  EXPECT_EQ(count(x, "AttributeType=\"Vector\""), 3u);
  EXPECT_EQ(count(x, "AttributeType=\"Scalar\""), 6u);
}

TEST(Xdmf, NamesAreEscaped)
{
  XdmfPointSeries s = series();
  s.fields.push_back({"a<b & \"c\"", "x", 1, false});
  const std::string x = xdmf_point_series(s);
  EXPECT_NE(x.find("Name=\"a&lt;b &amp; &quot;c&quot;\""), std::string::npos);
}

TEST(Xdmf, SeriesParaViewCannotShowAreRefused)
{
  XdmfPointSeries s = series();
  s.times.clear();
  EXPECT_THROW(xdmf_point_series(s), std::invalid_argument);
  s          = series();
  s.n_points = 0;
  EXPECT_THROW(xdmf_point_series(s), std::invalid_argument);
  s                     = series();
  s.geometry.components = 1;
  EXPECT_THROW(xdmf_point_series(s), std::invalid_argument);
  s                         = series();
  s.fields[0].components = 2;
  EXPECT_THROW(xdmf_point_series(s), std::invalid_argument);
}

TEST(Xdmf, PathBesideTheHdf5File)
{
  EXPECT_EQ(xdmf_path_for("a/b/surface_history.h5"), "a/b/surface_history.xmf");
  EXPECT_EQ(xdmf_path_for("a.b/states"), "a.b/states.xmf");
  EXPECT_EQ(file_name_of("a/b/states.h5"), "states.h5");
  EXPECT_EQ(file_name_of("states.h5"), "states.h5");
}
