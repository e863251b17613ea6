// Writes the artefact (issue 6): the HDF5 file the real-time daemon loads, laid out by
// models/artefact_schema.hpp (the schema is the reference for every path, shape and unit)
// and checksummed as models/artefact_checksum.hpp describes (CRC-64/XZ per dataset over
// its path, type, dims and little-endian values; a root checksum over all datasets and the
// root attributes except the creation time).
//
// Contents today: /engine (geometry, the ring nodes and the bore grid of the cycle solver:
// φ_i = 2πi/N, cell centres over [z_tdc, z_tdc + actual stroke + b]), /lubricant (μ(T) of
// the configured law over its validity range; vapour pressure and eq. (23)'s film thinning
// rate m''/ρ vs film temperature at the configured gas side) and /sapphire (every span,
// scalar and limit of the models::SapphireRomView that offline::ThermalRomOnline::view()
// gives, matrices transposed to row-major [rows, cols] in the file, plus the camera period
// the Kalman gain assumes).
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
#include <utility>
#include <vector>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/offline/thermal_rom.hpp"

namespace ringguard::offline {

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

struct ArtefactWriteSummary {
  std::uint64_t checksum{0};  ///< the root checksum written
  std::vector<std::pair<std::string, std::uint64_t>> dataset_checksums;  ///< schema order
  std::uint64_t data_bytes{0};  ///< sum of the datasets' element bytes
};

/// Writes (truncates) `path`. `config` must pass models::validate; `sapphire` must pass
/// models::validate(view); camera_period_steps (≥ 1) is the ThermalRom's
/// camera_period_steps, the cadence its Kalman gain was designed for.
ArtefactWriteSummary write_artefact(const std::string& path, const models::EngineConfig& config,
                                    const ThermalRomOnline& sapphire, int camera_period_steps,
                                    const ArtefactMetadata& meta,
                                    const ArtefactTableOptions& tables = {});

/// The current UTC time as ISO 8601 with seconds ("YYYY-MM-DDThh:mm:ssZ").
std::string utc_now_iso8601();

}  // namespace ringguard::offline
