// Table1D interpolation and the range / cross-field checks of an EngineConfig
// (engine_config.hpp states every rule next to its field). validate() is the single
// statement of what is accepted: the TOML loader (tools/config/engine_config_toml.cpp) maps
// its issues back to file, line and TOML key instead of repeating the ranges.
//
// Message values are written by num() below, not by <cstdio> or <charconv>: models/ may not
// include them (tests/unit/test_include_boundary.cpp), and std::to_string(double) prints
// with %f, which turns 1.2e-6 into "0.000001".
#include "ringguard/models/engine_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "ringguard/models/kinematics.hpp"
#include "ringguard/models/ring_face.hpp"

namespace ringguard::models {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kZeroCelsius_K = 273.15;
constexpr double kCycle_deg = 720.0;        // one four-stroke cycle
constexpr double kWholeStepsTol = 1e-9;     // |720/step − round(720/step)| allowed
constexpr double kMaxBoreZ_m = 1.0;         // no cylinder bore is longer: a sanity bound on z
constexpr double kMaxPressure_Pa = 1e8;     // 1000 bar absolute, far above any engine
constexpr double kMaxTilt_rad = 0.1;        // as FaceProfile (ring_face.cpp)
constexpr double kMaxProfileDrop_m = 1e-4;  // as the barrel crown height
constexpr double kMaxLateral_m = 1e-3;      // piston-to-bore clearances are tens of µm
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Δφ wrapped into [−π, π).
double wrap_pi(double d) { return d - kTwoPi * std::floor((d + std::numbers::pi) / kTwoPi); }

// Linear bracket of q in the strictly increasing g[0 … n−1], clamped: q lies between
// g[i0] and g[i1] at fraction t (i0 = i1, t = 0 at and beyond the ends).
struct Bracket {
  std::size_t i0{0};
  std::size_t i1{0};
  double t{0.0};
};

Bracket bracket_clamped(const std::vector<double>& g, std::size_t n, double q) {
  if (q <= g[0]) return {0, 0, 0.0};
  if (q >= g[n - 1]) return {n - 1, n - 1, 0.0};
  // First point above q: in [1, n−1] because g[0] < q < g[n−1].
  const auto end = g.begin() + static_cast<std::ptrdiff_t>(n);
  const auto i = static_cast<std::size_t>(std::upper_bound(g.begin(), end, q) - g.begin());
  return {i - 1, i, (q - g[i - 1]) / (g[i] - g[i - 1])};
}

// Up to 10 significant digits, without trailing zeros; fixed notation for 1e-4 ≤ |v| < 1e6,
// otherwise d.ddde±x (like %.10g, exponent without padding).
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0.0 ? "inf" : "-inf";
  if (v == 0.0) return "0";
  constexpr int kDigits = 10;
  constexpr long long kLow = 1'000'000'000LL;  // 10^(kDigits−1)
  const double a = std::abs(v);
  int e = static_cast<int>(std::floor(std::log10(a)));
  // round(a·10^(kDigits−1−e)); the power is split in two so that neither factor overflows
  // for the extreme exponents of a double (subnormals included).
  const auto digits = [a](int exp10) {
    const int k = kDigits - 1 - exp10;
    return std::llround(std::pow(10.0, k / 2) * a * std::pow(10.0, k - k / 2));
  };
  long long d = digits(e);
  if (d >= 10 * kLow) {
    d = digits(++e);
  } else if (d < kLow) {
    d = digits(--e);
  }
  std::string s = std::to_string(d);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  std::string out = v < 0.0 ? "-" : "";
  if (e >= -4 && e < 6) {
    if (e >= 0) {
      const auto int_len = static_cast<std::size_t>(e) + 1;
      if (s.size() <= int_len) {
        out += s + std::string(int_len - s.size(), '0');
      } else {
        out += s.substr(0, int_len) + "." + s.substr(int_len);
      }
    } else {
      out += "0." + std::string(static_cast<std::size_t>(-e - 1), '0') + s;
    }
  } else {
    out += s.substr(0, 1);
    if (s.size() > 1) out += "." + s.substr(1);
    out += "e" + std::to_string(e);
  }
  return out;
}

std::string with_unit(const std::string& text, const char* unit) {
  return unit[0] == '\0' ? text : text + " " + unit;
}

std::string idx(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

enum class Ends : std::uint8_t { kClosed, kLoOpen, kHiOpen, kOpen };

// The CLI's style (tools/ringguard/options.cpp): "> lo … hi" for an open low end,
// "lo … hi (excluded)" for an open high end.
std::string range_text(double lo, double hi, Ends ends, const char* unit) {
  const bool lo_open = ends == Ends::kLoOpen || ends == Ends::kOpen;
  const bool hi_open = ends == Ends::kHiOpen || ends == Ends::kOpen;
  return with_unit(
      std::string(lo_open ? "> " : "") + num(lo) + " … " + num(hi) + (hi_open ? " (excluded)" : ""),
      unit);
}

class Checker {
 public:
  explicit Checker(std::vector<ConfigIssue>& out) : out_(out) {}

  void add(std::string key, std::string value, std::string accepted) {
    out_.push_back({std::move(key), std::move(value), std::move(accepted)});
  }

  /// v finite and within [lo, hi], ends open as told.
  void range(const std::string& key, double v, double lo, double hi, const char* unit,
             Ends ends = Ends::kClosed) {
    const bool lo_open = ends == Ends::kLoOpen || ends == Ends::kOpen;
    const bool hi_open = ends == Ends::kHiOpen || ends == Ends::kOpen;
    const bool above_lo = lo_open ? v > lo : v >= lo;
    const bool below_hi = hi_open ? v < hi : v <= hi;
    if (!(std::isfinite(v) && above_lo && below_hi)) {
      add(key, num(v), range_text(lo, hi, ends, unit));
    }
  }

  void range(const std::string& key, int v, int lo, int hi) {
    if (v < lo || v > hi) {
      add(key, std::to_string(v),
          std::to_string(lo) + " … " + std::to_string(hi) + " (a whole number)");
    }
  }

  /// v finite and > 0, no upper bound.
  void positive(const std::string& key, double v, const char* unit) {
    if (!(std::isfinite(v) && v > 0.0)) add(key, num(v), with_unit("> 0 (finite)", unit));
  }

  /// v finite and ≥ 0, no upper bound.
  void non_negative(const std::string& key, double v, const char* unit) {
    if (!(std::isfinite(v) && v >= 0.0)) add(key, num(v), with_unit("≥ 0 (finite)", unit));
  }

  void finite(const std::string& key, double v, const char* unit) {
    if (!std::isfinite(v)) add(key, num(v), with_unit("any finite number", unit));
  }

  [[nodiscard]] std::size_t count() const noexcept { return out_.size(); }

 private:
  std::vector<ConfigIssue>& out_;
};

// Every grid point finite and greater than the one before. Returns true when sound.
bool check_increasing(Checker& ck, const std::string& key, const std::vector<double>& x,
                      const char* unit) {
  bool ok = true;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      ck.add(idx(key, i), num(x[i]), with_unit("finite, strictly increasing", unit));
      ok = false;
    } else if (i > 0 && std::isfinite(x[i - 1]) && !(x[i] > x[i - 1])) {
      ck.add(idx(key, i), num(x[i]),
             "strictly increasing: > " + with_unit(num(x[i - 1]), unit) + " (the point before)");
      ok = false;
    }
  }
  return ok;
}

