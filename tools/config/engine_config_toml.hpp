// The engine configuration in TOML: read, check, and identify it (schema, key by key:
// README.md in this folder; the struct and its accepted ranges: models/.../engine_config.hpp).
//
// load_engine_config() reads every key of every table — an unknown key is an error (typo
// protection) — converts the TOML units (°C, degrees) to the struct's SI units and then runs
// models::validate(), the one statement of what is accepted. Every problem found is
// reported, each naming the file (or the CSV file) and line, the key path as written in
// TOML ("ring.axial_width_m", "bore.hot_spot[2].angle_deg"), the value and what is accepted.
//
// config_hash() identifies a configuration by its values, not its text: two files that
// differ only in comments, key order, number spelling (1.2e-3 vs 0.0012) or the unit a key
// is written in give the same hash. It is FNV-1a 64 over canonical_text(). Setup-time code:
// throws, allocates, reads files.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ringguard/models/engine_config.hpp"

namespace ringguard::config {

using EngineConfig = models::EngineConfig;

/// The schema version this loader reads; every file starts with `schema_version = 1`.
inline constexpr int kSchemaVersion = 1;

/// A configuration that cannot be used. what() lists every problem, one a line, each of the
/// form "<file>:<line>: <key> = <value> … (accepted: …)" (README.md "Errors"; no line for a
/// missing top-level table).
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> problems);
  /// The same problems, one string each.
  [[nodiscard]] const std::vector<std::string>& problems() const noexcept { return problems_; }

 private:
  std::vector<std::string> problems_;
};

/// Reads, converts and validates the engine configuration at `path`. Tables and bore maps
/// given as `{ file = "x.csv" }` are read relative to the TOML file's folder. Throws
/// ConfigError for a missing or unreadable file, TOML syntax errors, unknown keys, wrong
/// types, missing required keys or tables, bad CSV lines or map grids, out-of-range values
/// and cross-field violations (validate()).
[[nodiscard]] EngineConfig load_engine_config(const std::string& path);

/// The same from TOML text (an embedded configuration); `name` stands for the file in every
/// message. `{ file = … }` tables are read relative to the current folder.
[[nodiscard]] EngineConfig load_engine_config_text(const std::string& text,
                                                   const std::string& name);

/// Every field of `c` that the offline solvers read, one "key = value" a line in a fixed
/// order, numbers as %.17g (−0 written as 0), enums by their TOML names; starts with a
/// versioned first line. Two configs have the same text exactly when every such field is
/// equal. The daemon's run settings — [loop], [guard] and [inputs] — are left out: they do
/// not change the artefact, so changing a guard limit must not make the daemon refuse it.
[[nodiscard]] std::string canonical_text(const models::EngineConfig& c);

/// FNV-1a 64 of canonical_text(c), 16 lowercase hex digits.
[[nodiscard]] std::string config_hash(const models::EngineConfig& c);

/// FNV-1a 64 (offset basis 0xcbf29ce484222325, prime 0x100000001b3) of `bytes`, 16
/// lowercase hex digits.
[[nodiscard]] std::string fnv1a64_hex(std::string_view bytes);

}  // namespace ringguard::config
