#include "ringguard/offline/h5_writer.hpp"

#include <hdf5.h>

#include <stdexcept>

namespace ringguard::offline {

namespace {
[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error("HDF5 " + file + ": " + what);
}
}  // namespace

H5Writer::H5Writer(const std::string& path) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by exceptions
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) fail(path, "cannot create the file (directory missing or not writable?)");
}

H5Writer::~H5Writer() {
  if (file_ >= 0) H5Fclose(file_);
}

void H5Writer::close() {
  if (file_ >= 0) {
    if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0 || H5Fclose(file_) < 0) {
      file_ = -1;
      fail(path_, "cannot flush/close");
    }
    file_ = -1;
  }
}

void H5Writer::group(const std::string& path) {
  std::size_t pos = 1;
  while (pos <= path.size()) {
    const std::size_t next = path.find('/', pos);
    const std::string part = path.substr(0, next);
    if (!part.empty() && part != "/" && H5Lexists(file_, part.c_str(), H5P_DEFAULT) <= 0) {
      const hid_t g = H5Gcreate2(file_, part.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (g < 0) fail(path_, "cannot create group " + part);
      H5Gclose(g);
    }
    if (next == std::string::npos) break;
    pos = next + 1;
  }
}

void H5Writer::write(const std::string& path, const void* data, std::int64_t type,
                     const std::vector<std::uint64_t>& dims, std::size_t count,
                     const std::string& units, const std::string& description) {
  std::size_t expect = 1;
  std::vector<hsize_t> hd(dims.begin(), dims.end());
  for (const auto d : dims) expect *= d;
  if (expect != count)
    fail(path_,
         path + ": " + std::to_string(count) + " values for shape of " + std::to_string(expect));
  const auto slash = path.rfind('/');
  if (slash != std::string::npos && slash > 0) group(path.substr(0, slash));
  const hid_t space = H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr);
  const hid_t set =
      H5Dcreate2(file_, path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (set < 0) {
    H5Sclose(space);
    fail(path_, "cannot create dataset " + path);
  }
  const herr_t st = count > 0 ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
  H5Dclose(set);
  H5Sclose(space);
  if (st < 0) fail(path_, "cannot write dataset " + path);
  attribute(path, "units", units);
  if (!description.empty()) attribute(path, "description", description);
}

void H5Writer::dataset(const std::string& path, std::span<const double> data,
                       const std::vector<std::uint64_t>& dims, const std::string& units,
                       const std::string& description) {
  write(path, data.data(), H5T_NATIVE_DOUBLE, dims, data.size(), units, description);
}
void H5Writer::dataset(const std::string& path, std::span<const std::uint8_t> data,
                       const std::vector<std::uint64_t>& dims, const std::string& units,
                       const std::string& description) {
  write(path, data.data(), H5T_NATIVE_UINT8, dims, data.size(), units, description);
}
void H5Writer::dataset(const std::string& path, std::span<const std::int32_t> data,
                       const std::vector<std::uint64_t>& dims, const std::string& units,
                       const std::string& description) {
  write(path, data.data(), H5T_NATIVE_INT32, dims, data.size(), units, description);
}

void H5Writer::attribute(const std::string& object, const std::string& name,
                         const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate_by_name(file_, object.c_str(), name.c_str(), type, space,
                                       H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = -1;
  if (attr >= 0) {
    st = H5Awrite(attr, type, value.empty() ? "" : value.c_str());
    H5Aclose(attr);
  }
  H5Sclose(space);
  H5Tclose(type);
  if (st < 0) fail(path_, "cannot write attribute " + object + ":" + name);
}

void H5Writer::attribute(const std::string& object, const std::string& name, double value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate_by_name(file_, object.c_str(), name.c_str(), H5T_NATIVE_DOUBLE,
                                       space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = -1;
  if (attr >= 0) {
    st = H5Awrite(attr, H5T_NATIVE_DOUBLE, &value);
    H5Aclose(attr);
  }
  H5Sclose(space);
  if (st < 0) fail(path_, "cannot write attribute " + object + ":" + name);
}

}  // namespace ringguard::offline