// Shape of a table: every x finite and greater than the one before, as many y as x.
// Returns true when the shape is sound, so that coverage checks mean something.
bool check_shape(Checker& ck, const std::string& key, const Table1D& t, const char* x_unit) {
  bool ok = check_increasing(ck, key + ".x", t.x, x_unit);
  if (t.y.size() != t.x.size()) {
    ck.add(key + ".y", std::to_string(t.y.size()) + " values",
           "as many values as the table has x points (" + std::to_string(t.x.size()) + ")");
    ok = false;
  }
  return ok;
}

// An optional table against crank angle: shape, values in [lo, hi] (ends as told), and, when
// given, coverage of the whole cycle (a cycle-periodic input held constant past its end is
// almost surely a truncated file).
void check_crank_table(Checker& ck, const std::string& key, const Table1D& t, double lo, double hi,
                       Ends ends, const char* y_unit) {
  if (t.x.empty() && t.y.empty()) return;
  const bool ok = check_shape(ck, key, t, "deg");
  for (std::size_t i = 0; i < t.y.size(); ++i)
    ck.range(idx(key + ".y", i), t.y[i], lo, hi, y_unit, ends);
  if (ok && !t.x.empty() && !(t.x.front() <= 0.0 && t.x.back() >= kCycle_deg)) {
    ck.add(key, "crank angles " + num(t.x.front()) + " … " + num(t.x.back()) + " deg",
           "a table covering the cycle: first crank angle ≤ 0 deg, last ≥ 720 deg");
  }
}

bool given(const Table1D& t) { return !t.x.empty() || !t.y.empty(); }
bool given(const BoreMap& m) { return !m.angle_rad.empty() || !m.z_m.empty() || !m.value.empty(); }

// An optional table against bore depth z: shape, z within the bore, y finite.
void check_axial_table(Checker& ck, const std::string& key, const Table1D& t, const char* y_unit) {
  if (!given(t)) return;
  check_shape(ck, key, t, "m");
  for (std::size_t j = 0; j < t.x.size(); ++j) {
    if (std::isfinite(t.x[j])) ck.range(idx(key + ".x", j), t.x[j], 0.0, kMaxBoreZ_m, "m");
  }
  for (std::size_t j = 0; j < t.y.size(); ++j) ck.finite(idx(key + ".y", j), t.y[j], y_unit);
}

// A bore map that is given: both grids non-empty, finite, strictly increasing, φ in
// [0, 2π), z in [0, 1] m, angles × z values, each within [lo, hi].
void check_map(Checker& ck, const std::string& key, const BoreMap& m, double lo, double hi,
               const char* unit) {
  const std::size_t na = m.angle_rad.size();
  const std::size_t nz = m.z_m.size();
  if (na == 0) ck.add(key + ".angle_rad", "no points", "at least 1 angle (rad)");
  if (nz == 0) ck.add(key + ".z_m", "no points", "at least 1 axial position (m)");
  check_increasing(ck, key + ".angle_rad", m.angle_rad, "rad");
  for (std::size_t i = 0; i < na; ++i) {
    if (std::isfinite(m.angle_rad[i])) {
      ck.range(idx(key + ".angle_rad", i), m.angle_rad[i], 0.0, 2.0 * std::numbers::pi, "rad",
               Ends::kHiOpen);
    }
  }
  check_increasing(ck, key + ".z_m", m.z_m, "m");
  for (std::size_t j = 0; j < nz; ++j) {
    if (std::isfinite(m.z_m[j])) ck.range(idx(key + ".z_m", j), m.z_m[j], 0.0, kMaxBoreZ_m, "m");
  }
  if (m.value.size() != na * nz) {
    ck.add(key + ".value", std::to_string(m.value.size()) + " values",
           "angles × axial positions = " + std::to_string(na) + " × " + std::to_string(nz) + " = " +
               std::to_string(na * nz) + " values");
  }
  for (std::size_t k = 0; k < m.value.size(); ++k) {
    ck.range(idx(key + ".value", k), m.value[k], lo, hi, unit);
  }
}

void check_wear(Checker& ck, const std::string& key, const WearMaterial& m) {
  const auto before = ck.count();
  ck.non_negative(key + ".wear_coefficient", m.wear_coefficient, "(dimensionless Archard k)");
  ck.positive(key + ".hardness_Pa", m.hardness_Pa, "Pa");
  if (ck.count() == before && !is_valid(m)) {
    ck.add(key, "k = " + num(m.wear_coefficient) + ", H = " + num(m.hardness_Pa) + " Pa",
           "is_valid(WearMaterial) (wear.hpp)");
  }
}

