// The artefact schema (issue 6): the one definition of what the offline → real-time artefact
// (an HDF5 file) holds — every dataset's path, element type, shape rule, units, axes with
// their extrapolation policy, stated uncertainty, value range and whether it is required —
// and the checks every dataset must pass. The writer (offline/artefact_writer.hpp) and the
// loader (rt/artefact.hpp) both run check_datasets() on this data, so a file the writer
// accepts is one the loader accepts and the rules live in one place.
//
// Version major.minor (kArtefactSchemaMajor/Minor, root attribute "schema_version" = "1.2").
// 1.0: /engine, /lubricant, /sapphire. 1.1 adds the ring tables (/ring: both faces' tables
// with their four axes, the asperity, viscosity and evaporation tables of
// models::RingTablesView and its scalar constants), the estimator's ring data
// (/ring/estimator: models::RingEstimatorDataView) and what the daemon needs to drive the
// sapphire model's inputs (/sapphire/drive: the heat-input zone layout and the design-point
// gas-side pattern input); and the element type float32 and rank 5 for the face values.
// 1.2 adds the bore temperature grid of /sapphire/drive (bore_theta_rad, bore_z_m, bore_node:
// where the loop reads the bore temperature the ring sees from the reduced model).
// A loader refuses a file of another major (newer or older); it accepts any minor ≥
// required_minor() (the largest since_minor of a required dataset it reads) and ignores
// datasets it does not know (a newer minor's additions). Minors only add: never change or
// remove an entry, never make an optional entry required within a major.
//
// File layout (HDF5):
//   - root attributes, all strings: RootAttributeSpec below (schema, schema_version,
//     generator, generator_version, config_hash, solver_settings, created_utc,
//     checksum_algorithm, checksum);
//   - groups /engine, /lubricant, /sapphire, /ring of datasets; a scalar is a
//     dataset of shape [1]; every dataset carries the string attributes "units" (exactly the
//     schema's, "1" for dimensionless), "description" and "checksum" (artefact_checksum.hpp);
//     axes also "extrapolation" and tables "uncertainty" where the schema states one;
//   - matrices (rank 2) are stored in C (row-major) order with dims [rows, cols] — what
//     h5dump and h5py show is the matrix itself. Entries with memory = kColumnMajor are
//     transposed by the loader into column-major buffers (Eigen's layout, entry (i, j) at
//     [j·rows + i]), as models::SapphireRomView wants them; the checksum is over the file's
//     order.
//
// Shape rule: each extent is scale·dimension + offset, a dimension being a named size taken
// from a fixed number, the value of an int32 [1] dataset, or the extent of another dataset's
// axis (DimensionSpec). Checks, in this order over all datasets (the first failure is
// reported): presence of the required datasets; element type; dimensions and shapes; units;
// then per dataset finite values (float64, float32), the value range, indices within their
// dimension, and ordering (axes strictly increasing). The checksums are verified after these (the
// loader), because a value check names the index of the bad value.
//
// Adding a group (as 1.1 added /ring): append DimensionSpec entries for its
// sizes and DatasetSpec entries for its datasets to the arrays in
// models/src/artefact_schema.cpp, each with since_minor = the new minor, and bump
// kArtefactSchemaMinor. Axes are DatasetSpec entries with is_axis = true and their
// extrapolation policy; a table names them in `axes`. The generic checks, checksums and
// the loader's storage follow from the entries; the writer (offline/artefact_writer.cpp)
// must fill them and the consumer builds a typed view over Artefact::dataset(path).
//
// Setup-time code (allocates, builds messages); no exceptions, no I/O. SI units.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ringguard::models {

inline constexpr std::string_view kArtefactSchemaName = "ringguard.artefact";
inline constexpr int kArtefactSchemaMajor = 1;
inline constexpr int kArtefactSchemaMinor = 2;

struct SchemaVersion {
  int major{0};
  int minor{0};
};
/// Parses "major.minor" (decimal digits only, each < 10⁶). False and `out` unchanged otherwise.
[[nodiscard]] bool parse_schema_version(std::string_view text, SchemaVersion& out) noexcept;
[[nodiscard]] std::string to_string(SchemaVersion v);

enum class ElementType : std::uint8_t {
  kFloat64 = 0,  ///< IEEE 754 binary64
  kInt32 = 1,    ///< two's complement, signed
  kUInt8 = 2,
  kFloat32 = 3,  ///< IEEE 754 binary32 (since 1.1: the ring face values)
};
[[nodiscard]] const char* to_string(ElementType t) noexcept;
[[nodiscard]] std::size_t element_size(ElementType t) noexcept;

/// What a lookup on a table does outside its axis range.
enum class Extrapolation : std::uint8_t {
  kClamp = 0,     ///< hold the end value; the lookup reports "out of range"
  kLinear = 1,    ///< extend the end interval's line; reported out of range
  kRefuse = 2,    ///< no value (NaN) outside; reported out of range
  kPeriodic = 3,  ///< angle axis in rad: wraps with period 2π (never out of range)
};
[[nodiscard]] const char* to_string(Extrapolation e) noexcept;

enum class ValueOrder : std::uint8_t {
  kAny = 0,
  kStrictlyIncreasing = 1,  ///< every axis; tables the online code bisects
  kNonDecreasing = 2,       ///< e.g. CSR row starts
};

/// How the loader holds a dataset in memory.
enum class MemoryLayout : std::uint8_t {
  kAsStored = 0,     ///< the file's C order
  kColumnMajor = 1,  ///< rank 2 transposed into column-major (Eigen) order
};

enum class DimensionSource : std::uint8_t {
  kFixed = 0,   ///< `fixed`
  kValue = 1,   ///< the value of the int32 [1] dataset `dataset`
  kLength = 2,  ///< the extent of axis `axis` of dataset `dataset`
};

