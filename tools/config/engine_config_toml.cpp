// TOML → models::EngineConfig (schema: README.md in this folder).
//
// How a message finds its line. The reader records, for every value it takes from the file
// (or from a CSV table file), where it came from: file, line, TOML key and the value as
// written, keyed by the struct path ("oil.temperature_K"). validate() then reports issues in
// struct terms and describe() turns each into "file:line: <TOML key> = <value> is out of
// range (accepted: …)". A value of the wrong type (or a required key that is missing) is
// stored as NaN / INT_MIN, which every range check refuses, so that validate() also states
// what it would have accepted — the ranges live in one place (models/src/engine_config.cpp).
//
// Every problem is reported, not just the first: reading problems (unknown keys, wrong
// types, missing required keys or tables, bad CSV lines) and then validate()'s issues,
// leaving out those that only repeat a reading problem (see Loader::run).
//
// Units. The TOML keys carry their units like the struct fields; two kinds differ from
// the struct and are converted here (kRenames): absolute temperatures are written in °C
// (`_C`, T_C), angles in degrees (`_deg`); differences of temperature stay in K
// (`amplitude_K`). Each converted key may also be written in SI (`temperature_K`,
// `angle_rad`), read as is. Tables are written `name = { x_unit = [...], y_unit = [...] }`
// or `name = { file = "table.csv" }`; bore maps `name = { file = "map.csv" }` (CSV with the
// header angle_deg,z_m,<value>, one grid point a line).
#include "engine_config_toml.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace ringguard::config {

