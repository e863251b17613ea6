// Writes the artefact (issue 6): the HDF5 file the real-time daemon loads, laid out by
// models/artefact_schema.hpp (the schema is the reference for every path, shape and unit)
// and checksummed as models/artefact_checksum.hpp describes (CRC-64/XZ per dataset over
// its path, type, dims and little-endian values; a root checksum over all datasets and the
// root attributes except the creation time).
//
// Contents (schema 1.1): /engine (geometry, the ring nodes and the bore grid of the cycle
// solver: φ_i = 2πi/N, cell centres over [z_tdc, z_tdc + actual stroke + b]), /lubricant
// (μ(T) of the configured law over its validity range; vapour pressure and eq. (23)'s film
// thinning rate m''/ρ vs film temperature at the configured gas side), /sapphire (every
// span, scalar and limit of the models::SapphireRomView that offline::ThermalRomOnline::view()
// gives, matrices transposed to row-major [rows, cols] in the file, plus the camera period
// the Kalman gain assumes, and /sapphire/drive: the zone layout and design-point pattern
// input that drive it), /ring (models::RingTables: both faces' tables with their axes,
// the face values as float32, the 1-D tables and constants) and /ring/estimator
// (models::RingEstimatorData: compliance, dry fit, distortion, the geometry not in /engine).
//
// Table shards (`ringguard tables --shard i/n`, `ringguard tables merge`). A shard file is
// HDF5 with root attribute schema = "ringguard.tables_shard" (kTableShardSchemaName, so the
// daemon refuses it as an artefact with a message saying what it is), the same config hash,
// generator, version and solver settings attributes as an artefact, shard_index,
// shard_count, and "grid" (ring_table_grid_text); datasets /shard/grid (the RingTableGrid as
// 10 float64 in declaration order), /shard/values (float32), /shard/flooded_inlet,
// /shard/detach_psi (float64: offline::RingTablePart). Shard 0 also carries every artefact
// dataset that is not a face table (the engine, lubricant, sapphire model with its drive,
// ring constants and estimator data — computed once, by shard 0) under "/common" + its
// artefact path, each with its artefact checksum. Every dataset has a "checksum"
// attribute (CRC-64/XZ of its shard path) and the root a "checksum" like an artefact's.
// merge_table_shards() checks that all shards share config hash, grid, generator version
// and shard count, that every index is present exactly once and every checksum holds, and
// writes the artefact — dataset for dataset what the unsharded run writes.
//
// Deterministic: the same inputs give the same dataset bytes and checksums; only the
// "created_utc" attribute (outside the checksum) changes from run to run. Before anything
// is written the contents pass models::check_datasets() — the loader's own checks — so the
// writer never produces a file the loader refuses for its values.
//
// Offline only: allocates; throws std::invalid_argument (bad input: the key or dataset, the
// value and what is accepted) or std::runtime_error (HDF5 failure, naming the file and the
// object).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ringguard/models/artefact_schema.hpp"
#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_tables.hpp"
#include "ringguard/offline/ring_tables.hpp"
#include "ringguard/offline/thermal_rom.hpp"