// Field by field what is_valid(Lubricant) demands, so that the message names the constant;
// the selected law's constants must be physical, the other law's only finite.
void check_lubricant(Checker& ck, const Lubricant& l) {
  const std::string k = "oil.lubricant.";
  const auto before = ck.count();
  const bool vogel = l.law == ViscosityLaw::kVogel;
  const bool walther = l.law == ViscosityLaw::kWalther;
  if (!vogel && !walther) {
    ck.add(k + "law", std::to_string(static_cast<int>(l.law)), "vogel or walther");
  }
  if (vogel) {
    ck.positive(k + "vogel_a_cSt", l.vogel_a_cSt, "cSt");
    ck.positive(k + "vogel_b_degC", l.vogel_b_degC, "°C");
  } else {
    ck.finite(k + "vogel_a_cSt", l.vogel_a_cSt, "cSt");
    ck.finite(k + "vogel_b_degC", l.vogel_b_degC, "°C");
  }
  const double pole_limit_degC = kZeroCelsius_K - l.valid_min_K;  // c must exceed this
  if (vogel && std::isfinite(l.valid_min_K)) {
    if (!(std::isfinite(l.vogel_c_degC) && l.vogel_c_degC > pole_limit_degC)) {
      ck.add(k + "vogel_c_degC", num(l.vogel_c_degC),
             "> " + num(pole_limit_degC) +
                 " °C (T[°C] + c > 0 down to valid_min: the law's pole must lie below its "
                 "valid range)");
    }
  } else {
    ck.finite(k + "vogel_c_degC", l.vogel_c_degC, "°C");
  }
  ck.finite(k + "walther_A", l.walther_A, "");
  if (walther) {
    ck.positive(k + "walther_B", l.walther_B, "");
  } else {
    ck.finite(k + "walther_B", l.walther_B, "");
  }
  ck.positive(k + "density_kg_per_m3", l.density_kg_per_m3, "kg/m³");
  ck.positive(k + "valid_min_K", l.valid_min_K, "K");
  if (!(std::isfinite(l.valid_max_K) && l.valid_max_K > l.valid_min_K)) {
    ck.add(k + "valid_max_K", num(l.valid_max_K),
           "> valid_min_K = " + num(l.valid_min_K) + " K (finite)");
  }
  if (ck.count() == before && !is_valid(l)) {
    ck.add("oil.lubricant", "(as given)", "is_valid(Lubricant) (lubricant.hpp)");
  }
}

void check_geometry(Checker& ck, const EngineGeometry& g) {
  ck.range("geometry.bore_m", g.bore_m, 0.02, 0.5, "m");
  ck.range("geometry.stroke_m", g.stroke_m, 0.02, 0.5, "m");
  // The crank must turn a full revolution (kinematics.hpp: l > r + |e|).
  const double min_rod_m = g.crank_radius_m() + std::abs(g.pin_offset_m);
  if (!(std::isfinite(g.conrod_m) && g.conrod_m > min_rod_m && g.conrod_m <= 2.0)) {
    ck.add("geometry.conrod_m", num(g.conrod_m),
           "> stroke/2 + |pin offset| = " + num(min_rod_m) + " m … 2 m");
  }
  const double max_offset_m = 0.1 * g.bore_m;
  if (!(std::isfinite(g.pin_offset_m) && std::abs(g.pin_offset_m) < max_offset_m)) {
    ck.add("geometry.pin_offset_m", num(g.pin_offset_m),
           "|e| < 0.1 × bore = " + num(max_offset_m) + " m");
  }
  ck.range("geometry.compression_ratio", g.compression_ratio, 1.5, 30.0, "");
  if (!(std::isfinite(g.top_ring_tdc_z_m) && g.top_ring_tdc_z_m >= 0.0 &&
        g.top_ring_tdc_z_m <= g.stroke_m)) {
    ck.add("geometry.top_ring_tdc_z_m", num(g.top_ring_tdc_z_m),
           "0 … stroke = " + num(g.stroke_m) + " m");
  }
}

void check_ring(Checker& ck, const RingConfig& r, double bore_m) {
  ck.range("ring.axial_width_m", r.axial_width_m, 2e-4, 1e-2, "m");
  ck.range("ring.radial_thickness_m", r.radial_thickness_m, 5e-4, 2e-2, "m");
  ck.range("ring.crown_height_m", r.crown_height_m, 0.0, 1e-4, "m");
  const double half_width_m = 0.5 * r.axial_width_m;
  if (!(std::isfinite(r.crown_offset_m) && std::abs(r.crown_offset_m) < half_width_m)) {
    ck.add("ring.crown_offset_m", num(r.crown_offset_m),
           "|offset| < axial_width/2 = " + num(half_width_m) + " m");
  }
  const auto n = r.profile_drop_m.size();
  if (n == 1 || n > static_cast<std::size_t>(kMaxProfilePoints)) {
    ck.add("ring.profile_drop_m", std::to_string(n) + " points",
           "none (barrel face), or 2 … " + std::to_string(kMaxProfilePoints) + " points");
  }
  for (std::size_t i = 0; i < n; ++i) {
    ck.range(idx("ring.profile_drop_m", i), r.profile_drop_m[i], -kMaxProfileDrop_m,
             kMaxProfileDrop_m, "m");
  }
  const double max_gap_m = 0.1 * bore_m;
  if (!(std::isfinite(r.free_gap_m) && r.free_gap_m >= 0.0 && r.free_gap_m <= max_gap_m)) {
    ck.add("ring.free_gap_m", num(r.free_gap_m), "0 … 0.1 × bore = " + num(max_gap_m) + " m");
  }
  ck.range("ring.tangential_tension_N", r.tangential_tension_N, 0.0, 500.0, "N");
  ck.range("ring.elastic_pressure_Pa", r.elastic_pressure_Pa, 0.0, 1e7, "Pa");
  // The ring's own load comes from exactly one source: the FE ring from its free gap or its
  // tangential tension, or a given elastic pressure (then gap and tension are not used, and
  // giving both would still be a contradiction).
  const bool gap = r.free_gap_m > 0.0;
  const bool tension = r.tangential_tension_N > 0.0;
  const bool elastic = r.elastic_pressure_Pa > 0.0;
  if (elastic ? (gap && tension) : (gap == tension)) {
    const std::string here = " (here free_gap_m = " + num(r.free_gap_m) + " m)";
    ck.add("ring.tangential_tension_N", num(r.tangential_tension_N),
           (elastic ? "at most one of free_gap_m and tangential_tension_N > 0"
                    : "exactly one of free_gap_m and tangential_tension_N > 0 "
                      "(or elastic_pressure_Pa > 0)") +
               here);
  }
  ck.range("ring.youngs_modulus_Pa", r.youngs_modulus_Pa, 5e10, 5e11, "Pa");
  ck.range("ring.poisson_ratio", r.poisson_ratio, 0.0, 0.5, "");
  if (r.topology != RingTopology::kSplit && r.topology != RingTopology::kClosed) {
    ck.add("ring.topology", std::to_string(static_cast<int>(r.topology)), "split or closed");
  }
  check_wear(ck, "ring.wear", r.wear);
}