namespace {

namespace fs = std::filesystem;
using models::CylinderPressureModel;
using models::GasCorrelation;
using models::OilSpecies;
using models::RingTopology;
using models::SupplyMode;
using models::Table1D;
using models::ViscosityLaw;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kZeroCelsius_K = 273.15;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr std::size_t kMaxCsvProblems = 20;  // per file; the rest are not worth listing

// ---------------------------------------------------------------------------------------
// Names: enums, and the TOML keys that differ from the struct fields.

constexpr std::array<std::pair<const char*, ViscosityLaw>, 2> kLaws{{
    {"vogel", ViscosityLaw::kVogel},
    {"walther", ViscosityLaw::kWalther},
}};
constexpr std::array<std::pair<const char*, OilSpecies>, 2> kSpecies{{
    {"squalane", OilSpecies::kSqualane},
    {"triacontane", OilSpecies::kTriacontane},
}};
constexpr std::array<std::pair<const char*, CylinderPressureModel>, 2> kPressureModels{{
    {"motored-polytropic", CylinderPressureModel::kMotoredPolytropic},
    {"table", CylinderPressureModel::kTable},
}};
constexpr std::array<std::pair<const char*, SupplyMode>, 4> kSupplies{{
    {"bore-state", SupplyMode::kBoreState},
    {"constant", SupplyMode::kConstant},
    {"map", SupplyMode::kMap},
    {"flooded", SupplyMode::kFlooded},
}};

constexpr std::array<std::pair<const char*, RingTopology>, 2> kTopologies{{
    {"split", RingTopology::kSplit},
    {"closed", RingTopology::kClosed},
}};

constexpr std::array<std::pair<const char*, GasCorrelation>, 2> kGasCorrelations{{
    {"hohenberg", GasCorrelation::kHohenberg},
    {"woschni", GasCorrelation::kWoschni},
}};

constexpr std::array<std::pair<const char*, models::GuardLevel>, 4> kGuardLevels{{
    {"ok", models::GuardLevel::kOk},
    {"warn", models::GuardLevel::kWarn},
    {"alarm", models::GuardLevel::kAlarm},
    {"shutdown", models::GuardLevel::kShutdown},
}};

constexpr std::array<std::pair<const char*, models::OverrunPolicy>, 3> kOverrunPolicies{{
    {"skip", models::OverrunPolicy::kSkip},
    {"count", models::OverrunPolicy::kCount},
    {"escalate", models::OverrunPolicy::kEscalate},
}};

constexpr std::array<std::pair<const char*, models::InputMode>, 3> kInputModes{{
    {"required", models::InputMode::kRequired},
    {"optional", models::InputMode::kOptional},
    {"off", models::InputMode::kOff},
}};

template <class E, std::size_t N>
std::string name_of(E e, const std::array<std::pair<const char*, E>, N>& names) {
  for (const auto& [n, v] : names) {
    if (v == e) return n;
  }
  return "?" + std::to_string(static_cast<int>(e));
}

template <class E, std::size_t N>
std::string list_of(const std::array<std::pair<const char*, E>, N>& names) {
  std::string s;
  for (const auto& [n, v] : names) s += (s.empty() ? "\"" : ", \"") + std::string(n) + "\"";
  return s;
}

enum class Conv : std::uint8_t { kNone, kCelsius, kDegrees };

double to_si(Conv c, double v) {
  switch (c) {
    case Conv::kCelsius:
      return v + kZeroCelsius_K;
    case Conv::kDegrees:
      return v * kRadPerDeg;
    case Conv::kNone:
      break;
  }
  return v;
}

const char* si_unit(Conv c) {
  switch (c) {
    case Conv::kCelsius:
      return "K";
    case Conv::kDegrees:
      return "rad";
    case Conv::kNone:
      break;
  }
  return "";
}

const char* toml_unit(Conv c) {
  switch (c) {
    case Conv::kCelsius:
      return " in °C";
    case Conv::kDegrees:
      return " in degrees";
    case Conv::kNone:
      break;
  }
  return "";
}

// A struct field whose TOML key differs: `field` inside the struct path `context` (without
// indices) is written `toml` in the file, in the units of `conv`. A converted key may also be
// written in the struct's SI unit as `si_toml` (then not converted): `temperature_C = 80`
// and `temperature_K = 353.15` are the same value, and giving both is an error.
struct Rename {
  const char* context;
  const char* field;
  const char* toml;
  Conv conv;
  const char* si_toml;  // nullptr: no SI spelling
};

constexpr std::array<Rename, 85> kRenames{{
    {"oil", "temperature_K", "temperature_C", Conv::kCelsius, "temperature_K"},
    {"oil.lubricant", "valid_min_K", "valid_min_C", Conv::kCelsius, "valid_min_K"},
    {"oil.lubricant", "valid_max_K", "valid_max_C", Conv::kCelsius, "valid_max_K"},
    {"bore", "temperature_axial_K", "temperature_axial", Conv::kNone, nullptr},
    {"bore.temperature_axial_K", "x", "z_m", Conv::kNone, nullptr},
    {"bore.temperature_axial_K", "y", "T_C", Conv::kCelsius, "T_K"},
    {"bore", "hot_spots", "hot_spot", Conv::kNone, nullptr},
    {"bore.hot_spots", "angle_rad", "angle_deg", Conv::kDegrees, "angle_rad"},
    {"bore.hot_spots", "width_angle_rad", "width_angle_deg", Conv::kDegrees, "width_angle_rad"},
    {"bore.distortion", "phase_rad", "phase_deg", Conv::kDegrees, "phase_rad"},
    {"bore.distortion.axial_scale", "x", "z_m", Conv::kNone, nullptr},
    {"bore.distortion.axial_scale", "y", "factor", Conv::kNone, nullptr},
    {"bore.distortion", "axial_phase_rad", "axial_phase", Conv::kNone, nullptr},
    {"bore.distortion.axial_phase_rad", "x", "z_m", Conv::kNone, nullptr},
    {"bore.distortion.axial_phase_rad", "y", "phase_deg", Conv::kDegrees, "phase_rad"},
    {"bore", "distortion_map_m", "distortion_map", Conv::kNone, nullptr},
    {"bore.distortion_map_m", "angle_rad", "angle_deg", Conv::kDegrees, "angle_rad"},
    {"bore.distortion_map_m", "value", "radial_m", Conv::kNone, nullptr},
    {"bore", "temperature_map_K", "temperature_map", Conv::kNone, nullptr},
    {"bore.temperature_map_K", "angle_rad", "angle_deg", Conv::kDegrees, "angle_rad"},
    {"bore.temperature_map_K", "value", "T_C", Conv::kCelsius, "T_K"},
    {"operating", "cylinder_pressure_Pa", "cylinder_pressure", Conv::kNone, nullptr},
    {"operating.cylinder_pressure_Pa", "x", "crank_deg", Conv::kNone, nullptr},
    {"operating.cylinder_pressure_Pa", "y", "p_Pa", Conv::kNone, nullptr},
    {"operating", "back_pressure_Pa", "back_pressure", Conv::kNone, nullptr},
    {"operating.back_pressure_Pa", "x", "crank_deg", Conv::kNone, nullptr},
    {"operating.back_pressure_Pa", "y", "p_Pa", Conv::kNone, nullptr},
    {"operating", "piston_tilt_rad", "piston_tilt", Conv::kNone, nullptr},
    {"operating.piston_tilt_rad", "x", "crank_deg", Conv::kNone, nullptr},
    {"operating.piston_tilt_rad", "y", "tilt_rad", Conv::kNone, nullptr},
    {"operating", "piston_lateral_m", "piston_lateral", Conv::kNone, nullptr},
    {"operating.piston_lateral_m", "x", "crank_deg", Conv::kNone, nullptr},
    {"operating.piston_lateral_m", "y", "lateral_m", Conv::kNone, nullptr},
    {"operating", "supply_map_m", "supply_map", Conv::kNone, nullptr},
    {"operating.supply_map_m", "angle_rad", "angle_deg", Conv::kDegrees, "angle_rad"},
    {"operating.supply_map_m", "value", "film_m", Conv::kNone, nullptr},
    {"sapphire", "outer_ambient_K", "outer_ambient_C", Conv::kCelsius, "outer_ambient_K"},
    {"sapphire", "top_end_temperature_K", "top_end_temperature_C", Conv::kCelsius,
     "top_end_temperature_K"},
    {"sapphire", "bottom_end_temperature_K", "bottom_end_temperature_C", Conv::kCelsius,
     "bottom_end_temperature_K"},
    {"sapphire", "intake_temperature_K", "intake_temperature_C", Conv::kCelsius,
     "intake_temperature_K"},
    {"sapphire", "surface_temperature_limit_K", "surface_temperature_limit_C", Conv::kCelsius,
     "surface_temperature_limit_K"},
    {"sapphire", "tensile_strength_Pa", "tensile_strength", Conv::kNone, nullptr},
    {"sapphire.tensile_strength_Pa", "x", "T_C", Conv::kCelsius, "T_K"},
    {"sapphire.tensile_strength_Pa", "y", "strength_Pa", Conv::kNone, nullptr},
    {"guard.surface_temperature.warn", "threshold", "threshold_C", Conv::kCelsius, "threshold_K"},
    {"guard.surface_temperature.warn", "deadband", "deadband_K", Conv::kNone, nullptr},
    {"guard.surface_temperature.alarm", "threshold", "threshold_C", Conv::kCelsius, "threshold_K"},
    {"guard.surface_temperature.alarm", "deadband", "deadband_K", Conv::kNone, nullptr},
    {"guard.surface_temperature.shutdown", "threshold", "threshold_C", Conv::kCelsius,
     "threshold_K"},
    {"guard.surface_temperature.shutdown", "deadband", "deadband_K", Conv::kNone, nullptr},
    {"guard.through_wall_delta.warn", "threshold", "threshold_K", Conv::kNone, nullptr},
    {"guard.through_wall_delta.warn", "deadband", "deadband_K", Conv::kNone, nullptr},
    {"guard.through_wall_delta.alarm", "threshold", "threshold_K", Conv::kNone, nullptr},
    {"guard.through_wall_delta.alarm", "deadband", "deadband_K", Conv::kNone, nullptr},
    {"guard.through_wall_delta.shutdown", "threshold", "threshold_K", Conv::kNone, nullptr},
    {"guard.through_wall_delta.shutdown", "deadband", "deadband_K", Conv::kNone, nullptr},
    {"guard.wear_rate.warn", "threshold", "threshold_m_per_s", Conv::kNone, nullptr},
    {"guard.wear_rate.warn", "deadband", "deadband_m_per_s", Conv::kNone, nullptr},
    {"guard.wear_rate.alarm", "threshold", "threshold_m_per_s", Conv::kNone, nullptr},
    {"guard.wear_rate.alarm", "deadband", "deadband_m_per_s", Conv::kNone, nullptr},
    {"guard.wear_rate.shutdown", "threshold", "threshold_m_per_s", Conv::kNone, nullptr},
    {"guard.wear_rate.shutdown", "deadband", "deadband_m_per_s", Conv::kNone, nullptr},
    {"guard.heating_rate.warn", "threshold", "threshold_K_per_s", Conv::kNone, nullptr},
    {"guard.heating_rate.warn", "deadband", "deadband_K_per_s", Conv::kNone, nullptr},
    {"guard.heating_rate.alarm", "threshold", "threshold_K_per_s", Conv::kNone, nullptr},
    {"guard.heating_rate.alarm", "deadband", "deadband_K_per_s", Conv::kNone, nullptr},
    {"guard.heating_rate.shutdown", "threshold", "threshold_K_per_s", Conv::kNone, nullptr},
    {"guard.heating_rate.shutdown", "deadband", "deadband_K_per_s", Conv::kNone, nullptr},
    {"inputs.speed", "min", "min_rpm", Conv::kNone, nullptr},
    {"inputs.speed", "max", "max_rpm", Conv::kNone, nullptr},
    {"inputs.speed", "max_rate_per_s", "max_rate_rpm_per_s", Conv::kNone, nullptr},
    {"inputs.cylinder_pressure", "min", "min_Pa", Conv::kNone, nullptr},
    {"inputs.cylinder_pressure", "max", "max_Pa", Conv::kNone, nullptr},
    {"inputs.oil_temperature", "min", "min_C", Conv::kCelsius, "min_K"},
    {"inputs.oil_temperature", "max", "max_C", Conv::kCelsius, "max_K"},
    {"inputs.oil_temperature", "max_rate_per_s", "max_rate_K_per_s", Conv::kNone, nullptr},
    {"inputs.coolant_temperature", "min", "min_C", Conv::kCelsius, "min_K"},
    {"inputs.coolant_temperature", "max", "max_C", Conv::kCelsius, "max_K"},
    {"inputs.coolant_temperature", "max_rate_per_s", "max_rate_K_per_s", Conv::kNone, nullptr},
    {"inputs.ir_zones", "min", "min_C", Conv::kCelsius, "min_K"},
    {"inputs.ir_zones", "max", "max_C", Conv::kCelsius, "max_K"},
    {"inputs.ir_zones", "max_rate_per_s", "max_rate_K_per_s", Conv::kNone, nullptr},
    {"inputs.supplied_film", "min", "min_m", Conv::kNone, nullptr},
    {"inputs.supplied_film", "max", "max_m", Conv::kNone, nullptr},
    {"inputs.supplied_film", "max_rate_per_s", "max_rate_m_per_s", Conv::kNone, nullptr},
}};

const Rename* find_rename(const std::string& context, std::string_view field) {
  for (const auto& r : kRenames) {
    if (context == r.context && field == r.field) return &r;
  }
  return nullptr;
}

std::string join(const std::string& path, std::string_view name) {
  return path.empty() ? std::string(name) : path + "." + std::string(name);
}

std::string idx(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

std::string strip_indices(const std::string& path) {
  std::string out;
  bool in_index = false;
  for (const char ch : path) {
    if (ch == '[') in_index = true;
    if (!in_index) out += ch;
    if (ch == ']') in_index = false;
  }
  return out;
}

// The parent of a key path: "a.b[2]" → "a.b", "a.b" → "a", "a" → "".
std::string parent_of(const std::string& key) {
  if (!key.empty() && key.back() == ']') return key.substr(0, key.rfind('['));
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

// Struct key path → TOML key path ("bore.hot_spots[1].angle_rad" → "bore.hot_spot[1].
// angle_deg"), for issues about values the file does not set.
std::string to_toml_key(const std::string& struct_key) {
  std::string out;
  std::string context;
  std::size_t pos = 0;
  while (pos <= struct_key.size()) {
    const auto dot = struct_key.find('.', pos);
    const std::string seg =
        struct_key.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    const auto bracket = seg.find('[');
    const std::string name = seg.substr(0, bracket);
    const std::string index = bracket == std::string::npos ? "" : seg.substr(bracket);
    const Rename* r = find_rename(context, name);
    out = join(out, (r != nullptr ? std::string(r->toml) : name) + index);
    context = join(context, name);
    if (dot == std::string::npos) break;
    pos = dot + 1;
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Value text.

std::string shortest(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

std::string value_text(const toml::node& n) {
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) return shortest(f->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* s = n.as_string()) {
    const std::string& v = s->get();
    return "\"" + (v.size() > 60 ? v.substr(0, 57) + "..." : v) + "\"";
  }
  if (const auto* a = n.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size() && i < 4; ++i) {
      out += (i == 0 ? "" : ", ") + value_text(*a->get(i));
    }
    return out + (a->size() > 4 ? ", …]" : "]");
  }
  if (n.is_table()) return "{…}";
  return "(a date/time)";
}

int line_of(const toml::source_region& r) { return static_cast<int>(r.begin.line); }

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::optional<double> parse_double(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

// ---------------------------------------------------------------------------------------
// The reader.

// Where a value came from.
struct Origin {
  std::string file;
  int line{0};           // 0: no line (not used for values from a file)
  std::string toml_key;  // as written in the file
  std::string text;      // the scalar as written; empty for arrays and tables
  Conv conv{Conv::kNone};
};

// One problem found while reading. `struct_key` set: a wrong type or a missing required
// value, completed with validate()'s accepted range once the whole file is read.
struct Problem {
  std::string text;
  std::string struct_key;
  std::string expected;
};

// A CSV column: its header name, the SI spelling (read without conversion; empty: none)
// and the conversion of the values under `name`.
struct Column {
  std::string name;
  std::string alt;
  Conv conv{Conv::kNone};
};

// A CSV file as read: the file as messages show it, each column's header as written and
// its conversion, and every data row that parsed (values in SI).
struct Csv {
  struct Row {
    int line{0};
    std::vector<double> v;
    std::vector<std::string> text;
  };
  std::string shown;
  std::vector<std::string> names;
  std::vector<Conv> conv;
  std::vector<Row> rows;
};

// key at or below prefix: "a.b" is under "a.b", "a.b[2]" and "a.b.c" too, "a.bc" is not.
bool under(const std::string& key, const std::string& prefix) {
  if (key.rfind(prefix, 0) != 0) return false;
  return key.size() == prefix.size() || key[prefix.size()] == '[' || key[prefix.size()] == '.';
}

// "nan" as a word in an accepted range: the range was computed from a value that is itself
// refused (and reported on its own), e.g. the conrod bound from a NaN stroke.
bool mentions_nan(const std::string& s) {
  for (auto p = s.find("nan"); p != std::string::npos; p = s.find("nan", p + 1)) {
    const auto letter = [](char ch) { return std::isalpha(static_cast<unsigned char>(ch)) != 0; };
    const bool before = p > 0 && letter(s[p - 1]);
    const bool after = p + 3 < s.size() && letter(s[p + 3]);
    if (!before && !after) return true;
  }
  return false;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(std::string_view(line).substr(
        start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

class Loader {
 public:
  explicit Loader(std::string path) : path_(std::move(path)), dir_(fs::path(path_).parent_path()) {}
  Loader(std::string name, std::string text)
      : path_(std::move(name)),
        dir_(fs::current_path()),
        text_(std::move(text)),
        from_text_(true) {}

  EngineConfig run();

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] std::string where(const toml::node& n) const {
    return path_ + ":" + std::to_string(line_of(n.source()));
  }
  void fail(std::string text) { problems_.push_back({std::move(text), {}, {}}); }
  void fail_typed(std::string text, std::string struct_key, std::string expected) {
    problems_.push_back({std::move(text), std::move(struct_key), std::move(expected)});
  }
  void record(const std::string& struct_key, Origin o) { origins_[struct_key] = std::move(o); }
  /// validate() issues at or under `struct_key` are consequences of a reported reading
  /// problem (a missing table, an unreadable CSV file) and are not listed again.
  void spoil(const std::string& struct_key) { spoiled_.push_back(struct_key); }

  /// Reads the CSV file named by `file_node` (relative to the TOML file's folder) with the
  /// given columns; nullopt (and the problems reported) when it cannot be used at all. Bad
  /// data lines are reported and skipped.
  std::optional<Csv> read_csv(const toml::node& file_node, const std::string& tkey,
                              const std::vector<Column>& cols);

 private:
  [[nodiscard]] std::string describe(const models::ConfigIssue& is) const;
  [[nodiscard]] bool spoiled(const std::string& key) const {
    return std::any_of(spoiled_.begin(), spoiled_.end(),
                       [&](const std::string& p) { return under(key, p); });
  }

  std::string path_;
  fs::path dir_;
  std::string text_;  // the TOML itself when from_text_ (an embedded configuration)
  bool from_text_{false};
  std::vector<Problem> problems_;
  std::map<std::string, Origin> origins_;
  std::vector<std::string> spoiled_;
};

// One TOML table being read into one struct: every key asked for is known; finish()
// reports the others.
class Section {
 public:
  Section(Loader& ld, const toml::table& t, std::string tpath, std::string spath)
      : ld_(&ld),
        t_(&t),
        tpath_(std::move(tpath)),
        spath_(std::move(spath)),
        context_(strip_indices(spath_)) {}

  void number(const char* field, double& out, bool required = false) {
    Key k = key(field);
    const toml::node* n = lookup(k);
    if (n == nullptr) {
      if (required) {
        out = kNaN;
        missing(k, "a number" + std::string(toml_unit(k.conv)));
      }
      return;
    }
    if (n->is_integer() || n->is_floating_point()) {
      out = to_si(k.conv, n->value<double>().value_or(kNaN));
      ld_->record(k.skey, {ld_->path(), line_of(n->source()), k.tkey, value_text(*n), k.conv});
    } else {
      out = kNaN;
      wrong_type(*n, k, "a number" + std::string(toml_unit(k.conv)));
    }
  }

  void integer(const char* field, int& out, bool required = false) {
    Key k = key(field);
    const toml::node* n = lookup(k);
    if (n == nullptr) {
      if (required) {
        out = INT_MIN;
        missing(k, "a whole number");
      }
      return;
    }
    if (const auto* i = n->as_integer()) {
      // Saturated: validate() refuses it and the message shows the number as written.
      out = static_cast<int>(std::clamp<std::int64_t>(i->get(), INT_MIN, INT_MAX));
      ld_->record(k.skey, {ld_->path(), line_of(n->source()), k.tkey, value_text(*n), k.conv});
    } else {
      out = INT_MIN;
      wrong_type(*n, k, "a whole number (TOML integer, no decimal point)");
    }
  }

  void text(const char* field, std::string& out) {
    Key k = key(field);
    const toml::node* n = lookup(k);
    if (n == nullptr) return;
    if (const auto* s = n->as_string()) {
      out = s->get();
      ld_->record(k.skey, {ld_->path(), line_of(n->source()), k.tkey, value_text(*n), k.conv});
    } else {
      out.clear();
      wrong_type(*n, k, "a string");
    }
  }

  void flag(const char* field, bool& out) {
    Key k = key(field);
    const toml::node* n = lookup(k);
    if (n == nullptr) return;
    if (const auto* b = n->as_boolean()) {
      out = b->get();
      ld_->record(k.skey, {ld_->path(), line_of(n->source()), k.tkey, value_text(*n), k.conv});
    } else {
      ld_->fail(ld_->where(*n) + ": " + k.tkey + " = " + value_text(*n) + " has the wrong type: " +
                type_name(*n) + " (expected: a boolean; accepted: true or false)");
      ld_->spoil(k.skey);
    }
  }

  template <class E, std::size_t N>
  void choice(const char* field, E& out, const std::array<std::pair<const char*, E>, N>& names) {
    Key k = key(field);
    const toml::node* n = lookup(k);
    if (n == nullptr) return;
    const auto* s = n->as_string();
    if (s == nullptr) {
      ld_->fail(ld_->where(*n) + ": " + k.tkey + " = " + value_text(*n) + " has the wrong type: " +
                type_name(*n) + " (expected: a string; accepted: " + list_of(names) + ")");
      ld_->spoil(k.skey);
      return;
    }
    for (const auto& [name, value] : names) {
      if (s->get() == name) {
        out = value;
        ld_->record(k.skey, {ld_->path(), line_of(n->source()), k.tkey, value_text(*n), k.conv});
        return;
      }
    }
    ld_->fail(ld_->where(*n) + ": " + k.tkey + " = " + value_text(*n) +
              " is out of range (accepted: " + list_of(names) + ")");
    ld_->spoil(k.skey);
  }

  void numbers(const char* field, std::vector<double>& out) {
    Key k = key(field);
    if (const toml::node* n = lookup(k)) read_array(*n, k, out);
  }

  // A table y(x) written { x_name = [...], y_name = [...] } or { file = "table.csv" }.
  void table1d(const char* field, Table1D& out) {
    const Key k = key(field);
    const toml::node* n = t_->get(k.toml);
    if (n == nullptr) return;
    const auto* tbl = n->as_table();
    Section sub(*ld_, tbl != nullptr ? *tbl : empty_table(), k.tkey, k.skey);
    Key kx = sub.key("x");
    Key ky = sub.key("y");
    const Key kf = sub.key("file");
    if (tbl == nullptr) {
      ld_->fail(ld_->where(*n) + ": " + k.tkey + " = " + value_text(*n) +
                " has the wrong type: " + type_name(*n) + " (expected: a table { " + kx.toml +
                " = [...], " + ky.toml + " = [...] } or { file = \"table.csv\" })");
      ld_->spoil(k.skey);
      return;
    }
    ld_->record(k.skey, {ld_->path(), line_of(n->source()), k.tkey, "", Conv::kNone});
    out = Table1D{};
    const std::vector<Column> cols{column(kx), column(ky)};
    const toml::node* file = tbl->get(kf.toml);
    const toml::node* nx = sub.lookup(kx);
    const toml::node* ny = sub.lookup(ky);
    if (file != nullptr && (nx != nullptr || ny != nullptr)) {
      ld_->fail(ld_->where(*file) + ": " + k.tkey + ".file = " + value_text(*file) +
                " is given together with " + k.tkey + "." + kx.toml + "/" + ky.toml +
                " (accepted: either file = \"table.csv\" or the two arrays)");
      ld_->spoil(k.skey);
    } else if (file != nullptr) {
      if (const auto csv = ld_->read_csv(*file, k.tkey, cols)) {
        ld_->record(k.skey, {ld_->path(), line_of(n->source()),
                             k.tkey + " (file " + csv->shown + ")", "", Conv::kNone});
        for (const auto& row : csv->rows) {
          const std::size_t i = out.x.size();
          out.x.push_back(row.v[0]);
          out.y.push_back(row.v[1]);
          ld_->record(idx(k.skey + ".x", i),
                      {csv->shown, row.line, idx(k.tkey + "." + csv->names[0], i), row.text[0],
                       csv->conv[0]});
          ld_->record(idx(k.skey + ".y", i),
                      {csv->shown, row.line, idx(k.tkey + "." + csv->names[1], i), row.text[1],
                       csv->conv[1]});
        }
      } else {
        ld_->spoil(k.skey);
      }
    } else {
      if (nx != nullptr) sub.read_array(*nx, kx, out.x);
      if (ny != nullptr) sub.read_array(*ny, ky, out.y);
    }
    sub.finish();
  }

  // A map v(φ, z) written { file = "map.csv" }: a CSV file with the header
  // angle_deg,z_m,<value> and one grid point a line, in any order.
  void map(const char* field, models::BoreMap& out) {
    const Key k = key(field);
    const toml::node* n = t_->get(k.toml);
    if (n == nullptr) return;
    const auto* tbl = n->as_table();
    Section sub(*ld_, tbl != nullptr ? *tbl : empty_table(), k.tkey, k.skey);
    const std::vector<Column> cols{column(sub.key("angle_rad", false)),
                                   column(sub.key("z_m", false)), column(sub.key("value", false))};
    const std::string header = cols[0].name + "," + cols[1].name + "," + cols[2].name;
    const Key kf = sub.key("file");
    const toml::node* file = tbl != nullptr ? tbl->get(kf.toml) : nullptr;
    if (file == nullptr) {
      ld_->fail(ld_->where(*n) + ": " + k.tkey + " = " + value_text(*n) +
                (tbl == nullptr ? " has the wrong type: " + type_name(*n) : " has no file") +
                " (expected: a table { file = \"map.csv\" }, the CSV header " + header + ")");
      ld_->spoil(k.skey);
      return;
    }
    ld_->record(k.skey, {ld_->path(), line_of(n->source()), k.tkey, "", Conv::kNone});
    sub.finish();
    out = models::BoreMap{};
    const auto csv = ld_->read_csv(*file, k.tkey, cols);
    if (csv) {
      ld_->record(k.skey, {ld_->path(), line_of(n->source()), k.tkey + " (file " + csv->shown + ")",
                           "", Conv::kNone});
    }
    if (!csv || !build_map(*csv, k, out)) {
      out = models::BoreMap{};
      ld_->spoil(k.skey);
    }
  }

  // A sub-table [a.b] (or inline table) to be read by a Section of its own. A missing
  // table is an error when `required_keys` names what it must hold.
  std::optional<Section> section(const char* field, const char* required_keys = nullptr) {
    const Key k = key(field);
    const toml::node* n = t_->get(k.toml);
    if (n == nullptr) {
      if (required_keys != nullptr) {
        ld_->fail(ld_->path() + ": [" + k.tkey + "] is missing (accepted: a [" + k.tkey +
                  "] table with at least " + required_keys + ")");
        ld_->spoil(k.skey);
      }
      return std::nullopt;
    }
    const auto* tbl = n->as_table();
    if (tbl == nullptr) {
      ld_->fail(ld_->where(*n) + ": " + k.tkey + " = " + value_text(*n) +
                " has the wrong type: " + type_name(*n) + " (expected: a table [" + k.tkey + "])");
      ld_->spoil(k.skey);
      return std::nullopt;
    }
    ld_->record(k.skey, {ld_->path(), line_of(n->source()), k.tkey, "", Conv::kNone});
    return Section(*ld_, *tbl, k.tkey, k.skey);
  }

  // An array of tables [[a.b]], one Section per element.
  std::vector<Section> sections(const char* field) {
    const Key k = key(field);
    std::vector<Section> out;
    const toml::node* n = t_->get(k.toml);
    if (n == nullptr) return out;
    const auto* arr = n->as_array();
    if (arr == nullptr) {
      ld_->fail(ld_->where(*n) + ": " + k.tkey + " = " + value_text(*n) +
                " has the wrong type: " + type_name(*n) + " (expected: an array of tables, " +
                "one [[" + k.tkey + "]] block each)");
      ld_->spoil(k.skey);
      return out;
    }
    ld_->record(k.skey, {ld_->path(), line_of(n->source()), k.tkey, "", Conv::kNone});
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& el = *arr->get(i);
      if (const auto* tbl = el.as_table()) {
        ld_->record(idx(k.skey, i),
                    {ld_->path(), line_of(el.source()), idx(k.tkey, i), "", Conv::kNone});
        out.emplace_back(*ld_, *tbl, idx(k.tkey, i), idx(k.skey, i));
      } else {
        ld_->fail(ld_->where(el) + ": " + idx(k.tkey, i) + " = " + value_text(el) +
                  " has the wrong type: " + type_name(el) + " (expected: a table, one [[" + k.tkey +
                  "]] block)");
        ld_->spoil(k.skey);
      }
    }
    return out;
  }

  // A key read by hand (schema_version): marks it known.
  const toml::node* raw(const char* field) { return t_->get(key(field).toml); }

  void finish() {
    for (auto&& [k, v] : *t_) {
      const std::string name(k.str());
      if (std::find(known_.begin(), known_.end(), name) != known_.end()) continue;
      std::string best;
      std::size_t best_d = std::numeric_limits<std::size_t>::max();
      for (const auto& cand : known_) {
        const std::size_t d = edit_distance(name, cand);
        if (d < best_d) {
          best_d = d;
          best = cand;
        }
      }
      const int line = k.source().begin.line != 0 ? line_of(k.source()) : line_of(v.source());
      std::string msg = ld_->path() + ":" + std::to_string(line) + ": unknown key " +
                        join(tpath_, name) + " = " + value_text(v) + " (";
      if (best_d <= std::max<std::size_t>(2, name.size() / 3)) {
        msg += "did you mean " + join(tpath_, best) + "? ";
      }
      msg += "accepted keys in " + (tpath_.empty() ? std::string("the top level") : tpath_) + ": ";
      for (std::size_t i = 0; i < known_.size(); ++i) msg += (i == 0 ? "" : ", ") + known_[i];
      ld_->fail(msg + ")");
    }
  }

 private:
  struct Key {
    std::string toml;  // name in this TOML table
    std::string tkey;  // full TOML key path
    std::string skey;  // full struct key path
    Conv conv;
    std::string alt;  // the SI spelling of a converted key (empty: none)
  };

  static const toml::table& empty_table() {
    static const toml::table t;
    return t;
  }

  static Column column(const Key& k) { return {k.toml, k.alt, k.conv}; }

  // `known`: the name is accepted in this TOML table (false for CSV column names).
  Key key(std::string_view field, bool known = true) {
    const Rename* r = find_rename(context_, field);
    Key k{r != nullptr ? r->toml : std::string(field),
          {},
          join(spath_, field),
          r != nullptr ? r->conv : Conv::kNone,
          r != nullptr && r->si_toml != nullptr ? r->si_toml : std::string()};
    k.tkey = join(tpath_, k.toml);
    if (known) {
      for (const std::string& name : {k.toml, k.alt}) {
        if (!name.empty() && std::find(known_.begin(), known_.end(), name) == known_.end()) {
          known_.push_back(name);
        }
      }
    }
    return k;
  }

  // The node under either spelling of k; switches k to the SI spelling (no conversion) when
  // that is the one written. Both written: an error, the converted one is read.
  const toml::node* lookup(Key& k) {
    const toml::node* n = t_->get(k.toml);
    if (k.alt.empty()) return n;
    const toml::node* a = t_->get(k.alt);
    if (a == nullptr) return n;
    const std::string alt_tkey = join(tpath_, k.alt);
    if (n != nullptr) {
      ld_->fail(ld_->where(*a) + ": " + alt_tkey + " = " + value_text(*a) + " repeats " + k.tkey +
                " = " + value_text(*n) + " (line " + std::to_string(line_of(n->source())) +
                ") (accepted: one of " + k.tkey + " and " + alt_tkey + ")");
      return n;
    }
    k.toml = k.alt;
    k.tkey = alt_tkey;
    k.conv = Conv::kNone;
    return a;
  }

  void wrong_type(const toml::node& n, const Key& k, std::string expected) {
    ld_->fail_typed(ld_->where(n) + ": " + k.tkey + " = " + value_text(n) +
                        " has the wrong type: " + type_name(n),
                    k.skey, std::move(expected));
  }

  void missing(const Key& k, std::string expected) {
    const std::string where =
        ld_->path() +
        (line_of(t_->source()) > 0 ? ":" + std::to_string(line_of(t_->source())) : std::string());
    ld_->fail_typed(where + ": " + k.tkey + " is missing", k.skey, std::move(expected));
  }

  void read_array(const toml::node& n, const Key& k, std::vector<double>& out) {
    out.clear();
    const auto* arr = n.as_array();
    if (arr == nullptr) {
      wrong_type(n, k, "an array of numbers" + std::string(toml_unit(k.conv)));
      return;
    }
    ld_->record(k.skey, {ld_->path(), line_of(n.source()), k.tkey, "", k.conv});
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& el = *arr->get(i);
      const Key ke{k.toml, idx(k.tkey, i), idx(k.skey, i), k.conv, {}};
      if (el.is_integer() || el.is_floating_point()) {
        out.push_back(to_si(k.conv, el.value<double>().value_or(kNaN)));
        ld_->record(ke.skey, {ld_->path(), line_of(el.source()), ke.tkey, value_text(el), k.conv});
      } else {
        out.push_back(kNaN);
        wrong_type(el, ke, "a number" + std::string(toml_unit(k.conv)));
      }
    }
  }

  // The rows of a map CSV onto the grid: the distinct angles and axial positions, each
  // combination exactly once. Reports and returns false when they do not form a grid.
  bool build_map(const Csv& csv, const Key& k, models::BoreMap& out) {
    const std::string at = csv.shown + ":";
    const std::string what = ": " + k.tkey + ".file: ";
    bool ok = true;
    for (const auto& row : csv.rows) {
      if (!std::isfinite(row.v[0]) || !std::isfinite(row.v[1])) {
        ld_->fail(at + std::to_string(row.line) + what + csv.names[0] + " = " + row.text[0] + ", " +
                  csv.names[1] + " = " + row.text[1] +
                  " is out of range (accepted: finite grid coordinates)");
        ok = false;
      }
    }
    if (!ok) return false;
    auto& a = out.angle_rad;
    auto& z = out.z_m;
    for (const auto& row : csv.rows) {
      a.push_back(row.v[0]);
      z.push_back(row.v[1]);
    }
    for (auto* g : {&a, &z}) {
      std::sort(g->begin(), g->end());
      g->erase(std::unique(g->begin(), g->end()), g->end());
    }
    const std::size_t na = a.size();
    const std::size_t nz = z.size();
    const auto pos = [](const std::vector<double>& g, double v) {
      return static_cast<std::size_t>(std::lower_bound(g.begin(), g.end(), v) - g.begin());
    };
    out.value.assign(na * nz, kNaN);
    std::vector<int> line_at(na * nz, 0);
    for (const auto& row : csv.rows) {
      const std::size_t i = pos(a, row.v[0]);
      const std::size_t j = pos(z, row.v[1]);
      const std::size_t q = j * na + i;
      if (line_at[q] != 0) {
        ld_->fail(at + std::to_string(row.line) + what + "point " + csv.names[0] + " = " +
                  row.text[0] + ", " + csv.names[1] + " = " + row.text[1] +
                  " is given twice (first on line " + std::to_string(line_at[q]) +
                  ") (accepted: each grid point once)");
        ok = false;
        continue;
      }
      line_at[q] = row.line;
      out.value[q] = row.v[2];
      // Messages about a grid value or coordinate point at the line that gave it.
      ld_->record(idx(k.skey + ".value", q),
                  {csv.shown, row.line, k.tkey + "." + csv.names[2], row.text[2], csv.conv[2]});
      ld_->record(idx(k.skey + ".angle_rad", i),
                  {csv.shown, row.line, k.tkey + "." + csv.names[0], row.text[0], csv.conv[0]});
      ld_->record(idx(k.skey + ".z_m", j),
                  {csv.shown, row.line, k.tkey + "." + csv.names[1], row.text[1], csv.conv[1]});
    }
    const auto hole = std::find(line_at.begin(), line_at.end(), 0);
    if (ok && hole != line_at.end()) {
      const auto q = static_cast<std::size_t>(hole - line_at.begin());
      const double ang = csv.conv[0] == Conv::kDegrees ? a[q % na] / kRadPerDeg : a[q % na];
      ld_->fail(csv.shown + what + std::to_string(na) + " angles × " + std::to_string(nz) +
                " axial positions need " + std::to_string(na * nz) + " points, " +
                std::to_string(csv.rows.size()) + " given; missing e.g. " + csv.names[0] + " = " +
                shortest(ang) + ", " + csv.names[1] + " = " + shortest(z[q / na]) +
                " (accepted: every combination of the angles and axial positions once, any "
                "order)");
      ok = false;
    }
    return ok;
  }

  Loader* ld_;
  const toml::table* t_;
  std::string tpath_;
  std::string spath_;
  std::string context_;
  std::vector<std::string> known_;
};

std::optional<Csv> Loader::read_csv(const toml::node& file_node, const std::string& tkey,
                                    const std::vector<Column>& cols) {
  std::string header;
  std::string si_header;
  bool any_alt = false;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    header += (c == 0 ? "" : ",") + cols[c].name;
    si_header += (c == 0 ? "" : ",") + (cols[c].alt.empty() ? cols[c].name : cols[c].alt);
    any_alt = any_alt || !cols[c].alt.empty();
  }
  const std::string header_text = header + (any_alt ? " (or in SI: " + si_header + ")" : "");
  const std::string accepted = "a CSV file: the header " + header_text + ", then " +
                               std::to_string(cols.size()) +
                               " comma-separated numbers a line; # comments";
  const auto* name = file_node.as_string();
  if (name == nullptr) {
    fail(where(file_node) + ": " + tkey + ".file = " + value_text(file_node) +
         " has the wrong type: " + type_name(file_node) +
         " (expected: a file name; accepted: " + accepted + ")");
    return std::nullopt;
  }
  fs::path p(name->get());
  if (p.is_relative()) p = dir_ / p;
  Csv csv;
  csv.shown = p.lexically_normal().string();
  std::error_code ec;
  std::ifstream in;
  if (fs::is_regular_file(p, ec)) in.open(p);
  if (!in.is_open()) {
    fail(where(file_node) + ": " + tkey + ".file = " + value_text(file_node) + ": cannot read " +
         csv.shown + " (accepted: " + accepted + "; relative paths are relative to " + path_ + ")");
    return std::nullopt;
  }
  std::string line;
  int n = 0;
  bool have_header = false;
  std::size_t bad = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    const std::string t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const auto cells = split_csv(t);
    const std::string at = csv.shown + ":" + std::to_string(n) + ": " + tkey + ".file: ";
    if (!have_header) {
      have_header = true;
      bool ok = cells.size() == cols.size();
      for (std::size_t c = 0; ok && c < cols.size(); ++c) {
        if (cells[c] == cols[c].name) {
          csv.names.push_back(cols[c].name);
          csv.conv.push_back(cols[c].conv);
        } else if (!cols[c].alt.empty() && cells[c] == cols[c].alt) {
          csv.names.push_back(cols[c].alt);
          csv.conv.push_back(Conv::kNone);
        } else {
          ok = false;
        }
      }
      if (!ok) {
        fail(at + "header '" + t + "' is out of range (accepted: " + header_text +
             " as the first line that is not a comment)");
        return std::nullopt;
      }
      continue;
    }
    Csv::Row row{n, {}, {}};
    bool ok = cells.size() == cols.size();
    for (std::size_t c = 0; ok && c < cols.size(); ++c) {
      const auto v = parse_double(cells[c]);
      ok = v.has_value();
      if (ok) {
        row.v.push_back(to_si(csv.conv[c], *v));
        row.text.push_back(cells[c]);
      }
    }
    if (!ok) {
      if (++bad <= kMaxCsvProblems) {
        fail(at + "line '" + t + "' is out of range (accepted: " + std::to_string(cols.size()) +
             " comma-separated numbers " + header + ")");
      }
      continue;
    }
    csv.rows.push_back(std::move(row));
  }
  if (bad > kMaxCsvProblems) {
    fail(csv.shown + ": " + tkey + ".file: " + std::to_string(bad - kMaxCsvProblems) +
         " more bad lines not listed");
  }
  if (!have_header) {
    fail(csv.shown + ": " + tkey + ".file: no header (accepted: " + accepted + ")");
    return std::nullopt;
  }
  return csv;
}

std::string Loader::describe(const models::ConfigIssue& is) const {
  const auto at = [](const Origin& o) {
    return o.file + (o.line > 0 ? ":" + std::to_string(o.line) : std::string()) + ": ";
  };
  const std::string tail = " is out of range (accepted: " + is.accepted + ")";
  if (const auto it = origins_.find(is.key); it != origins_.end()) {
    const Origin& o = it->second;
    std::string value = o.text.empty() ? is.value : o.text;
    if (!o.text.empty() && o.conv != Conv::kNone) {
      value += " (= " + is.value + " " + si_unit(o.conv) + ")";
    }
    return at(o) + o.toml_key + " = " + value + tail;
  }
  // Not set in the file (a default or an absent table): point at the nearest enclosing
  // table that the file does write, if any.
  for (std::string p = parent_of(is.key); !p.empty(); p = parent_of(p)) {
    if (const auto it = origins_.find(p); it != origins_.end() && it->second.file == path_) {
      return at(it->second) + to_toml_key(is.key) + " = " + is.value + " (not set in the file)" +
             tail;
    }
  }
  return path_ + ": " + to_toml_key(is.key) + " = " + is.value + " (not set in the file)" + tail;
}

// ---------------------------------------------------------------------------------------
// The schema, table by table (README.md says the same key by key).

void read_wear(Section& s, models::WearMaterial& w) {
  s.number("wear_coefficient", w.wear_coefficient);
  s.number("hardness_Pa", w.hardness_Pa);
  s.finish();
}

void read_geometry(Section& s, models::EngineGeometry& g) {
  s.number("bore_m", g.bore_m, true);
  s.number("stroke_m", g.stroke_m, true);
  s.number("conrod_m", g.conrod_m, true);
  s.number("pin_offset_m", g.pin_offset_m);
  s.number("compression_ratio", g.compression_ratio, true);
  s.number("top_ring_tdc_z_m", g.top_ring_tdc_z_m, true);
  s.finish();
}

void read_ring(Section& s, models::RingConfig& r) {
  s.number("axial_width_m", r.axial_width_m, true);
  s.number("radial_thickness_m", r.radial_thickness_m, true);
  s.number("crown_height_m", r.crown_height_m);
  s.number("crown_offset_m", r.crown_offset_m);
  s.numbers("profile_drop_m", r.profile_drop_m);
  s.number("free_gap_m", r.free_gap_m);
  s.number("tangential_tension_N", r.tangential_tension_N);
  s.number("elastic_pressure_Pa", r.elastic_pressure_Pa);
  s.number("youngs_modulus_Pa", r.youngs_modulus_Pa);
  s.number("poisson_ratio", r.poisson_ratio);
  s.choice("topology", r.topology, kTopologies);
  if (auto w = s.section("wear")) read_wear(*w, r.wear);
  s.finish();
}

void read_bore(Section& s, models::BoreConfig& b) {
  s.number("youngs_modulus_Pa", b.youngs_modulus_Pa);
  s.number("poisson_ratio", b.poisson_ratio);
  s.number("sigma_m", b.sigma_m);
  s.number("sigma_beta_eta", b.sigma_beta_eta);
  s.number("sigma_over_beta", b.sigma_over_beta);
  s.number("boundary_friction", b.boundary_friction);
  if (auto w = s.section("wear")) read_wear(*w, b.wear);
  for (auto& d : s.sections("distortion")) {
    models::DistortionOrder o;
    d.integer("order", o.order, true);
    d.number("amplitude_m", o.amplitude_m, true);
    d.number("phase_rad", o.phase_rad);
    d.table1d("axial_scale", o.axial_scale);
    d.table1d("axial_phase_rad", o.axial_phase_rad);
    d.finish();
    b.distortion.push_back(std::move(o));
  }
  s.map("distortion_map_m", b.distortion_map_m);
  s.table1d("temperature_axial_K", b.temperature_axial_K);
  for (auto& h : s.sections("hot_spots")) {
    models::HotSpot spot;
    h.number("angle_rad", spot.angle_rad, true);
    h.number("axial_m", spot.axial_m, true);
    h.number("amplitude_K", spot.amplitude_K, true);
    h.number("width_angle_rad", spot.width_angle_rad);
    h.number("width_axial_m", spot.width_axial_m);
    h.finish();
    b.hot_spots.push_back(spot);
  }
  s.map("temperature_map_K", b.temperature_map_K);
  s.number("gas_htc_W_per_m2K", b.gas_htc_W_per_m2K);
  s.number("gas_density_kg_per_m3", b.gas_density_kg_per_m3);
  s.number("gas_cp_J_per_kgK", b.gas_cp_J_per_kgK);
  s.number("gas_lewis_number", b.gas_lewis_number);
  s.finish();
}

void read_oil(Section& s, models::OilConfig& o) {
  if (auto l = s.section("lubricant")) {
    auto& lub = o.lubricant;
    l->choice("law", lub.law, kLaws);
    l->number("vogel_a_cSt", lub.vogel_a_cSt);
    l->number("vogel_b_degC", lub.vogel_b_degC);
    l->number("vogel_c_degC", lub.vogel_c_degC);
    l->number("walther_A", lub.walther_A);
    l->number("walther_B", lub.walther_B);
    l->number("density_kg_per_m3", lub.density_kg_per_m3);
    l->number("valid_min_K", lub.valid_min_K);
    l->number("valid_max_K", lub.valid_max_K);
    l->finish();
  }
  s.choice("species", o.species, kSpecies);
  s.number("temperature_K", o.temperature_K);
  s.finish();
}

void read_operating(Section& s, models::OperatingPoint& op) {
  s.number("speed_rpm", op.speed_rpm, true);
  s.number("intake_pressure_Pa", op.intake_pressure_Pa, true);
  s.choice("pressure_model", op.pressure_model, kPressureModels);
  s.number("polytropic_index", op.polytropic_index);
  s.table1d("cylinder_pressure_Pa", op.cylinder_pressure_Pa);
  s.number("ambient_pressure_Pa", op.ambient_pressure_Pa);
  s.number("back_pressure_factor", op.back_pressure_factor);
  s.table1d("back_pressure_Pa", op.back_pressure_Pa);
  s.number("below_ring_factor", op.below_ring_factor);
  s.table1d("piston_tilt_rad", op.piston_tilt_rad);
  s.table1d("piston_lateral_m", op.piston_lateral_m);
  s.choice("supply", op.supply, kSupplies);
  s.number("supply_constant_m", op.supply_constant_m);
  s.map("supply_map_m", op.supply_map_m);
  s.finish();
}

void read_numerics(Section& s, models::Numerics& n) {
  s.number("crank_step_deg", n.crank_step_deg);
  s.integer("nodes_around", n.nodes_around);
  s.integer("nodes_across", n.nodes_across);
  s.integer("bore_axial_nodes", n.bore_axial_nodes);
  s.number("tolerance", n.tolerance);
  s.number("coupling_tolerance", n.coupling_tolerance);
  s.integer("max_cycles", n.max_cycles);
  s.number("repeat_tolerance", n.repeat_tolerance);
  s.text("boundary", n.boundary);
  s.finish();
}

// Present table: a sapphire cylinder, unless it says enabled = false (the values kept, e.g.
// for the optical engine run with its cast-iron replacement bore, §6.3). Absent: none.
void read_sapphire(Section& s, models::SapphireConfig& sp) {
  sp.enabled = true;
  s.flag("enabled", sp.enabled);
  s.number("wall_thickness_m", sp.wall_thickness_m);
  s.number("length_m", sp.length_m);
  s.number("top_end_z_m", sp.top_end_z_m);
  s.number("outer_htc_W_per_m2K", sp.outer_htc_W_per_m2K);
  s.number("outer_ambient_K", sp.outer_ambient_K);
  s.number("top_end_htc_W_per_m2K", sp.top_end_htc_W_per_m2K);
  s.number("top_end_temperature_K", sp.top_end_temperature_K);
  s.number("bottom_end_htc_W_per_m2K", sp.bottom_end_htc_W_per_m2K);
  s.number("bottom_end_temperature_K", sp.bottom_end_temperature_K);
  s.choice("gas_correlation", sp.gas_correlation, kGasCorrelations);
  s.number("intake_temperature_K", sp.intake_temperature_K);
  s.number("friction_to_bore_fraction", sp.friction_to_bore_fraction);
  s.integer("mesh_n_theta", sp.mesh_n_theta);
  s.integer("mesh_n_z", sp.mesh_n_z);
  s.integer("mesh_n_r", sp.mesh_n_r);
  s.number("thermal_time_step_s", sp.thermal_time_step_s);
  s.number("surface_temperature_limit_K", sp.surface_temperature_limit_K);
  s.number("through_wall_delta_limit_K", sp.through_wall_delta_limit_K);
  s.number("heating_rate_limit_K_per_s", sp.heating_rate_limit_K_per_s);
  s.table1d("tensile_strength_Pa", sp.tensile_strength_Pa);
  s.number("safety_factor", sp.safety_factor);
  s.integer("ir_zones_around", sp.ir_zones_around);
  s.integer("ir_zones_axial", sp.ir_zones_axial);
  s.number("ir_noise_K", sp.ir_noise_K);
  s.finish();
}

// The real-time sections (README.md "[loop]", "[guard]", "[inputs]").
void read_loop(Section& s, models::LoopConfig& l) {
  s.number("step_period_s", l.step_period_s);
  s.choice("overrun_policy", l.overrun_policy, kOverrunPolicies);
  s.integer("overrun_escalate_count", l.overrun_escalate_count);
  s.integer("overrun_window_steps", l.overrun_window_steps);
  s.choice("overrun_level", l.overrun_level, kGuardLevels);
  s.number("histogram_bin_s", l.histogram_bin_s);
  s.integer("histogram_bins", l.histogram_bins);
  s.number("telemetry_period_s", l.telemetry_period_s);
  s.number("status_period_s", l.status_period_s);
  s.number("health_period_s", l.health_period_s);
  s.integer("rt_priority", l.rt_priority);
  s.integer("cpu", l.cpu);
  s.flag("lock_memory", l.lock_memory);
  s.integer("cpu_dma_latency_us", l.cpu_dma_latency_us);
  s.finish();
}

void read_guard_limit(Section& s, models::GuardLimit& l) {
  s.flag("enabled", l.enabled);
  s.number("threshold", l.threshold);
  s.number("on_delay_s", l.on_delay_s);
  s.number("deadband", l.deadband);
  s.finish();
}

void read_guard_quantity(Section& s, models::GuardQuantityConfig& q) {
  if (auto l = s.section("warn")) read_guard_limit(*l, q.warn);
  if (auto l = s.section("alarm")) read_guard_limit(*l, q.alarm);
  if (auto l = s.section("shutdown")) read_guard_limit(*l, q.shutdown);
  s.choice("invalid_level", q.invalid_level, kGuardLevels);
  s.finish();
}

void read_guard(Section& s, models::GuardConfig& g) {
  s.choice("invalid_input_level", g.invalid_input_level, kGuardLevels);
  const std::array<std::pair<const char*, models::GuardQuantityConfig*>, 7> qs{{
      {"film_ratio", &g.film_ratio},
      {"asperity_share", &g.asperity_share},
      {"wear_rate", &g.wear_rate},
      {"surface_temperature", &g.surface_temperature},
      {"through_wall_delta", &g.through_wall_delta},
      {"stress_ratio", &g.stress_ratio},
      {"heating_rate", &g.heating_rate},
  }};
  for (const auto& [name, q] : qs) {
    if (auto t = s.section(name)) read_guard_quantity(*t, *q);
  }
  s.finish();
}

void read_input_channel(Section& s, models::InputChannelConfig& c, bool rate) {
  s.choice("mode", c.mode, kInputModes);
  s.number("min", c.min);
  s.number("max", c.max);
  if (rate) s.number("max_rate_per_s", c.max_rate_per_s);
  s.number("stale_after_s", c.stale_after_s);
  s.finish();
}

void read_inputs(Section& s, models::InputsConfig& in) {
  if (auto t = s.section("crank_angle")) {
    auto& c = in.crank_angle;
    t->number("stale_after_s", c.stale_after_s);
    t->number("jump_tolerance_deg", c.jump_tolerance_deg);
    t->number("slip_tolerance", c.slip_tolerance);
    t->number("slip_time_constant_s", c.slip_time_constant_s);
    t->integer("reacquire_samples", c.reacquire_samples);
    t->finish();
  }
  if (auto t = s.section("speed")) read_input_channel(*t, in.speed, true);
  // A pressure trace changes by MPa within a few crank degrees: no rate check.
  if (auto t = s.section("cylinder_pressure")) read_input_channel(*t, in.cylinder_pressure, false);
  if (auto t = s.section("oil_temperature")) read_input_channel(*t, in.oil_temperature, true);
  if (auto t = s.section("coolant_temperature")) {
    read_input_channel(*t, in.coolant_temperature, true);
  }
  if (auto t = s.section("ir_zones")) read_input_channel(*t, in.ir_zones, true);
  if (auto t = s.section("supplied_film")) read_input_channel(*t, in.supplied_film, true);
  s.finish();
}

EngineConfig Loader::run() {
  std::error_code ec;
  if (!from_text_ && !fs::is_regular_file(path_, ec)) {
    throw ConfigError({path_ + ": cannot read the engine configuration (" +
                       (fs::exists(path_, ec) ? "not a regular file" : "no such file") + ")"});
  }
  toml::table doc;
  try {
    doc = from_text_ ? toml::parse(text_, path_) : toml::parse_file(path_);
  } catch (const toml::parse_error& e) {
    throw ConfigError({path_ + ":" + std::to_string(e.source().begin.line) + ":" +
                       std::to_string(e.source().begin.column) + ": TOML syntax error: " +
                       std::string(e.description()) + " (accepted: TOML v1.0, https://toml.io)"});
  }

  EngineConfig c;
  Section top(*this, doc, "", "");
  if (const toml::node* v = top.raw("schema_version")) {
    const auto* i = v->as_integer();
    if (i == nullptr || i->get() != kSchemaVersion) {
      fail(where(*v) + ": schema_version = " + value_text(*v) + " is out of range (accepted: " +
           std::to_string(kSchemaVersion) + ", the schema this ringguard reads)");
    }
  } else {
    fail(path_ + ": schema_version is missing (accepted: schema_version = " +
         std::to_string(kSchemaVersion) + ", as the first line)");
  }
  top.text("name", c.name);
  if (auto s = top.section("geometry",
                           "bore_m, stroke_m, conrod_m, compression_ratio, "
                           "top_ring_tdc_z_m")) {
    read_geometry(*s, c.geometry);
  }
  if (auto s = top.section("ring",
                           "axial_width_m, radial_thickness_m and free_gap_m or "
                           "tangential_tension_N")) {
    read_ring(*s, c.ring);
  }
  if (auto s = top.section("bore", "temperature_axial or temperature_map")) {
    read_bore(*s, c.bore);
  }
  if (auto s = top.section("oil")) read_oil(*s, c.oil);
  if (auto s = top.section("operating", "speed_rpm, intake_pressure_Pa")) {
    read_operating(*s, c.operating);
  }
  if (auto s = top.section("numerics")) read_numerics(*s, c.numerics);
  if (auto s = top.section("sapphire")) read_sapphire(*s, c.sapphire);
  if (auto s = top.section("loop")) read_loop(*s, c.loop);
  if (auto s = top.section("guard")) read_guard(*s, c.guard);
  if (auto s = top.section("inputs")) read_inputs(*s, c.inputs);
  top.finish();

  // Every problem, reading problems first. A wrong type or a missing required value is
  // stored as NaN (INT_MIN for whole numbers), which validate() refuses: its issue completes the
  // reading problem with the accepted range instead of being listed twice. Issues under a table the
  // reader could not use (spoiled) and ranges computed from a refused value are consequences.
  const auto issues = models::validate(c);
  std::vector<bool> used(issues.size(), false);
  std::vector<std::string> out;
  for (const auto& p : problems_) {
    if (p.struct_key.empty()) {
      out.push_back(p.text);
      continue;
    }
    std::string accepted;
    for (std::size_t i = 0; i < issues.size(); ++i) {
      if (!under(issues[i].key, p.struct_key)) continue;
      if (accepted.empty()) accepted = issues[i].accepted;
      used[i] = true;
    }
    out.push_back(p.text + " (expected: " + p.expected +
                  (accepted.empty() ? std::string() : "; accepted: " + accepted) + ")");
  }
  for (std::size_t i = 0; i < issues.size(); ++i) {
    if (used[i] || spoiled(issues[i].key) || mentions_nan(issues[i].accepted)) continue;
    out.push_back(describe(issues[i]));
  }
  if (!out.empty()) throw ConfigError(std::move(out));
  return c;
}

// ---------------------------------------------------------------------------------------
// Canonical text.

class Canon {
 public:
  void num(const std::string& key, double v) { line(key, g17(v)); }
  void integer(const std::string& key, int v) { line(key, std::to_string(v)); }
  void str(const std::string& key, const std::string& v) { line(key, quoted(v)); }
  void word(const std::string& key, const std::string& v) { line(key, v); }
  void list(const std::string& key, const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i == 0 ? "" : ", ") + g17(v[i]);
    line(key, s + "]");
  }
  void table(const std::string& key, const Table1D& t) {
    list(key + ".x", t.x);
    list(key + ".y", t.y);
  }
  void map(const std::string& key, const models::BoreMap& m) {
    list(key + ".angle_rad", m.angle_rad);
    list(key + ".z_m", m.z_m);
    list(key + ".value", m.value);
  }
  void wear(const std::string& key, const models::WearMaterial& w) {
    num(key + ".wear_coefficient", w.wear_coefficient);
    num(key + ".hardness_Pa", w.hardness_Pa);
  }
  std::string take() { return std::move(s_); }

 private:
  void line(const std::string& key, const std::string& value) { s_ += key + " = " + value + "\n"; }

  static std::string g17(double v) {
    if (std::isnan(v)) return "nan";
    if (v == 0.0) return "0";  // −0 and +0 are the same configuration
    std::array<char, 40> buf{};
    std::snprintf(buf.data(), buf.size(), "%.17g", v);
    return buf.data();
  }

  static std::string quoted(const std::string& v) {
    std::string s = "\"";
    for (const char ch : v) {
      const auto u = static_cast<unsigned char>(ch);
      if (ch == '"' || ch == '\\') {
        s += '\\';
        s += ch;
      } else if (u < 0x20 || u == 0x7f) {
        std::array<char, 8> esc{};
        std::snprintf(esc.data(), esc.size(), "\\x%02x", u);
        s += esc.data();
      } else {
        s += ch;
      }
    }
    return s + "\"";
  }

  std::string s_;
};

}  // namespace

namespace {
std::string join_lines(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i == 0 ? "" : "\n") + v[i];
  return s;
}
}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems)
    : std::runtime_error(join_lines(problems)), problems_(std::move(problems)) {}

