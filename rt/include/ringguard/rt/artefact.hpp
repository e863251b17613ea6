// Loading and validating the artefact (issue 6) at daemon start: the HDF5 file written by
// offline/artefact_writer.hpp, laid out and checked by models/artefact_schema.hpp.
//
// load_artefact() reads every dataset the schema defines for the file's minor version into
// memory owned by the returned Artefact (the only allocation phase; afterwards everything
// is const) and gives the real-time code views over it: models::SapphireRomView (and the
// models::SapphireDriveView that says how to feed its inputs), models::EngineArtefactView,
// models::LubricantArtefactView, models::RingTablesView and models::RingEstimatorDataView —
// so that models::RingEstimatorModel(a.ring_tables(), a.ring_estimator_data()) is built
// straight from the loaded memory — and generic access by path.
// It never throws and never crashes on a bad file: it returns a result with an error code
// and a message that names the file and the thing that is wrong. HDF5's automatic error
// printing is off while it probes (and restored afterwards); HDF5's own error text is
// folded into the message instead.
//
// Checks, in order; the first failure is returned:
//   1. the file: present (kFileMissing), readable (kFileUnreadable), an HDF5 signature
//      (kNotHdf5), openable by HDF5 (kTruncated: truncated or its metadata damaged);
//   2. root attributes: schema = "ringguard.artefact" (kNotAnArtefact; a ring-table shard of
//      `ringguard tables --shard` is named as such); schema_version of
//      the same major (kSchemaTooNew / kSchemaTooOld, both versions in the message) and a
//      minor ≥ models::required_minor() (kSchemaTooOld); the required attributes present
//      as strings (kBadAttribute);
//   3. datasets, by models::check_datasets(): presence (kMissingDataset), element type
//      (kWrongType), shape (kWrongShape, expected vs found), units (kWrongUnits), finite
//      values (kNonFinite, with the index), ranges and index bounds (kOutOfRange),
//      ordering of axes and tables (kNonMonotonic, with the index and both values);
//      datasets the schema does not define (a newer minor's) are ignored and listed;
//   4. checksums (models/artefact_checksum.hpp): each dataset's (kChecksumMismatch naming
//      it), then the root checksum over all datasets and root attributes;
//   5. the config hash against the daemon's (kConfigHashMismatch, both hashes);
//   6. the models' own validation of the views (kInvalidModel): the crank, the sapphire
//      model (models::validate), the drive's input count against the sapphire model's, the
//      face tables' axis_uniform flags against their nodes, and a models::RingEstimatorModel
//      built on the ring views (its error() in the message).
// Load time only: allocates, does file I/O; never call it from the RT thread.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ringguard/models/artefact_schema.hpp"
#include "ringguard/models/artefact_views.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_tables.hpp"
#include "ringguard/models/sapphire_risk.hpp"

