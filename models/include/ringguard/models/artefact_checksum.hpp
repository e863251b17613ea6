// Checksums of the artefact (issue 6): CRC-64/XZ over each dataset and a root checksum over
// all of them and the root attributes. Own implementation, table-driven.
//
// CRC-64/XZ (also "CRC-64/GO-ECMA"): the ECMA-182 polynomial 0x42F0E1EBA9EA3693, reflected
// (table polynomial 0xC96C5795D7870F42), initial value and final XOR 0xFFFFFFFFFFFFFFFF.
// Check value: CRC of the ASCII bytes "123456789" = 0x995DC9BBDF1939FA. A CRC detects every
// error burst up to 64 bits and every odd number of flipped bits; it is a guard against
// damage (truncated copies, flipped bits, a hand-edited value), not against tampering.
//
// Dataset checksum: the CRC of the byte stream
//     path (UTF-8, e.g. "/sapphire/transition") · 0x00 · element-type code (1 byte:
//     0 float64, 1 int32, 2 uint8, 3 float32) · rank (u64) · each extent (u64) · the
//     elements in C (file) order,
// every integer little-endian, a float64 as the little-endian bytes of its IEEE-754 bit
// pattern (a float32 likewise, 4 bytes), an int32 as its two's-complement little-endian
// bytes. It is over the values, not the file's storage, so HDF5's byte order, chunking or
// compression do not change it. Stored as the dataset's "checksum" attribute, 16 lower-case
// hex digits.
//
// Root checksum: the CRC of
//     for every dataset of the file in ascending byte order of path: path · 0x00 · its
//     checksum (u64 LE);   then 0x01;   then for every root attribute except "created_utc"
//     and "checksum", in ascending byte order of name: name · 0x00 · value · 0x00,
// so it changes when a dataset is added, removed, renamed or altered, or when the version,
// generator, config hash or solver settings change — but not with the creation time. Stored
// as the root attribute "checksum"; the algorithm's name "crc64-xz" as
// "checksum_algorithm" (itself covered).
//
// Pure functions, noexcept (root_checksum and checksum_hex allocate), no I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "ringguard/models/artefact_schema.hpp"

namespace ringguard::models {

inline constexpr std::string_view kArtefactChecksumAlgorithm = "crc64-xz";

/// Incremental CRC-64/XZ.
class Crc64 {
 public:
  void update(const std::uint8_t* data, std::size_t n) noexcept;
  void update(std::string_view bytes) noexcept;
  void update_byte(std::uint8_t b) noexcept;
  void update_u64_le(std::uint64_t v) noexcept;
  [[nodiscard]] std::uint64_t value() const noexcept { return ~state_; }

 private:
  std::uint64_t state_{~std::uint64_t{0}};
};

/// CRC-64/XZ of a byte string.
[[nodiscard]] std::uint64_t crc64(std::string_view bytes) noexcept;

/// The dataset checksum of the file comment (values.dims and the span of values.type).
[[nodiscard]] std::uint64_t dataset_checksum(std::string_view path,
                                             const DatasetValues& values) noexcept;

/// The root checksum of the file comment. `datasets`: (path, dataset checksum) of every
/// dataset in the file, any order; `attributes`: (name, value) of the root attributes, any
/// order, "created_utc" and "checksum" skipped if present.
[[nodiscard]] std::uint64_t root_checksum(
    std::span<const std::pair<std::string, std::uint64_t>> datasets,
    std::span<const std::pair<std::string, std::string>> attributes);

/// 16 lower-case hex digits.
[[nodiscard]] std::string checksum_hex(std::uint64_t v);
/// Parses exactly 16 hex digits (either case). False and `out` unchanged otherwise.
[[nodiscard]] bool parse_checksum_hex(std::string_view text, std::uint64_t& out) noexcept;

}  // namespace ringguard::models
