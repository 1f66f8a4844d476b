#include "common/hdf5_file.h"

#include "common/error.h"
#include "common/file_integrity.h"
#include "common/provenance.h"

#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <vector>

namespace cocoa
{
  namespace
  {
    void
    check(herr_t status, const std::string &what)
    {
      if (status < 0)
        throw RunError("HDF5 error: " + what);
    }

    void
    set_unit(hid_t dset, const std::string &unit)
    {
      const hid_t type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, unit.size() + 1);
      const hid_t space = H5Screate(H5S_SCALAR);
      const hid_t attr =
        H5Acreate2(dset, "unit", type, space, H5P_DEFAULT, H5P_DEFAULT);
      check(H5Awrite(attr, type, unit.c_str()), "writing a unit attribute");
      H5Aclose(attr);
      H5Sclose(space);
      H5Tclose(type);
    }

    /// Creation properties of a dataset of shape @p dims: chunked (chunks of
    /// at most 1 MiB) with HDF5's Fletcher32 checksum on each chunk, which
    /// H5Dread verifies; an empty dataset is stored contiguous (no data).
    hid_t
    checksummed_layout(const std::vector<hsize_t> &dims, std::size_t element_bytes)
    {
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      std::size_t n    = 1;
      for (auto d : dims)
        n *= d;
      if (n == 0 || dims.empty())
        return dcpl;
      std::vector<hsize_t> chunk = dims;
      const std::size_t    limit = (std::size_t(1) << 20) / element_bytes;
      for (std::size_t d = 0; d < chunk.size(); ++d)
        while (n > limit && chunk[d] > 1)
          {
            n /= chunk[d];
            chunk[d] = (chunk[d] + 1) / 2;
            n *= chunk[d];
          }
      check(H5Pset_chunk(dcpl, int(chunk.size()), chunk.data()), "setting a chunk size");
      check(H5Pset_fletcher32(dcpl), "setting the Fletcher32 filter");
      return dcpl;
    }
  } // namespace

  // The file is built in memory (HDF5's core driver, no backing store) and
  // written to disk in one piece by close(): HDF5 never meets a failed
  // write. With the file on disk, a full disk failed H5Fclose's flush and
  // left the file half closed, and HDF5's own clean-up at MPI_Finalize then
  // crashed in H5F__close_cb (measured under a file-size limit); now such a
  // failure is a RunError of close() naming the file, and nothing crashes.
  H5Writer::H5Writer(const std::string &path)
    : path(path)
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    check(H5Pset_fapl_core(fapl, 1 << 20, 0), "selecting the in-memory driver");
    file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (file < 0)
      throw RunError("Cannot create the HDF5 file '" + path + "'.");
    const Provenance p = provenance_now();
    attribute(provenance_keys[0], p.version);
    attribute(provenance_keys[1], p.revision);
    attribute(provenance_keys[2], p.parameters_hash);
    attribute(provenance_keys[3], p.created_utc);
  }

  H5Writer::~H5Writer()
  {
    // Without close(), as before: the file is written, errors ignored.
    try
      {
        close();
      }
    catch (...)
      {}
  }

  void
  H5Writer::close()
  {
    if (file < 0)
      return;
    // The file's image, then the in-memory file closed (it writes nothing).
    const hid_t f = file;
    file          = -1;
    std::vector<char> image;
    herr_t            ok = H5Fflush(f, H5F_SCOPE_GLOBAL);
    const ssize_t     n  = ok < 0 ? -1 : H5Fget_file_image(f, nullptr, 0);
    if (n > 0)
      {
        image.resize(std::size_t(n));
        if (H5Fget_file_image(f, image.data(), image.size()) != n)
          ok = -1;
      }
    const herr_t closed = H5Fclose(f);
    if (ok < 0 || n <= 0 || closed < 0)
      throw RunError("HDF5 error: making the image of '" + path + "'");
    // One write, checked: a full disk or a file-size limit is an error
    // naming the file, and the partial file is removed.
    std::FILE *out = std::fopen(path.c_str(), "wb");
    if (!out)
      throw RunError("Cannot create the HDF5 file '" + path + "': " + std::strerror(errno));
    const bool written = std::fwrite(image.data(), 1, image.size(), out) == image.size();
    int        error   = written ? 0 : errno;
    if (std::fflush(out) != 0 && !error)
      error = errno;
    if (std::fclose(out) != 0 && !error)
      error = errno;
    if (!written || error)
      {
        std::remove(path.c_str());
        throw RunError("Cannot write the HDF5 file '" + path + "' (" +
                       std::to_string(image.size()) + " bytes): " +
                       std::strerror(error ? error : EIO) + " (disk full or a file-size limit?)");
      }
  }

  void
  H5Writer::write(const std::string &             name,
                  const std::vector<double> &     data,
                  const std::vector<std::size_t> &shape,
                  const std::string &             unit)
  {
    std::vector<hsize_t> dims(shape.begin(), shape.end());
    std::size_t          n = 1;
    for (auto d : shape)
      n *= d;
    if (n != data.size())
      throw std::logic_error("H5Writer: shape does not match data for " + name);
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t space = H5Screate_simple(dims.size(), dims.data(), nullptr);
    const hid_t dcpl  = checksummed_layout(dims, sizeof(double));
    const hid_t dset  = H5Dcreate2(file, name.c_str(), H5T_NATIVE_DOUBLE, space, lcpl, dcpl, H5P_DEFAULT);
    H5Pclose(dcpl);
    if (dset < 0)
      throw RunError("Cannot create dataset '" + name + "' in '" + path + "'.");
    if (n > 0)
      check(H5Dwrite(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                     data.data()),
            "writing '" + name + "' to '" + path + "'");
    set_unit(dset, unit);
    H5Dclose(dset);
    H5Sclose(space);
    H5Pclose(lcpl);
  }

  void
  H5Writer::write_int(const std::string &             name,
                      const std::vector<long long> &  data,
                      const std::vector<std::size_t> &shape,
                      const std::string &             unit)
  {
    std::vector<hsize_t> dims(shape.begin(), shape.end());
    const hid_t          lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t space = H5Screate_simple(dims.size(), dims.data(), nullptr);
    const hid_t dcpl  = checksummed_layout(dims, sizeof(long long));
    const hid_t dset  = H5Dcreate2(file, name.c_str(), H5T_NATIVE_LLONG, space, lcpl, dcpl, H5P_DEFAULT);
    H5Pclose(dcpl);
    if (dset < 0)
      throw RunError("Cannot create dataset '" + name + "' in '" + path + "'.");
    if (!data.empty())
      check(H5Dwrite(dset, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                     data.data()),
            "writing '" + name + "'");
    set_unit(dset, unit);
    H5Dclose(dset);
    H5Sclose(space);
    H5Pclose(lcpl);
  }

  void
  H5Writer::attribute(const std::string &key, const std::string &value)
  {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size() + 1);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr =
      H5Acreate2(file, key.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    check(H5Awrite(attr, type, value.c_str()), "writing attribute " + key);
    H5Aclose(attr);
    H5Sclose(space);
    H5Tclose(type);
  }

  void
  H5Writer::attribute(const std::string &key, double value)
  {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr  = H5Acreate2(
      file, key.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
    check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), "writing attribute " + key);
    H5Aclose(attr);
    H5Sclose(space);
  }

  H5Reader::H5Reader(const std::string &path)
    : path(path)
  {
    verify_file(path);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw InputError("'" + path +
                       "' is missing or is not an HDF5 file (truncated?): "
                       "rerun the stage that writes it.");
    file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
      throw InputError("Cannot open the HDF5 file '" + path + "'.");
  }

  H5Reader::~H5Reader()
  {
    if (file >= 0)
      H5Fclose(file);
  }

  bool
  H5Reader::has(const std::string &name) const
  {
    // Check every level of the path, as H5Lexists requires.
    std::string prefix;
    std::istringstream in(name);
    std::string part;
    while (std::getline(in, part, '/'))
      {
        if (part.empty())
          continue;
        prefix += (prefix.empty() ? "" : "/") + part;
        if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0)
          return false;
      }
    return !prefix.empty();
  }

  Array
  H5Reader::read(const std::string &name, int rank) const
  {
    if (!has(name))
      throw InputError("'" + path + "' has no dataset '" + name +
                       "': it was not written by a compatible cocoa stage, or "
                       "is incomplete.");
    const hid_t dset  = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(dset);
    const int   nd    = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(nd > 0 ? nd : 0);
    if (nd > 0)
      H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    Array a;
    a.shape.assign(dims.begin(), dims.end());
    if (rank > 0 && nd != rank)
      {
        H5Sclose(space);
        H5Dclose(dset);
        throw InputError("Dataset '" + name + "' in '" + path + "' has " +
                         std::to_string(nd) + " dimensions; expected " +
                         std::to_string(rank) + ".");
      }
    a.data.resize(a.size());
    herr_t status = 0;
    if (!a.data.empty())
      status = H5Dread(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                       a.data.data());
    H5Sclose(space);
    H5Dclose(dset);
    if (status < 0)
      throw InputError("Cannot read dataset '" + name + "' in '" + path +
                       "': the file is truncated or damaged (a Fletcher32 checksum of "
                       "its data does not match, or data is missing); rerun the stage "
                       "that wrote it.");
    return a;
  }

  bool
  H5Reader::has_attribute(const std::string &key) const
  {
    return H5Aexists(file, key.c_str()) > 0;
  }

  std::string
  H5Reader::string_attribute(const std::string &key) const
  {
    if (!has_attribute(key))
      throw InputError("'" + path + "' has no attribute '" + key + "'.");
    const hid_t attr = H5Aopen(file, key.c_str(), H5P_DEFAULT);
    const hid_t type = H5Aget_type(attr);
    const std::size_t n = H5Tget_size(type);
    std::string s(n, '\0');
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, n);
    H5Aread(attr, mem, s.data());
    H5Tclose(mem);
    H5Tclose(type);
    H5Aclose(attr);
    while (!s.empty() && s.back() == '\0')
      s.pop_back();
    return s;
  }

  double
  H5Reader::number_attribute(const std::string &key) const
  {
    if (!has_attribute(key))
      throw InputError("'" + path + "' has no attribute '" + key + "'.");
    const hid_t attr = H5Aopen(file, key.c_str(), H5P_DEFAULT);
    double      v    = 0;
    H5Aread(attr, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(attr);
    return v;
  }
} // namespace cocoa