void check_bore(Checker& ck, const BoreConfig& b) {
  ck.range("bore.youngs_modulus_Pa", b.youngs_modulus_Pa, 5e10, 1e12, "Pa");
  ck.range("bore.poisson_ratio", b.poisson_ratio, 0.0, 0.5, "");
  ck.range("bore.sigma_m", b.sigma_m, 0.0, 1e-5, "m");
  ck.range("bore.sigma_beta_eta", b.sigma_beta_eta, 0.0, 1.0, "", Ends::kLoOpen);
  ck.range("bore.sigma_over_beta", b.sigma_over_beta, 0.0, 1.0, "", Ends::kLoOpen);
  ck.range("bore.boundary_friction", b.boundary_friction, 0.0, 1.0, "");
  check_wear(ck, "bore.wear", b.wear);
  for (std::size_t i = 0; i < b.distortion.size(); ++i) {
    const auto& d = b.distortion[i];
    const std::string k = idx("bore.distortion", i);
    ck.range(k + ".order", d.order, 0, 12);
    ck.range(k + ".amplitude_m", d.amplitude_m, -1e-4, 1e-4, "m");
    ck.finite(k + ".phase_rad", d.phase_rad, "rad");
    check_axial_table(ck, k + ".axial_scale", d.axial_scale, "");
    check_axial_table(ck, k + ".axial_phase_rad", d.axial_phase_rad, "rad");
  }
  if (given(b.distortion_map_m)) {
    if (!b.distortion.empty()) {
      ck.add("bore.distortion_map_m",
             "a map with " + std::to_string(b.distortion.size()) + " distortion orders",
             "either distortion orders or a distortion map, not both");
    }
    check_map(ck, "bore.distortion_map_m", b.distortion_map_m, -1e-4, 1e-4, "m");
  }
  const std::string tk = "bore.temperature_axial_K";
  const auto& t = b.temperature_axial_K;
  const bool map = given(b.temperature_map_K);
  if (!given(t)) {
    if (!map) {
      ck.add(tk, "no points",
             "required: at least 1 point (z in m, T in K), or a temperature map instead");
    }
  } else {
    check_shape(ck, tk, t, "m");
    for (std::size_t j = 0; j < t.x.size(); ++j) {
      if (std::isfinite(t.x[j])) ck.range(idx(tk + ".x", j), t.x[j], 0.0, kMaxBoreZ_m, "m");
    }
    for (std::size_t j = 0; j < t.y.size(); ++j) {
      ck.range(idx(tk + ".y", j), t.y[j], 200.0, 1000.0, "K");
    }
  }
  for (std::size_t i = 0; i < b.hot_spots.size(); ++i) {
    const auto& h = b.hot_spots[i];
    const std::string k = idx("bore.hot_spots", i);
    ck.range(k + ".angle_rad", h.angle_rad, 0.0, 2.0 * std::numbers::pi, "rad");
    ck.range(k + ".axial_m", h.axial_m, 0.0, kMaxBoreZ_m, "m");
    ck.range(k + ".amplitude_K", h.amplitude_K, 0.0, 500.0, "K");
    ck.range(k + ".width_angle_rad", h.width_angle_rad, 0.0, std::numbers::pi, "rad",
             Ends::kLoOpen);
    ck.range(k + ".width_axial_m", h.width_axial_m, 0.0, kMaxBoreZ_m, "m", Ends::kLoOpen);
  }
  if (map) {
    // A measured map is the whole field: it replaces the profile and contains the spots.
    if (given(t)) {
      ck.add("bore.temperature_map_K", "a map with an axial profile",
             "either the axial profile (plus hot spots) or a temperature map, not both");
    }
    if (!b.hot_spots.empty()) {
      ck.add("bore.temperature_map_K",
             "a map with " + std::to_string(b.hot_spots.size()) + " hot spots",
             "hot spots only with the axial profile (a measured map contains them)");
    }
    check_map(ck, "bore.temperature_map_K", b.temperature_map_K, 200.0, 1000.0, "K");
  }
  ck.range("bore.gas_htc_W_per_m2K", b.gas_htc_W_per_m2K, 1.0, 1e5, "W/(m²·K)");
  ck.positive("bore.gas_density_kg_per_m3", b.gas_density_kg_per_m3, "kg/m³");
  ck.positive("bore.gas_cp_J_per_kgK", b.gas_cp_J_per_kgK, "J/(kg·K)");
  ck.positive("bore.gas_lewis_number", b.gas_lewis_number, "");
}

void check_oil(Checker& ck, const OilConfig& o) {
  check_lubricant(ck, o.lubricant);
  if (o.species != OilSpecies::kSqualane && o.species != OilSpecies::kTriacontane) {
    ck.add("oil.species", std::to_string(static_cast<int>(o.species)), "squalane or triacontane");
  }
  ck.range("oil.temperature_K", o.temperature_K, 250.0, 500.0, "K");
}

void check_operating(Checker& ck, const OperatingPoint& op) {
  ck.range("operating.speed_rpm", op.speed_rpm, 50.0, 20000.0, "rpm");
  ck.range("operating.intake_pressure_Pa", op.intake_pressure_Pa, 1e4, 1e6, "Pa (absolute)");
  const bool table = op.pressure_model == CylinderPressureModel::kTable;
  if (!table && op.pressure_model != CylinderPressureModel::kMotoredPolytropic) {
    ck.add("operating.pressure_model", std::to_string(static_cast<int>(op.pressure_model)),
           "table or motored-polytropic");
  }
  ck.range("operating.polytropic_index", op.polytropic_index, 1.0, 1.67, "");
  if (table && op.cylinder_pressure_Pa.x.empty() && op.cylinder_pressure_Pa.y.empty()) {
    ck.add("operating.cylinder_pressure_Pa", "no points",
           "required with pressure_model = table: a table covering 0 … 720 deg");
  }
  check_crank_table(ck, "operating.cylinder_pressure_Pa", op.cylinder_pressure_Pa, 0.0,
                    kMaxPressure_Pa, Ends::kLoOpen, "Pa (absolute)");
  ck.range("operating.ambient_pressure_Pa", op.ambient_pressure_Pa, 1e4, 1e6, "Pa (absolute)");
  ck.range("operating.back_pressure_factor", op.back_pressure_factor, 0.0, 2.0, "");
  check_crank_table(ck, "operating.back_pressure_Pa", op.back_pressure_Pa, 0.0, kMaxPressure_Pa,
                    Ends::kLoOpen, "Pa (absolute)");
  ck.range("operating.below_ring_factor", op.below_ring_factor, 0.0, 1.0, "");
  check_crank_table(ck, "operating.piston_tilt_rad", op.piston_tilt_rad, -kMaxTilt_rad,
                    kMaxTilt_rad, Ends::kOpen, "rad");
  check_crank_table(ck, "operating.piston_lateral_m", op.piston_lateral_m, -kMaxLateral_m,
                    kMaxLateral_m, Ends::kClosed, "m");
  const bool map = op.supply == SupplyMode::kMap;
  if (op.supply != SupplyMode::kBoreState && op.supply != SupplyMode::kConstant &&
      op.supply != SupplyMode::kFlooded && !map) {
    ck.add("operating.supply", std::to_string(static_cast<int>(op.supply)),
           "bore-state, constant, map or flooded");
  }
  ck.range("operating.supply_constant_m", op.supply_constant_m, 0.0, 1e-4, "m");
  if (map && !given(op.supply_map_m)) {
    ck.add("operating.supply_map_m", "no points", "required with supply = map: a film map (m)");
  }
  if (given(op.supply_map_m)) {
    check_map(ck, "operating.supply_map_m", op.supply_map_m, 0.0, 1e-4, "m");
  }
}