/// A named size that shapes refer to.
struct DimensionSpec {
  std::string_view name;
  DimensionSource source{DimensionSource::kFixed};
  std::string_view dataset{};  ///< kValue, kLength
  int axis{0};                 ///< kLength
  std::int64_t fixed{0};       ///< kFixed
  std::int64_t min_size{0};    ///< smallest accepted size
  std::string_view description{};
};

/// One extent of a shape: scale·dimension + offset (no dimension: offset alone).
struct Extent {
  std::string_view dimension{};
  std::int64_t scale{1};
  std::int64_t offset{0};
};

inline constexpr int kMaxRank = 5;
inline constexpr double kNoBound = std::numeric_limits<double>::infinity();

struct DatasetSpec {
  std::string_view path;  ///< absolute, e.g. "/sapphire/transition"
  ElementType type{ElementType::kFloat64};
  int rank{1};                           ///< 1 … kMaxRank
  std::array<Extent, kMaxRank> shape{};  ///< the first `rank` are used
  std::string_view units;                ///< exact "units" attribute; "1" dimensionless
  std::string_view description;          ///< written as the "description" attribute
  double min_value{-kNoBound};           ///< every element ≥ (> if min_exclusive) this
  double max_value{kNoBound};            ///< every element ≤ this
  bool min_exclusive{false};             ///< lower bound excluded
  ValueOrder order{ValueOrder::kAny};    ///< for rank 1 (axes: strictly increasing)
  std::string_view index_into{};         ///< int32: every value in [0, that dimension)
  bool is_axis{false};                   ///< an axis of tables (strictly increasing)
  Extrapolation extrapolation{Extrapolation::kClamp};  ///< axes: the lookup policy
  std::array<std::string_view, kMaxRank> axes{};       ///< tables: the axis per dimension
  std::string_view uncertainty{};                      ///< stated uncertainty of the values, if any
  MemoryLayout memory{MemoryLayout::kAsStored};
  bool required{true};
  int since_minor{0};  ///< minor version that added it
};

struct RootAttributeSpec {
  std::string_view name;
  std::string_view description;
  bool checksummed{true};  ///< part of the root checksum (artefact_checksum.hpp)
  int since_minor{0};
};

struct ArtefactSchema {
  std::string_view name;
  SchemaVersion version;
  std::span<const RootAttributeSpec> attributes;
  std::span<const DimensionSpec> dimensions;
  std::span<const DatasetSpec> datasets;
};

/// The schema of this build (kArtefactSchemaMajor.kArtefactSchemaMinor).
[[nodiscard]] const ArtefactSchema& artefact_schema() noexcept;
[[nodiscard]] const DatasetSpec* find_dataset(const ArtefactSchema& s,
                                              std::string_view path) noexcept;
[[nodiscard]] const DimensionSpec* find_dimension(const ArtefactSchema& s,
                                                  std::string_view name) noexcept;
/// The largest since_minor of a required dataset or attribute: a file needs at least this.
[[nodiscard]] int required_minor(const ArtefactSchema& s) noexcept;

/// One dataset's values, as read from a file or about to be written: the span of `type`
/// holds count() elements in C order (the file's order), the others are empty.
struct DatasetValues {
  ElementType type{ElementType::kFloat64};
  std::vector<std::uint64_t> dims;
  std::span<const double> f64;
  std::span<const std::int32_t> i32;
  std::span<const std::uint8_t> u8;
  std::span<const float> f32;
  std::string units;  ///< its "units" attribute
  /// Product of dims (1 for rank 0).
  [[nodiscard]] std::uint64_t count() const noexcept;
  /// Elements in the span of `type`.
  [[nodiscard]] std::size_t size() const noexcept;
};

struct NamedDataset {
  std::string path;
  DatasetValues values;
};

/// What check_datasets() found. kNone: everything passed.
enum class SchemaFault : std::uint8_t {
  kNone = 0,
  kMissingDataset = 1,  ///< a required dataset (of the file's minor) is absent
  kUnknownDataset = 2,  ///< (writer only) a dataset the schema does not define
  kWrongType = 3,       ///< element type differs from the schema's
  kWrongShape = 4,      ///< rank or an extent differs (or a dimension source is bad)
  kWrongUnits = 5,      ///< "units" attribute differs
  kNonFinite = 6,       ///< NaN or ±inf in a float64 or float32 dataset
  kOutOfRange = 7,      ///< a value outside [min, max] or an index outside its dimension
  kNonMonotonic = 8,    ///< ordering violated (axes: not strictly increasing)
};
[[nodiscard]] const char* to_string(SchemaFault f) noexcept;

struct SchemaFinding {
  SchemaFault fault{SchemaFault::kNone};
  std::string dataset;  ///< path of the offending dataset (empty for kNone)
  std::string message;  ///< names the dataset, the index and the values involved
};

/// The resolved dimension sizes, by name (valid after a kNone check).
struct ResolvedDimension {
  std::string_view name;
  std::int64_t size{-1};  ///< −1: unbound (its source dataset is absent)
};

/// Runs the checks of the file comment over `datasets` for a file of minor `file_minor`:
/// datasets with since_minor > file_minor are not expected; datasets not in the schema are
/// ignored unless `refuse_unknown` (the writer). `resolved`, if given, receives the sizes.
[[nodiscard]] SchemaFinding check_datasets(const ArtefactSchema& schema, int file_minor,
                                           std::span<const NamedDataset> datasets,
                                           bool refuse_unknown = false,
                                           std::vector<ResolvedDimension>* resolved = nullptr);

/// "[40, 36]" for dims.
[[nodiscard]] std::string format_dims(std::span<const std::uint64_t> dims);

}  // namespace ringguard::models