namespace ringguard::offline {

struct SapphireModel;

struct ArtefactMetadata {
  std::string config_hash;                    ///< of the engine configuration; non-empty, printable
  std::string solver_settings;                ///< the settings that made the contents, as text; the
                                              ///< writer appends its own table grids to it
  std::string generator{"ringguard tables"};  ///< program name
  std::string generator_version;              ///< its version (tools/version.hpp kVersion)
  std::string created_utc;  ///< ISO 8601 UTC ("2025-01-31T12:00:00Z"); empty: the time now
};

/// Grids of the lubricant tables. Defaults keep linear interpolation within the schema's
/// stated uncertainty (0.1 % for μ, 0.5 % for the vapour pressure; the test measures it).
struct ArtefactTableOptions {
  double viscosity_spacing_K{0.5};    ///< over the lubricant's [valid_min_K, valid_max_K]; > 0
  double evaporation_min_K{250.0};    ///< film temperature range of the evaporation tables
  double evaporation_max_K{750.0};    ///< > min
  double evaporation_spacing_K{0.5};  ///< > 0
};

/// How the loop drives the sapphire model's inputs (/sapphire/drive, models::SapphireDriveView).
struct SapphireDrive {
  int zones_around{1};
  int zones_axial{1};
  double theta_start_rad{0.0};
  double z_min_m{0.0};  ///< mesh z
  double z_max_m{0.0};  ///< mesh z, > z_min_m
  double mesh_z_offset_m{0.0};
  bool pattern_input{false};
  double pattern_design_W_per_m2{0.0};
  double friction_to_bore_fraction{0.45};
  /// The bore temperature grid (schema 1.2): the reduced model's node outputs on the inner
  /// bore surface as a full grid — angles (rad, increasing in [0, 2π)), rows (mesh z, m,
  /// increasing), node output at [row·angles + angle] (bore_temperature_grid()).
  std::vector<double> bore_theta_rad;
  std::vector<double> bore_z_m;
  std::vector<int> bore_node;
};

/// The drive of a built sapphire model of cfg (its zones, with the full-length default
/// resolved; the pattern input's design value = offline::pattern_scale_W_per_m2).
[[nodiscard]] SapphireDrive sapphire_drive(const models::EngineConfig& cfg, const SapphireModel& m);
/// The drive of a reduced model `rom` of `fe` built with `zones` directly (tests, studies):
/// mesh z = deck z.
[[nodiscard]] SapphireDrive sapphire_drive(const BoreZoneLayout& zones, const CylinderThermalFe& fe,
                                           const ThermalRom& rom, double friction_to_bore_fraction);
/// Fills d.bore_theta_rad / bore_z_m / bore_node from the node outputs of `rom` that lie on
/// the inner bore surface of `fe` (radial index 0). Throws std::invalid_argument when those
/// do not form a full grid (every row with the same angles, at least one of each).
void set_bore_temperature_grid(SapphireDrive& d, const CylinderThermalFe& fe,
                               const ThermalRom& rom);

/// One dataset's contents, owned, in the file's (C) order.
struct ArtefactDataset {
  std::string path;
  models::ElementType type{models::ElementType::kFloat64};
  std::vector<std::uint64_t> dims;
  std::vector<double> f64;
  std::vector<std::int32_t> i32;
  std::vector<std::uint8_t> u8;
  std::vector<float> f32;
  std::string units;  ///< the "units" attribute (the schema's for artefact datasets)
  /// Spans over this object.
  [[nodiscard]] models::DatasetValues values() const;
};

/// Every artefact dataset that is not a face table: /engine, /lubricant, /sapphire (and
/// its drive), the /ring constants and 1-D tables of `ring` (ring_table_constants; its face
/// tables are not read) and /ring/estimator. Throws std::invalid_argument for bad inputs.
[[nodiscard]] std::vector<ArtefactDataset> artefact_common_datasets(
    const models::EngineConfig& config, const ThermalRomOnline& sapphire, int camera_period_steps,
    const SapphireDrive& drive, const models::RingTables& ring,
    const models::RingEstimatorData& estimator, const ArtefactTableOptions& tables = {});

/// The face-table datasets (/ring/upstroke/…, /ring/downstroke/…) of `ring`.
[[nodiscard]] std::vector<ArtefactDataset> ring_face_datasets(const models::RingTables& ring);

/// meta.solver_settings with the lubricant table grids appended: the text write_artefact
/// stores as "solver_settings".
[[nodiscard]] std::string artefact_settings_text(const ArtefactMetadata& meta,
                                                 const models::EngineConfig& config,
                                                 const ArtefactTableOptions& tables = {});

struct ArtefactWriteSummary {
  std::uint64_t checksum{0};  ///< the root checksum written
  std::vector<std::pair<std::string, std::uint64_t>> dataset_checksums;  ///< schema order
  std::uint64_t data_bytes{0};  ///< sum of the datasets' element bytes
};

/// Writes (truncates) `path` with `datasets` (checked by models::check_datasets against the
/// schema of this build, unknown or duplicate paths refused) and meta.solver_settings as
/// given (not appended to).
ArtefactWriteSummary write_artefact_datasets(const std::string& path,
                                             const std::vector<ArtefactDataset>& datasets,
                                             const ArtefactMetadata& meta);

/// Writes (truncates) `path`. `config` must pass models::validate; `sapphire` must pass
/// models::validate(view); camera_period_steps (≥ 1) is the ThermalRom's
/// camera_period_steps, the cadence its Kalman gain was designed for; `ring` the complete
/// tables (generate_ring_tables) and `estimator` make_ring_estimator_data of the config.
ArtefactWriteSummary write_artefact(const std::string& path, const models::EngineConfig& config,
                                    const ThermalRomOnline& sapphire, int camera_period_steps,
                                    const SapphireDrive& drive, const models::RingTables& ring,
                                    const models::RingEstimatorData& estimator,
                                    const ArtefactMetadata& meta,
                                    const ArtefactTableOptions& tables = {});

/// The current UTC time as ISO 8601 with seconds ("YYYY-MM-DDThh:mm:ssZ").
std::string utc_now_iso8601();

// ---- Table shards (file comment).
inline constexpr std::string_view kTableShardSchemaName = "ringguard.tables_shard";
inline constexpr std::string_view kTableShardSchemaVersion = "1.0";

/// Writes (truncates) a shard file. `meta.solver_settings` is stored as given (the final
/// artefact text: artefact_settings_text). `common` must be non-empty exactly for part 0.
void write_table_shard(const std::string& path, const RingTablePart& part,
                       const RingTableGrid& grid, const ArtefactMetadata& meta,
                       const std::vector<ArtefactDataset>& common);

/// A shard file, read and its checksums verified.
struct TableShard {
  std::string path;
  std::string config_hash, generator, generator_version, solver_settings, grid_text, created_utc;
  RingTableGrid grid;
  RingTablePart part;
  std::vector<ArtefactDataset> common;  ///< artefact paths (the "/common" prefix removed)
};

/// Reads a shard file. Throws std::invalid_argument naming the file and what is wrong (not
/// HDF5, not a shard — an artefact is named as such —, a missing attribute or dataset, a
/// checksum mismatch).
[[nodiscard]] TableShard read_table_shard(const std::string& path);

/// Checks the shards belong together (same config hash, grid, generator version and shard
/// count; every index 0 … n−1 exactly once) and writes the artefact to `output`; generator,
/// version, config hash and solver settings from the shards, created_utc as given (empty:
/// now). Throws std::invalid_argument with the reason (naming the files) or
/// std::runtime_error for an HDF5 failure.
ArtefactWriteSummary merge_table_shards(const std::vector<std::string>& shard_paths,
                                        const std::string& output,
                                        const std::string& created_utc = {});

}  // namespace ringguard::offline
