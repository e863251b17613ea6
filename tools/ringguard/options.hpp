// Numeric inputs of the CLI with their units and accepted ranges, read from a flag or a
// TOML file and checked in one place, so that every bad value is reported with where it
// came from (flag, or file:line and key), the value and the accepted range.
#pragma once

#include <string>

#include "ringguard/models/engine_config.hpp"

namespace ringguard::cli {

struct NumberSpec {
  const char* key;   ///< TOML key (the flag is "--" + key with '_' → '-')
  const char* unit;  ///< for messages and --help
  double lo;
  double hi;
  bool lo_open;                    ///< lo itself excluded
  bool hi_open;                    ///< hi itself excluded
  const char* accepted = nullptr;  ///< how to state the range, if not "lo … hi unit"
};

/// "lo … hi unit" with open ends marked.
[[nodiscard]] std::string range_text(const NumberSpec& s);

/// Checks v against s; on failure writes "[<where>: ]<name> = v is out of range (accepted: …)".
/// `name` is the flag or TOML key the value came from; `where` is "file:line" or empty.
[[nodiscard]] bool check_range(const NumberSpec& s, double v, const std::string& name,
                               const std::string& where, std::string& error);

/// Parses text as a finite number in range; on failure writes a message naming it.
[[nodiscard]] bool parse_number(const NumberSpec& s, const std::string& text,
                                const std::string& name, const std::string& where, double& out,
                                std::string& error);

/// Loads and validates an engine configuration (tools/config); on failure prints
/// "<command>: <every problem>" on stderr and returns false (the commands' exit code 2).
[[nodiscard]] bool load_config(const char* command, const std::string& path,
                               models::EngineConfig& cfg);

}  // namespace ringguard::cli
