#include "options.hpp"

#include "config/engine_config_toml.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ringguard::cli {

std::string range_text(const NumberSpec& s) {
  if (s.accepted != nullptr) return s.accepted;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s%g … %g%s%s%s", s.lo_open ? "> " : "", s.lo, s.hi,
                s.hi_open ? " (excluded)" : "", s.unit[0] != '\0' ? " " : "", s.unit);
  return buf;
}

namespace {
std::string prefix(const std::string& where) { return where.empty() ? "" : where + ": "; }
}  // namespace

bool check_range(const NumberSpec& s, double v, const std::string& name, const std::string& where,
                 std::string& error) {
  const bool below = s.lo_open ? !(v > s.lo) : !(v >= s.lo);
  const bool above = s.hi_open ? !(v < s.hi) : !(v <= s.hi);
  if (!std::isfinite(v) || below || above) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "%s = %g is out of range (accepted: %s)", name.c_str(), v,
                  range_text(s).c_str());
    error = prefix(where) + buf;
    return false;
  }
  return true;
}

bool parse_number(const NumberSpec& s, const std::string& text, const std::string& name,
                  const std::string& where, double& out, std::string& error) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    error = prefix(where) + name + ": '" + text +
            "' is not a finite number (accepted: " + range_text(s) + ")";
    return false;
  }
  if (!check_range(s, v, name, where, error)) return false;
  out = v;
  return true;
}

bool load_config(const char* command, const std::string& path, models::EngineConfig& cfg) {
  try {
    cfg = config::load_engine_config(path);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", command, e.what());
    return false;
  }
  return true;
}

}  // namespace ringguard::cli
