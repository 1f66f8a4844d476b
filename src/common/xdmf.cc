#include "common/xdmf.h"

#include "common/output_directory.h"

#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace cocoa
{
  namespace
  {
    std::string
    escape(const std::string &s)
    {
      std::string o;
      for (char c : s)
        switch (c)
          {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            default: o += c;
          }
      return o;
    }

    std::string
    dims(std::size_t a, std::size_t b, unsigned c)
    {
      return std::to_string(a) + " " + std::to_string(b) + (c > 1 ? " " + std::to_string(c) : "");
    }

    /// The data of @p f at time index @p k: the whole dataset, or the
    /// hyperslab [k, 0 (, 0)] of count [1, n (, c)].
    void
    data_item(std::ostream &o, const XdmfPointSeries &s, const XdmfField &f, std::size_t k,
              const std::string &indent)
    {
      const std::size_t n = s.n_points, nt = s.times.size();
      const unsigned    c = f.components;
      const std::string shape = std::to_string(n) + (c > 1 ? " " + std::to_string(c) : "");
      const std::string ref   = escape(s.h5_file) + ":/" + escape(f.dataset);
      if (!f.per_time)
        {
          o << indent << "<DataItem Dimensions=\"" << shape
            << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << ref << "</DataItem>\n";
          return;
        }
      const unsigned rank = c > 1 ? 3 : 2;
      o << indent << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << shape
        << "\" Type=\"HyperSlab\">\n";
      o << indent << "  <DataItem Dimensions=\"3 " << rank << "\" Format=\"XML\">" << k << " 0"
        << (c > 1 ? " 0" : "") << "  1 1" << (c > 1 ? " 1" : "") << "  1 " << n
        << (c > 1 ? " " + std::to_string(c) : "") << "</DataItem>\n";
      o << indent << "  <DataItem Dimensions=\"" << dims(nt, n, c)
        << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << ref << "</DataItem>\n";
      o << indent << "</DataItem>\n";
    }

    void
    check(const XdmfPointSeries &s)
    {
      if (s.times.empty() || s.n_points == 0)
        throw std::invalid_argument("XDMF series '" + s.name + "' of '" + s.h5_file +
                                    "' has no times or no points");
      if (s.geometry.components != 3)
        throw std::invalid_argument("XDMF series '" + s.name + "': the geometry '" +
                                    s.geometry.dataset + "' must have 3 components");
      for (const auto &f : s.fields)
        if (f.components != 1 && f.components != 3)
          throw std::invalid_argument("XDMF series '" + s.name + "': field '" + f.name +
                                      "' has " + std::to_string(f.components) +
                                      " components (1 or 3 are shown)");
    }
  } // namespace

  std::string
  xdmf_point_series(const XdmfPointSeries &s)
  {
    check(s);
    std::ostringstream o;
    o << std::setprecision(17);
    o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"2.0\">\n <Domain>\n"
      << "  <Grid Name=\"" << escape(s.name)
      << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < s.times.size(); ++k)
      {
        o << "   <Grid Name=\"" << escape(s.name) << "_" << k << "\" GridType=\"Uniform\">\n"
          << "    <Time Value=\"" << s.times[k] << "\"/>\n"
          << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << s.n_points
          << "\" NodesPerElement=\"1\"/>\n"
          << "    <Geometry GeometryType=\"XYZ\">\n";
        data_item(o, s, s.geometry, k, "     ");
        o << "    </Geometry>\n";
        for (const auto &f : s.fields)
          {
            o << "    <Attribute Name=\"" << escape(f.name) << "\" AttributeType=\""
              << (f.components == 3 ? "Vector" : "Scalar") << "\" Center=\"Node\">\n";
            data_item(o, s, f, k, "     ");
            o << "    </Attribute>\n";
          }
        o << "   </Grid>\n";
      }
    o << "  </Grid>\n </Domain>\n</Xdmf>\n";
    return o.str();
  }

  void
  write_xdmf_point_series(const std::string &path, const XdmfPointSeries &s)
  {
    write_file_atomically(path, xdmf_point_series(s));
  }

  std::string
  xdmf_path_for(const std::string &h5_path)
  {
    const auto slash = h5_path.find_last_of('/');
    const auto dot   = h5_path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
      return h5_path + ".xmf";
    return h5_path.substr(0, dot) + ".xmf";
  }

  std::string
  file_name_of(const std::string &path)
  {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
  }
} // namespace cocoa
