// A small HDF5 writer (C API behind RAII): groups, N-d datasets of double / uint8 / int32
// with a "units" attribute on every dataset, and string or numeric attributes. Errors throw
// std::runtime_error naming the file and the object. Offline only.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ringguard::offline {

class H5Writer {
 public:
  /// Creates (truncates) `path`.
  explicit H5Writer(const std::string& path);
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  /// Creates the group (and its parents) if missing, e.g. "/bore".
  void group(const std::string& path);
  void dataset(const std::string& path, std::span<const double> data,
               const std::vector<std::uint64_t>& dims, const std::string& units,
               const std::string& description = {});
  void dataset(const std::string& path, std::span<const std::uint8_t> data,
               const std::vector<std::uint64_t>& dims, const std::string& units,
               const std::string& description = {});
  void dataset(const std::string& path, std::span<const std::int32_t> data,
               const std::vector<std::uint64_t>& dims, const std::string& units,
               const std::string& description = {});
  /// Attribute on an existing object ("/" for the root).
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& name, double value);
  /// Flushes and closes; the destructor closes too but cannot report errors.
  void close();

 private:
  void write(const std::string& path, const void* data, std::int64_t type,
             const std::vector<std::uint64_t>& dims, std::size_t count, const std::string& units,
             const std::string& description);
  std::string path_;
  std::int64_t file_{-1};
};

}  // namespace ringguard::offline