EngineConfig load_engine_config(const std::string& path) { return Loader(path).run(); }

EngineConfig load_engine_config_text(const std::string& text, const std::string& name) {
  return Loader(name, text).run();
}

std::string canonical_text(const models::EngineConfig& c) {
  Canon w;
  w.word("ringguard-engine-config", "canonical 1");
  w.str("name", c.name);
  const auto& g = c.geometry;
  w.num("geometry.bore_m", g.bore_m);
  w.num("geometry.stroke_m", g.stroke_m);
  w.num("geometry.conrod_m", g.conrod_m);
  w.num("geometry.pin_offset_m", g.pin_offset_m);
  w.num("geometry.compression_ratio", g.compression_ratio);
  w.num("geometry.top_ring_tdc_z_m", g.top_ring_tdc_z_m);
  const auto& r = c.ring;
  w.num("ring.axial_width_m", r.axial_width_m);
  w.num("ring.radial_thickness_m", r.radial_thickness_m);
  w.num("ring.crown_height_m", r.crown_height_m);
  w.num("ring.crown_offset_m", r.crown_offset_m);
  w.list("ring.profile_drop_m", r.profile_drop_m);
  w.num("ring.free_gap_m", r.free_gap_m);
  w.num("ring.tangential_tension_N", r.tangential_tension_N);
  w.num("ring.elastic_pressure_Pa", r.elastic_pressure_Pa);
  w.num("ring.youngs_modulus_Pa", r.youngs_modulus_Pa);
  w.num("ring.poisson_ratio", r.poisson_ratio);
  w.word("ring.topology", name_of(r.topology, kTopologies));
  w.wear("ring.wear", r.wear);
  const auto& b = c.bore;
  w.num("bore.youngs_modulus_Pa", b.youngs_modulus_Pa);
  w.num("bore.poisson_ratio", b.poisson_ratio);
  w.num("bore.sigma_m", b.sigma_m);
  w.num("bore.sigma_beta_eta", b.sigma_beta_eta);
  w.num("bore.sigma_over_beta", b.sigma_over_beta);
  w.num("bore.boundary_friction", b.boundary_friction);
  w.wear("bore.wear", b.wear);
  w.integer("bore.distortion.size", static_cast<int>(b.distortion.size()));
  for (std::size_t i = 0; i < b.distortion.size(); ++i) {
    const auto& d = b.distortion[i];
    const std::string k = idx("bore.distortion", i);
    w.integer(k + ".order", d.order);
    w.num(k + ".amplitude_m", d.amplitude_m);
    w.num(k + ".phase_rad", d.phase_rad);
    w.table(k + ".axial_scale", d.axial_scale);
    w.table(k + ".axial_phase_rad", d.axial_phase_rad);
  }
  w.map("bore.distortion_map_m", b.distortion_map_m);
  w.table("bore.temperature_axial_K", b.temperature_axial_K);
  w.integer("bore.hot_spots.size", static_cast<int>(b.hot_spots.size()));
  for (std::size_t i = 0; i < b.hot_spots.size(); ++i) {
    const auto& h = b.hot_spots[i];
    const std::string k = idx("bore.hot_spots", i);
    w.num(k + ".angle_rad", h.angle_rad);
    w.num(k + ".axial_m", h.axial_m);
    w.num(k + ".amplitude_K", h.amplitude_K);
    w.num(k + ".width_angle_rad", h.width_angle_rad);
    w.num(k + ".width_axial_m", h.width_axial_m);
  }
  w.map("bore.temperature_map_K", b.temperature_map_K);
  w.num("bore.gas_htc_W_per_m2K", b.gas_htc_W_per_m2K);
  w.num("bore.gas_density_kg_per_m3", b.gas_density_kg_per_m3);
  w.num("bore.gas_cp_J_per_kgK", b.gas_cp_J_per_kgK);
  w.num("bore.gas_lewis_number", b.gas_lewis_number);
  const auto& l = c.oil.lubricant;
  w.word("oil.lubricant.law", name_of(l.law, kLaws));
  w.num("oil.lubricant.vogel_a_cSt", l.vogel_a_cSt);
  w.num("oil.lubricant.vogel_b_degC", l.vogel_b_degC);
  w.num("oil.lubricant.vogel_c_degC", l.vogel_c_degC);
  w.num("oil.lubricant.walther_A", l.walther_A);
  w.num("oil.lubricant.walther_B", l.walther_B);
  w.num("oil.lubricant.density_kg_per_m3", l.density_kg_per_m3);
  w.num("oil.lubricant.valid_min_K", l.valid_min_K);
  w.num("oil.lubricant.valid_max_K", l.valid_max_K);
  w.word("oil.species", name_of(c.oil.species, kSpecies));
  w.num("oil.temperature_K", c.oil.temperature_K);
  const auto& op = c.operating;
  w.num("operating.speed_rpm", op.speed_rpm);
  w.num("operating.intake_pressure_Pa", op.intake_pressure_Pa);
  w.word("operating.pressure_model", name_of(op.pressure_model, kPressureModels));
  w.num("operating.polytropic_index", op.polytropic_index);
  w.table("operating.cylinder_pressure_Pa", op.cylinder_pressure_Pa);
  w.num("operating.ambient_pressure_Pa", op.ambient_pressure_Pa);
  w.num("operating.back_pressure_factor", op.back_pressure_factor);
  w.table("operating.back_pressure_Pa", op.back_pressure_Pa);
  w.num("operating.below_ring_factor", op.below_ring_factor);
  w.table("operating.piston_tilt_rad", op.piston_tilt_rad);
  w.table("operating.piston_lateral_m", op.piston_lateral_m);
  w.word("operating.supply", name_of(op.supply, kSupplies));
  w.num("operating.supply_constant_m", op.supply_constant_m);
  w.map("operating.supply_map_m", op.supply_map_m);
  const auto& n = c.numerics;
  w.num("numerics.crank_step_deg", n.crank_step_deg);
  w.integer("numerics.nodes_around", n.nodes_around);
  w.integer("numerics.nodes_across", n.nodes_across);
  w.integer("numerics.bore_axial_nodes", n.bore_axial_nodes);
  w.num("numerics.tolerance", n.tolerance);
  w.num("numerics.coupling_tolerance", n.coupling_tolerance);
  w.integer("numerics.max_cycles", n.max_cycles);
  w.num("numerics.repeat_tolerance", n.repeat_tolerance);
  w.str("numerics.boundary", n.boundary);
  const auto& sp = c.sapphire;
  w.word("sapphire.enabled", sp.enabled ? "true" : "false");
  w.num("sapphire.wall_thickness_m", sp.wall_thickness_m);
  w.num("sapphire.length_m", sp.length_m);
  w.num("sapphire.top_end_z_m", sp.top_end_z_m);
  w.num("sapphire.outer_htc_W_per_m2K", sp.outer_htc_W_per_m2K);
  w.num("sapphire.outer_ambient_K", sp.outer_ambient_K);
  w.num("sapphire.top_end_htc_W_per_m2K", sp.top_end_htc_W_per_m2K);
  w.num("sapphire.top_end_temperature_K", sp.top_end_temperature_K);
  w.num("sapphire.bottom_end_htc_W_per_m2K", sp.bottom_end_htc_W_per_m2K);
  w.num("sapphire.bottom_end_temperature_K", sp.bottom_end_temperature_K);
  w.word("sapphire.gas_correlation", name_of(sp.gas_correlation, kGasCorrelations));
  w.num("sapphire.intake_temperature_K", sp.intake_temperature_K);
  w.num("sapphire.friction_to_bore_fraction", sp.friction_to_bore_fraction);
  w.integer("sapphire.mesh_n_theta", sp.mesh_n_theta);
  w.integer("sapphire.mesh_n_z", sp.mesh_n_z);
  w.integer("sapphire.mesh_n_r", sp.mesh_n_r);
  w.num("sapphire.thermal_time_step_s", sp.thermal_time_step_s);
  w.num("sapphire.surface_temperature_limit_K", sp.surface_temperature_limit_K);
  w.num("sapphire.through_wall_delta_limit_K", sp.through_wall_delta_limit_K);
  w.num("sapphire.heating_rate_limit_K_per_s", sp.heating_rate_limit_K_per_s);
  w.table("sapphire.tensile_strength_Pa", sp.tensile_strength_Pa);
  w.num("sapphire.safety_factor", sp.safety_factor);
  w.integer("sapphire.ir_zones_around", sp.ir_zones_around);
  w.integer("sapphire.ir_zones_axial", sp.ir_zones_axial);
  w.num("sapphire.ir_noise_K", sp.ir_noise_K);
  return w.take();
}

std::string fnv1a64_hex(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : bytes) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ULL;
  }
  std::array<char, 17> buf{};
  std::snprintf(buf.data(), buf.size(), "%016llx", static_cast<unsigned long long>(h));
  return buf.data();
}

std::string config_hash(const models::EngineConfig& c) { return fnv1a64_hex(canonical_text(c)); }

}  // namespace ringguard::config