void check_numerics(Checker& ck, const Numerics& n) {
  const double step = n.crank_step_deg;
  if (!(std::isfinite(step) && step >= 0.01 && step <= 5.0)) {
    ck.add("numerics.crank_step_deg", num(step), "0.01 … 5 deg, 720/step a whole number");
  } else {
    const double steps = kCycle_deg / step;
    if (!(std::abs(steps - std::round(steps)) <= kWholeStepsTol)) {
      ck.add("numerics.crank_step_deg", num(step),
             "0.01 … 5 deg with 720/step a whole number (720/" + num(step) + " = " + num(steps) +
                 "); e.g. 0.25, 0.5, 1");
    }
  }
  ck.range("numerics.nodes_around", n.nodes_around, 12, 361);
  ck.range("numerics.nodes_across", n.nodes_across, 5, 401);
  ck.range("numerics.bore_axial_nodes", n.bore_axial_nodes, 10, 2000);
  ck.range("numerics.tolerance", n.tolerance, 1e-12, 1e-2, "(relative)");
  ck.range("numerics.coupling_tolerance", n.coupling_tolerance, 1e-12, 1e-2, "(relative)");
  ck.range("numerics.max_cycles", n.max_cycles, 1, 100);
  ck.range("numerics.repeat_tolerance", n.repeat_tolerance, 1e-12, 1e-1, "(relative)");
  if (n.boundary != "half-sommerfeld" && n.boundary != "reynolds") {
    ck.add("numerics.boundary", "\"" + n.boundary + "\"", "\"half-sommerfeld\" or \"reynolds\"");
  }
}

// The sapphire cylinder: every range always (a disabled table must not hide a typo); the
// placement against the ring's swept band only when it is enabled.
void check_sapphire(Checker& ck, const SapphireConfig& s, const EngineGeometry& g,
                    double ring_width_m) {
  const std::string k = "sapphire.";
  ck.range(k + "wall_thickness_m", s.wall_thickness_m, 1e-3, 0.1, "m");
  const auto before_placement = ck.count();
  ck.range(k + "length_m", s.length_m, 0.01, kMaxBoreZ_m, "m");
  ck.range(k + "top_end_z_m", s.top_end_z_m, -kMaxBoreZ_m, kMaxBoreZ_m, "m");
  const bool placement_in_range = ck.count() == before_placement;
  ck.range(k + "outer_htc_W_per_m2K", s.outer_htc_W_per_m2K, 0.0, 1e4, "W/(m²·K)");
  ck.range(k + "outer_ambient_K", s.outer_ambient_K, 200.0, 500.0, "K");
  ck.range(k + "top_end_htc_W_per_m2K", s.top_end_htc_W_per_m2K, 0.0, 1e5, "W/(m²·K)");
  ck.range(k + "top_end_temperature_K", s.top_end_temperature_K, 200.0, 1000.0, "K");
  ck.range(k + "bottom_end_htc_W_per_m2K", s.bottom_end_htc_W_per_m2K, 0.0, 1e5, "W/(m²·K)");
  ck.range(k + "bottom_end_temperature_K", s.bottom_end_temperature_K, 200.0, 1000.0, "K");
  if (s.gas_correlation != GasCorrelation::kHohenberg &&
      s.gas_correlation != GasCorrelation::kWoschni) {
    ck.add(k + "gas_correlation", std::to_string(static_cast<int>(s.gas_correlation)),
           "hohenberg or woschni");
  }
  ck.range(k + "intake_temperature_K", s.intake_temperature_K, 200.0, 500.0, "K");
  ck.range(k + "friction_to_bore_fraction", s.friction_to_bore_fraction, 0.0, 1.0, "");
  ck.range(k + "mesh_n_theta", s.mesh_n_theta, 8, 720);
  ck.range(k + "mesh_n_z", s.mesh_n_z, 2, 2000);
  ck.range(k + "mesh_n_r", s.mesh_n_r, 1, 64);
  ck.range(k + "thermal_time_step_s", s.thermal_time_step_s, 1e-4, 600.0, "s");
  ck.range(k + "surface_temperature_limit_K", s.surface_temperature_limit_K, 250.0, 2000.0, "K");
  ck.range(k + "through_wall_delta_limit_K", s.through_wall_delta_limit_K, 0.0, 500.0, "K",
           Ends::kLoOpen);
  ck.range(k + "heating_rate_limit_K_per_s", s.heating_rate_limit_K_per_s, 0.0, 1000.0, "K/s",
           Ends::kLoOpen);
  const std::string tk = k + "tensile_strength_Pa";
  const auto& t = s.tensile_strength_Pa;
  constexpr std::size_t kMaxStrengthPoints = 64;
  if (t.x.empty() || t.x.size() > kMaxStrengthPoints) {
    ck.add(tk, std::to_string(t.x.size()) + " points",
           "1 … " + std::to_string(kMaxStrengthPoints) + " points (T in K, strength in Pa)");
  }
  check_shape(ck, tk, t, "K");
  for (std::size_t j = 0; j < t.x.size(); ++j) {
    if (std::isfinite(t.x[j])) ck.range(idx(tk + ".x", j), t.x[j], 200.0, 2300.0, "K");
  }
  for (std::size_t j = 0; j < t.y.size(); ++j) {
    ck.range(idx(tk + ".y", j), t.y[j], 0.0, 1e10, "Pa", Ends::kLoOpen);
  }
  ck.range(k + "safety_factor", s.safety_factor, 1.0, 10.0, "");
  ck.range(k + "ir_zones_around", s.ir_zones_around, 1, 360);
  ck.range(k + "ir_zones_axial", s.ir_zones_axial, 1, 500);
  ck.range(k + "ir_noise_K", s.ir_noise_K, 0.0, 50.0, "K");
  if (!s.enabled || !placement_in_range) return;  // out of range: reported above already
  // The ring's top edge runs from top_ring_tdc_z_m (TDC) to that + the actual stroke (BDC), its
  // face down to + the ring width: all of it must lie on the cylinder, or the friction heat of
  // the cycle solver has nowhere to go (offline/thermal_loads.hpp).
  const CrankGeometry crank{g.crank_radius_m(), g.conrod_m, g.pin_offset_m};
  if (!is_valid(crank) || !std::isfinite(g.top_ring_tdc_z_m) || !std::isfinite(ring_width_m)) {
    return;  // reported on its own; a band computed from it would only repeat that
  }
  const double band_top_m = g.top_ring_tdc_z_m;
  const double band_bottom_m = g.top_ring_tdc_z_m + stroke_m(crank) + ring_width_m;
  if (!(s.top_end_z_m <= band_top_m)) {
    ck.add(k + "top_end_z_m", num(s.top_end_z_m),
           "≤ geometry.top_ring_tdc_z_m = " + num(band_top_m) +
               " m (the cylinder's top end above the ring's top edge at TDC)");
  }
  if (!(s.top_end_z_m + s.length_m >= band_bottom_m)) {
    ck.add(k + "length_m", num(s.length_m),
           "≥ " + num(band_bottom_m - s.top_end_z_m) +
               " m (top_end_z_m + length_m must reach the ring's lowest face edge, z = " +
               num(band_bottom_m) + " m: TDC z + actual stroke + ring width)");
  }
}