namespace ringguard::rt {

/// Why a load failed. Every value except kNone means no artefact was returned.
enum class ArtefactError : std::uint8_t {
  kNone = 0,
  kFileMissing = 1,          ///< nothing at the path
  kFileUnreadable = 2,       ///< exists but cannot be read (permissions, a directory, I/O)
  kNotHdf5 = 3,              ///< no HDF5 signature
  kTruncated = 4,            ///< HDF5 signature but HDF5 cannot open it (truncated/damaged)
  kNotAnArtefact = 5,        ///< an HDF5 file without schema = "ringguard.artefact"
  kBadAttribute = 6,         ///< a required root attribute missing, not a string or malformed
  kSchemaTooNew = 7,         ///< the file's major version is newer than this loader's
  kSchemaTooOld = 8,         ///< older major, or a minor below what this loader requires
  kMissingDataset = 9,       ///< a required dataset is absent (named)
  kWrongType = 10,           ///< a dataset's element type differs from the schema
  kWrongShape = 11,          ///< a dataset's shape differs (expected vs found)
  kWrongUnits = 12,          ///< a dataset's "units" attribute differs from the schema
  kNonFinite = 13,           ///< NaN or ±inf (dataset and index)
  kOutOfRange = 14,          ///< a value outside its range or an index outside its dimension
  kNonMonotonic = 15,        ///< an axis not strictly increasing (dataset and index)
  kChecksumMismatch = 16,    ///< a dataset's or the root checksum differs (or is missing)
  kConfigHashMismatch = 17,  ///< made from another configuration than the daemon's
  kInvalidModel = 18,        ///< passed the schema but a model's validation refused it
  kInternal = 19,            ///< unexpected failure (out of memory, an HDF5 call failed)
};

/// Stable identifier, e.g. "missing_dataset".
[[nodiscard]] const char* to_string(ArtefactError e) noexcept;

/// What the file says about itself.
struct ArtefactInfo {
  std::string path;
  std::uint64_t file_bytes{0};
  models::SchemaVersion version;
  std::string generator;
  std::string generator_version;
  std::string config_hash;
  std::string solver_settings;
  std::string created_utc;
  std::uint64_t checksum{0};                  ///< root checksum (verified)
  std::vector<std::string> ignored_datasets;  ///< in the file, not in this schema
};

class Artefact {
 public:
  [[nodiscard]] const ArtefactInfo& info() const noexcept { return info_; }
  /// The sapphire reduced model (validated by models::validate).
  [[nodiscard]] const models::SapphireRomView& sapphire() const noexcept { return sapphire_; }
  /// Model steps between the IR-camera frames the Kalman gain was designed for.
  [[nodiscard]] int sapphire_camera_period_steps() const noexcept { return camera_period_; }
  [[nodiscard]] const models::EngineArtefactView& engine() const noexcept { return engine_; }
  [[nodiscard]] const models::LubricantArtefactView& lubricant() const noexcept {
    return lubricant_;
  }
  /// How to feed the sapphire model's zone inputs (/sapphire/drive).
  [[nodiscard]] const models::SapphireDriveView& sapphire_drive() const noexcept { return drive_; }
  /// The ring tables (/ring), views over this object's memory.
  [[nodiscard]] const models::RingTablesView& ring_tables() const noexcept { return ring_; }
  /// The estimator's ring data (/ring/estimator with the geometry of /engine).
  [[nodiscard]] const models::RingEstimatorDataView& ring_estimator_data() const noexcept {
    return estimator_;
  }
  /// A dataset by path (nullptr when the file's minor does not have it). dims as in the
  /// file; the values in the file's C order, except entries with
  /// memory = kColumnMajor, which are held column-major.
  [[nodiscard]] const models::DatasetValues* dataset(std::string_view path) const noexcept;
  /// Every loaded dataset, schema order.
  [[nodiscard]] std::span<const models::NamedDataset> datasets() const noexcept { return named_; }
  /// The stored checksum of a loaded dataset (0 when absent).
  [[nodiscard]] std::uint64_t dataset_checksum(std::string_view path) const noexcept;
  /// Bytes of the loaded arrays.
  [[nodiscard]] std::uint64_t resident_bytes() const noexcept;

  Artefact(const Artefact&) = delete;
  Artefact& operator=(const Artefact&) = delete;
  ~Artefact() = default;

 private:
  friend struct ArtefactBuilder;
  Artefact() = default;

  ArtefactInfo info_;
  // Storage: one block per type and dataset, sized once; named_ spans point into them.
  std::vector<std::vector<double>> f64_;
  std::vector<std::vector<std::int32_t>> i32_;
  std::vector<std::vector<std::uint8_t>> u8_;
  std::vector<std::vector<float>> f32_;
  std::vector<models::NamedDataset> named_;
  std::vector<std::uint64_t> checksums_;  // per named_ entry
  models::SapphireRomView sapphire_{};
  int camera_period_{0};
  models::EngineArtefactView engine_{};
  models::LubricantArtefactView lubricant_{};
  models::SapphireDriveView drive_{};
  models::RingTablesView ring_{};
  models::RingEstimatorDataView estimator_{};
};

/// Either an artefact (error kNone) or why not.
struct ArtefactLoadResult {
  std::unique_ptr<const Artefact> artefact;
  ArtefactError error{ArtefactError::kNone};
  std::string message;  ///< empty when loaded; otherwise names the file and what is wrong
  [[nodiscard]] bool ok() const noexcept { return artefact != nullptr; }
};

/// Loads and validates `path` for a daemon whose configuration hashes to
/// `expected_config_hash`. Never throws.
[[nodiscard]] ArtefactLoadResult load_artefact(const std::string& path,
                                               std::string_view expected_config_hash) noexcept;

/// The same without the config-hash check (step 5), for tools that inspect a file without
/// a configuration (`ringguard inspect`). Never throws.
[[nodiscard]] ArtefactLoadResult load_artefact_for_inspection(const std::string& path) noexcept;

/// A human summary: the root attributes, the groups' key figures (with the ring tables'
/// grids) and every dataset with type, shape, units, size and checksum. Multi-line, ends with a
/// newline.
[[nodiscard]] std::string artefact_summary_text(const Artefact& a);
/// The same as one JSON object.
[[nodiscard]] std::string artefact_summary_json(const Artefact& a);
/// {"ok": true, "artefact": {summary}} or {"ok": false, "error": "<code>", "message": "…"}.
[[nodiscard]] std::string load_result_json(const ArtefactLoadResult& r);

}  // namespace ringguard::rt