// ---------------------------------------------------------------------------------------
// The real-time sections.

const char* level_name(GuardLevel l) {
  switch (l) {
    case GuardLevel::kOk:
      return "ok";
    case GuardLevel::kWarn:
      return "warn";
    case GuardLevel::kAlarm:
      return "alarm";
    case GuardLevel::kShutdown:
      return "shutdown";
  }
  return "?";
}

std::string level_text(GuardLevel l) {
  const char* n = level_name(l);
  return n[0] == '?' ? std::to_string(static_cast<int>(l)) : std::string("\"") + n + "\"";
}

void check_loop(Checker& ck, const LoopConfig& l) {
  ck.range("loop.step_period_s", l.step_period_s, 50e-6, 1e-3, "s");
  if (l.overrun_policy != OverrunPolicy::kSkip && l.overrun_policy != OverrunPolicy::kCount &&
      l.overrun_policy != OverrunPolicy::kEscalate) {
    ck.add("loop.overrun_policy", std::to_string(static_cast<int>(l.overrun_policy)),
           "\"skip\", \"count\" or \"escalate\"");
  }
  ck.range("loop.overrun_window_steps", l.overrun_window_steps, 1, 1000000);
  const int window = std::clamp(l.overrun_window_steps, 1, 1000000);
  if (l.overrun_escalate_count < 1 || l.overrun_escalate_count > window) {
    ck.add("loop.overrun_escalate_count", std::to_string(l.overrun_escalate_count),
           "1 … loop.overrun_window_steps = " + std::to_string(window) + " (a whole number)");
  }
  if (l.overrun_level != GuardLevel::kWarn && l.overrun_level != GuardLevel::kAlarm &&
      l.overrun_level != GuardLevel::kShutdown) {
    ck.add("loop.overrun_level", level_text(l.overrun_level),
           "\"warn\", \"alarm\" or \"shutdown\"");
  }
  ck.range("loop.histogram_bin_s", l.histogram_bin_s, 1e-8, 1e-4, "s");
  ck.range("loop.histogram_bins", l.histogram_bins, 10, 1000000);
  const double step = std::clamp(l.step_period_s, 50e-6, 1e-3);
  ck.range("loop.telemetry_period_s", l.telemetry_period_s, step, 10.0, "s");
  ck.range("loop.status_period_s", l.status_period_s, step, 10.0, "s");
  ck.range("loop.health_period_s", l.health_period_s, step, 60.0, "s");
  ck.range("loop.rt_priority", l.rt_priority, 1, 99);
  ck.range("loop.cpu", l.cpu, -1, 1023);
  ck.range("loop.cpu_dma_latency_us", l.cpu_dma_latency_us, -1, 100000);
}

// One guarded quantity as validate() sees it: its key, direction, range and unit.
struct GuardedQuantity {
  const char* key;
  const GuardQuantityConfig* q;
  bool high;  // alarms when the value is above the threshold
  double lo;
  double hi;
  const char* unit;
};

void check_guard_quantity(Checker& ck, const GuardedQuantity& g) {
  const std::string k = std::string("guard.") + g.key;
  const GuardQuantityConfig& q = *g.q;
  if (q.invalid_level != GuardLevel::kAlarm && q.invalid_level != GuardLevel::kShutdown) {
    ck.add(k + ".invalid_level", level_text(q.invalid_level),
           "\"alarm\" or \"shutdown\" (an invalid value never fails toward OK)");
  }
  const std::array<std::pair<const char*, const GuardLimit*>, 3> levels{
      {{"warn", &q.warn}, {"alarm", &q.alarm}, {"shutdown", &q.shutdown}}};
  bool sound =
      true;  // every enabled level's own values in range: the nesting check means something
  for (const auto& [name, lim] : levels) {
    if (!lim->enabled) continue;
    const std::string lk = k + "." + name;
    const auto before = ck.count();
    ck.range(lk + ".threshold", lim->threshold, g.lo, g.hi, g.unit);
    ck.range(lk + ".on_delay_s", lim->on_delay_s, 0.0, 60.0, "s");
    if (ck.count() == before) {
      // The clearing point must stay inside the quantity's range, or the level never clears.
      const double room = g.high ? lim->threshold - g.lo : g.hi - lim->threshold;
      ck.range(lk + ".deadband", lim->deadband, 0.0, room, g.unit);
    } else {
      ck.non_negative(lk + ".deadband", lim->deadband, g.unit);
    }
    sound = sound && ck.count() == before;
  }
  if (!sound) return;
  // Nesting: each enabled level against the next looser enabled one.
  const char* dir = g.high ? "alarms high" : "alarms low";
  const GuardLimit* looser = nullptr;
  const char* looser_name = nullptr;
  for (const auto& [name, lim] : levels) {
    if (!lim->enabled) continue;
    if (looser != nullptr) {
      const std::string lk = k + "." + name;
      const std::string ok = k + "." + looser_name;
      const double clear = g.high ? lim->threshold - lim->deadband : lim->threshold + lim->deadband;
      const double looser_clear =
          g.high ? looser->threshold - looser->deadband : looser->threshold + looser->deadband;
      const bool thr_nested =
          g.high ? lim->threshold > looser->threshold : lim->threshold < looser->threshold;
      const bool clear_nested = g.high ? clear >= looser_clear : clear <= looser_clear;
      if (!thr_nested) {
        ck.add(lk + ".threshold", num(lim->threshold),
               std::string(g.high ? "> " : "< ") + ok +
                   ".threshold = " + with_unit(num(looser->threshold), g.unit) +
                   " (stricter levels nested in looser ones; " + g.key + " " + dir + ")");
      } else if (!clear_nested) {
        ck.add(lk + ".deadband", num(lim->deadband),
               std::string("a clearing point threshold ") + (g.high ? "− " : "+ ") +
                   "deadband = " + with_unit(num(clear), g.unit) + (g.high ? " ≥ " : " ≤ ") + ok +
                   "'s " + with_unit(num(looser_clear), g.unit) +
                   " (a stricter level clears no later than a looser one; " + g.key + " " + dir +
                   ")");
      }
    }
    looser = lim;
    looser_name = name;
  }
}

// The strictest enabled threshold of a HIGH quantity against a [sapphire] limit. Only for a
// limit that is itself in its range (`limit_ok`): a refused limit is reported on its own.
void check_guard_limit(Checker& ck, const char* key, const GuardQuantityConfig& q, double limit,
                       bool limit_ok, const std::string& limit_key, const char* unit) {
  if (!limit_ok) return;
  const std::array<std::pair<const char*, const GuardLimit*>, 3> levels{
      {{"shutdown", &q.shutdown}, {"alarm", &q.alarm}, {"warn", &q.warn}}};
  for (const auto& [name, lim] : levels) {
    if (!lim->enabled) continue;
    if (std::isfinite(lim->threshold) && std::isfinite(limit) && lim->threshold > limit) {
      ck.add(std::string("guard.") + key + "." + name + ".threshold", num(lim->threshold),
             "≤ " + limit_key + " = " + with_unit(num(limit), unit) +
                 " (the guard acts at or before the design limit)");
    }
    return;  // the strictest enabled level only: the looser ones are nested inside it
  }
}

void check_guard(Checker& ck, const GuardConfig& g, const SapphireConfig& s) {
  const std::array<GuardedQuantity, 7> qs{{
      {"film_ratio", &g.film_ratio, false, 0.0, 100.0, ""},
      {"asperity_share", &g.asperity_share, true, 0.0, 1.0, ""},
      {"wear_rate", &g.wear_rate, true, 0.0, 1e-6, "m/s"},
      {"surface_temperature", &g.surface_temperature, true, 250.0, 2000.0, "K"},
      {"through_wall_delta", &g.through_wall_delta, true, 0.0, 500.0, "K"},
      {"stress_ratio", &g.stress_ratio, true, 0.0, 10.0, ""},
      {"heating_rate", &g.heating_rate, true, 0.0, 1000.0, "K/s"},
  }};
  for (const auto& q : qs) check_guard_quantity(ck, q);
  if (g.invalid_input_level != GuardLevel::kAlarm &&
      g.invalid_input_level != GuardLevel::kShutdown) {
    ck.add("guard.invalid_input_level", level_text(g.invalid_input_level),
           "\"alarm\" or \"shutdown\" (an invalid input never fails toward OK)");
  }
  if (!s.enabled) return;
  // Each limit within its range as check_sapphire states it.
  const auto within = [](double v, double lo, double hi, bool lo_open) {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  };
  check_guard_limit(ck, "surface_temperature", g.surface_temperature, s.surface_temperature_limit_K,
                    within(s.surface_temperature_limit_K, 250.0, 2000.0, false),
                    "sapphire.surface_temperature_limit_K", "K");
  check_guard_limit(ck, "through_wall_delta", g.through_wall_delta, s.through_wall_delta_limit_K,
                    within(s.through_wall_delta_limit_K, 0.0, 500.0, true),
                    "sapphire.through_wall_delta_limit_K", "K");
  check_guard_limit(ck, "heating_rate", g.heating_rate, s.heating_rate_limit_K_per_s,
                    within(s.heating_rate_limit_K_per_s, 0.0, 1000.0, true),
                    "sapphire.heating_rate_limit_K_per_s", "K/s");
  check_guard_limit(ck, "stress_ratio", g.stress_ratio, 1.0, true, "the allowed stress ratio", "");
}

// One input channel: its mode, a plausible range inside [lo, hi] of its unit, rate and age.
void check_channel(Checker& ck, const std::string& key, const InputChannelConfig& c, double lo,
                   double hi, const char* unit, const char* rate_unit, double step_s) {
  if (c.mode != InputMode::kRequired && c.mode != InputMode::kOptional &&
      c.mode != InputMode::kOff) {
    ck.add(key + ".mode", std::to_string(static_cast<int>(c.mode)),
           "\"required\", \"optional\" or \"off\"");
  }
  ck.range(key + ".min", c.min, lo, hi, unit);
  ck.range(key + ".max", c.max, lo, hi, unit);
  if (std::isfinite(c.min) && std::isfinite(c.max) && !(c.max > c.min)) {
    ck.add(key + ".max", num(c.max), "> " + key + ".min = " + with_unit(num(c.min), unit));
  }
  ck.non_negative(key + ".max_rate_per_s", c.max_rate_per_s, rate_unit);
  const double lo_age = std::isfinite(step_s) && step_s > 0.0 ? step_s : 50e-6;
  ck.range(key + ".stale_after_s", c.stale_after_s, lo_age, 60.0, "s (at least one loop step)");
}

void check_inputs(Checker& ck, const InputsConfig& in, const SapphireConfig& s, double step_s) {
  const std::string k = "inputs.crank_angle.";
  const double lo_age = std::isfinite(step_s) && step_s > 0.0 ? step_s : 50e-6;
  ck.range(k + "stale_after_s", in.crank_angle.stale_after_s, lo_age, 1.0,
           "s (at least one loop step)");
  ck.range(k + "jump_tolerance_deg", in.crank_angle.jump_tolerance_deg, 0.0, 90.0, "deg",
           Ends::kLoOpen);
  ck.range(k + "slip_tolerance", in.crank_angle.slip_tolerance, 0.0, 1.0, "", Ends::kLoOpen);
  ck.range(k + "slip_time_constant_s", in.crank_angle.slip_time_constant_s, 0.0, 10.0, "s",
           Ends::kLoOpen);
  ck.range(k + "reacquire_samples", in.crank_angle.reacquire_samples, 1, 1000);
  check_channel(ck, "inputs.speed", in.speed, 0.0, 20000.0, "rpm", "rpm/s", step_s);
  check_channel(ck, "inputs.cylinder_pressure", in.cylinder_pressure, 0.0, kMaxPressure_Pa,
                "Pa (absolute)", "Pa/s", step_s);
  check_channel(ck, "inputs.oil_temperature", in.oil_temperature, 200.0, 1000.0, "K", "K/s",
                step_s);
  check_channel(ck, "inputs.coolant_temperature", in.coolant_temperature, 200.0, 1000.0, "K", "K/s",
                step_s);
  check_channel(ck, "inputs.ir_zones", in.ir_zones, 200.0, 2300.0, "K", "K/s", step_s);
  check_channel(ck, "inputs.supplied_film", in.supplied_film, 0.0, 1e-4, "m", "m/s", step_s);
  const bool zones_in_range = s.ir_zones_around >= 1 && s.ir_zones_around <= 360 &&
                              s.ir_zones_axial >= 1 && s.ir_zones_axial <= 500;
  if (s.enabled && in.ir_zones.mode != InputMode::kOff && zones_in_range) {
    const long long zones = static_cast<long long>(s.ir_zones_around) * s.ir_zones_axial;
    if (zones > kMaxOnlineIrZones) {
      ck.add("inputs.ir_zones.mode",
             "sapphire.ir_zones_around × ir_zones_axial = " + std::to_string(zones) + " zones",
             "at most " + std::to_string(kMaxOnlineIrZones) +
                 " zones for the real-time IR input, or mode = \"off\"");
    }
  }
}

void check_name(Checker& ck, const std::string& name) {
  const bool control = std::any_of(name.begin(), name.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return u < 0x20 || u == 0x7f;
  });
  if (name.empty() || control) {
    ck.add("name", "\"" + name + "\"", "a non-empty name without control characters");
  }
}

}  // namespace

double Table1D::at(double xq) const noexcept {
  const std::size_t n = std::min(x.size(), y.size());
  if (n == 0 || std::isnan(xq)) return kNaN;
  const Bracket b = bracket_clamped(x, n, xq);
  return b.i0 == b.i1 ? y[b.i0] : y[b.i0] + b.t * (y[b.i1] - y[b.i0]);
}

double BoreMap::at(double phi_rad, double zq) const noexcept {
  const std::size_t na = angle_rad.size();
  const std::size_t nz = z_m.size();
  if (na == 0 || nz == 0 || value.size() < na * nz || !std::isfinite(phi_rad) || std::isnan(zq)) {
    return kNaN;
  }
  const Bracket bz = bracket_clamped(z_m, nz, zq);
  double p = std::fmod(phi_rad, kTwoPi);
  if (p < 0.0) p += kTwoPi;
  if (p >= kTwoPi) p -= kTwoPi;  // p + 2π may round up to 2π
  Bracket ba;
  if (na > 1) {
    const double first = angle_rad.front();
    const double last = angle_rad.back();
    if (p >= last || p < first) {  // across the seam: from the last angle to the first + 2π
      const double d = p >= last ? p - last : p + kTwoPi - last;
      ba = {na - 1, 0, d / (first + kTwoPi - last)};
    } else {
      ba = bracket_clamped(angle_rad, na, p);
    }
  }
  const auto v = [&](std::size_t i, std::size_t j) { return value[j * na + i]; };
  const double lo = v(ba.i0, bz.i0) + ba.t * (v(ba.i1, bz.i0) - v(ba.i0, bz.i0));
  if (bz.i0 == bz.i1) return lo;
  const double hi = v(ba.i0, bz.i1) + ba.t * (v(ba.i1, bz.i1) - v(ba.i0, bz.i1));
  return lo + bz.t * (hi - lo);
}

double BoreConfig::temperature_K(double phi_rad, double z) const noexcept {
  if (!temperature_map_K.empty()) return temperature_map_K.at(phi_rad, z);
  double t = temperature_axial_K.at(z);
  for (const auto& hs : hot_spots) {
    const double dp = wrap_pi(phi_rad - hs.angle_rad) / hs.width_angle_rad;
    const double dz = (z - hs.axial_m) / hs.width_axial_m;
    t += hs.amplitude_K * std::exp(-dp * dp - dz * dz);
  }
  return t;
}

double BoreConfig::distortion_m(double phi_rad, double z) const noexcept {
  if (!distortion_map_m.empty()) return distortion_map_m.at(phi_rad, z);
  double d = 0.0;
  for (const auto& o : distortion) {
    const double scale = o.axial_scale.empty() ? 1.0 : o.axial_scale.at(z);
    const double phase = o.phase_rad + (o.axial_phase_rad.empty() ? 0.0 : o.axial_phase_rad.at(z));
    d += o.amplitude_m * scale * std::cos(o.order * (phi_rad - phase));
  }
  return d;
}

std::vector<ConfigIssue> validate(const EngineConfig& c) {
  std::vector<ConfigIssue> issues;
  Checker ck(issues);
  check_name(ck, c.name);
  check_geometry(ck, c.geometry);
  check_ring(ck, c.ring, c.geometry.bore_m);
  check_bore(ck, c.bore);
  check_oil(ck, c.oil);
  check_operating(ck, c.operating);
  check_numerics(ck, c.numerics);
  check_sapphire(ck, c.sapphire, c.geometry, c.ring.axial_width_m);
  check_loop(ck, c.loop);
  check_guard(ck, c.guard, c.sapphire);
  check_inputs(ck, c.inputs, c.sapphire, c.loop.step_period_s);
  if (c.ring.topology == RingTopology::kSplit && c.numerics.nodes_around % 2 == 0) {
    ck.add("numerics.nodes_around", std::to_string(c.numerics.nodes_around),
           "an odd number with ring.topology = split (the gap sits between two nodes at 180°)");
  }
  return issues;
}

std::string issues_text(const std::vector<ConfigIssue>& issues) {
  if (issues.empty()) return {};
  std::string msg = "invalid engine configuration:";
  for (const auto& is : issues) {
    msg += "\n  " + is.key + " = " + is.value + " (accepted: " + is.accepted + ")";
  }
  return msg;
}

}  // namespace ringguard::models
