// Gas-side and friction heat loads on the sapphire cylinder: see thermal_loads.hpp.
#include "ringguard/offline/thermal_loads.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/models/kinematics.hpp"

namespace ringguard::offline {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kCycle_deg = 720.0;
constexpr double kIntakeClose_deg = 180.0;  // the pressure model's closed phase: 180° … 540°
constexpr double kExhaustOpen_deg = 540.0;
constexpr double kPa_per_bar = 1e5;
constexpr double kPa_per_kPa = 1e3;
// Hohenberg (1979): h = 130 V^−0.06 p[bar]^0.8 T^−0.4 (c_m + 1.4)^0.8.
constexpr double kHohenbergC1 = 130.0;
constexpr double kHohenbergC2_m_per_s = 1.4;
constexpr double kHohenbergVolumeExp = -0.06;
constexpr double kHohenbergTempExp = -0.4;
// Woschni (1967), Heywood §12.4: h = 3.26 B^−0.2 p[kPa]^0.8 T^−0.55 w^0.8.
constexpr double kWoschniC = 3.26;
constexpr double kWoschniBoreExp = -0.2;
constexpr double kWoschniTempExp = -0.55;
constexpr double kWoschniC1Exchange = 6.18;
constexpr double kWoschniC1Closed = 2.28;
constexpr double kPressureExp = 0.8;  // both correlations
constexpr double kVelocityExp = 0.8;
constexpr int kMinSamples = 8;
constexpr double kBandTol = 1e-9;  // relative to L: rounding slack at the cylinder's ends

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("thermal_loads: " + what);
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void require_positive(double v, const char* name, const char* unit) {
  if (!(std::isfinite(v) && v > 0.0)) {
    fail(std::string(name) + " = " + num(v) + " " + unit + " (accepted: finite and > 0 " + unit +
         ")");
  }
}

void require_non_negative(double v, const char* name, const char* unit) {
  if (!(std::isfinite(v) && v >= 0.0)) {
    fail(std::string(name) + " = " + num(v) + " " + unit + " (accepted: finite and ≥ 0 " + unit +
         ")");
  }
}

void require_valid(const models::EngineConfig& cfg, bool need_sapphire) {
  const auto issues = models::validate(cfg);
  if (!issues.empty()) {
    fail(models::issues_text(issues));
  }
  if (need_sapphire && !cfg.sapphire.enabled) {
    fail(
        "sapphire.enabled = false (accepted: true — this engine has no sapphire cylinder to "
        "load)");
  }
}

double wrap_cycle_deg(double crank_deg) {
  double t = std::fmod(crank_deg, kCycle_deg);
  if (t < 0.0) t += kCycle_deg;
  return t;
}

models::CrankGeometry crank(const models::EngineConfig& cfg) {
  return {cfg.geometry.crank_radius_m(), cfg.geometry.conrod_m, cfg.geometry.pin_offset_m};
}

// Trapped mass and the closed-phase temperature law, shared by gas_state and the cycle mean.
struct Charge {
  double trapped_mass_kg{0.0};
  double intake_temperature_K{0.0};
};

Charge charge(const models::EngineConfig& cfg) {
  const double p0 = models::modelled_cylinder_pressure_Pa(cfg, kIntakeClose_deg);
  const double v0 = cylinder_volume_m3(cfg, kIntakeClose_deg);
  const double t_in = cfg.sapphire.intake_temperature_K;
  return {p0 * v0 / (kAirGasConstant_J_per_kgK * t_in), t_in};
}

GasState state_at(const models::EngineConfig& cfg, const Charge& ch, double c_m, double crank_deg) {
  GasState g;
  g.crank_deg = crank_deg;
  const double th = wrap_cycle_deg(crank_deg);
  g.valves_closed = th >= kIntakeClose_deg && th < kExhaustOpen_deg;
  g.volume_m3 = cylinder_volume_m3(cfg, th);
  g.pressure_Pa = models::modelled_cylinder_pressure_Pa(cfg, th);
  g.temperature_K = g.valves_closed ? g.pressure_Pa * g.volume_m3 /
                                          (ch.trapped_mass_kg * kAirGasConstant_J_per_kgK)
                                    : ch.intake_temperature_K;
  if (cfg.sapphire.gas_correlation == models::GasCorrelation::kHohenberg) {
    g.htc_W_per_m2K = hohenberg_htc_W_per_m2K(g.volume_m3, g.pressure_Pa, g.temperature_K, c_m);
  } else {
    g.htc_W_per_m2K = woschni_htc_W_per_m2K(cfg.geometry.bore_m, g.pressure_Pa, g.temperature_K,
                                            woschni_c1(th) * c_m);
  }
  return g;
}

// ---------------------------------------------------------------------------------------------
// Friction: CycleResult checks and the projection onto the bore nodes.

void check_cycle(const CycleResult& res) {
  if (res.nodes < 1) fail("CycleResult.nodes = " + std::to_string(res.nodes) + " (accepted: ≥ 1)");
  if (res.steps < 1) fail("CycleResult.steps = " + std::to_string(res.steps) + " (accepted: ≥ 1)");
  const auto steps = static_cast<std::size_t>(res.steps);
  const std::size_t total = steps * static_cast<std::size_t>(res.nodes);
  const auto size_is = [](const std::vector<double>& v, std::size_t n, const char* name) {
    if (v.size() != n) {
      fail(std::string("CycleResult.") + name + " has " + std::to_string(v.size()) +
           " values (accepted: " + std::to_string(n) + ")");
    }
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (!std::isfinite(v[k])) {
        fail(std::string("CycleResult.") + name + "[" + std::to_string(k) + "] = " + num(v[k]) +
             " (accepted: finite)");
      }
    }
  };
  size_is(res.friction_N_per_m, total, "friction_N_per_m");
  size_is(res.ring_velocity_m_per_s, steps, "ring_velocity_m_per_s");
  size_is(res.ring_z_m, steps, "ring_z_m");
}

void check_step(const CycleResult& res, int step) {
  if (step < 0 || step >= res.steps) {
    fail("step = " + std::to_string(step) + " (accepted: 0 … " + std::to_string(res.steps - 1) +
         ")");
  }
}

// Exact ∫ L_i(φ) N_a(φ) dφ between the ring's periodic hats L_i (nodes 2π i/n_ring) and the
// mesh's N_a (nodes 2π a/n_mesh), as a dense n_mesh × n_ring matrix [a·n_ring + i]. On each
// piece between consecutive breakpoints of either grid both factors are linear, so Simpson's
// rule integrates their product exactly.
std::vector<double> theta_weights(int n_ring, int n_mesh) {
  std::vector<double> bp;
  bp.reserve(static_cast<std::size_t>(n_ring + n_mesh + 1));
  for (int i = 0; i < n_ring; ++i) bp.push_back(kTwoPi * i / n_ring);
  for (int a = 0; a < n_mesh; ++a) bp.push_back(kTwoPi * a / n_mesh);
  bp.push_back(kTwoPi);
  std::sort(bp.begin(), bp.end());
  const double d_ring = kTwoPi / n_ring;
  const double d_mesh = kTwoPi / n_mesh;
  std::vector<double> w(static_cast<std::size_t>(n_ring) * n_mesh, 0.0);
  for (std::size_t k = 0; k + 1 < bp.size(); ++k) {
    const double u = bp[k];
    const double v = bp[k + 1];
    if (!(v > u)) continue;  // a node both grids share
    const double mid = 0.5 * (u + v);
    const int i0 = std::min(static_cast<int>(mid / d_ring), n_ring - 1);
    const int a0 = std::min(static_cast<int>(mid / d_mesh), n_mesh - 1);
    const int i1 = (i0 + 1) % n_ring;
    const int a1 = (a0 + 1) % n_mesh;
    // Local coordinates of the piece's ends and midpoint in each interval (0 … 1).
    const auto ring_t = [&](double x) { return (x - i0 * d_ring) / d_ring; };
    const auto mesh_t = [&](double x) { return (x - a0 * d_mesh) / d_mesh; };
    const double h6 = (v - u) / 6.0;
    for (int side_i = 0; side_i < 2; ++side_i) {
      for (int side_a = 0; side_a < 2; ++side_a) {
        const auto f = [&](double x) {
          const double ti = ring_t(x);
          const double ta = mesh_t(x);
          return (side_i == 0 ? 1.0 - ti : ti) * (side_a == 0 ? 1.0 - ta : ta);
        };
        const double integral = h6 * (f(u) + 4.0 * f(mid) + f(v));
        const int i = side_i == 0 ? i0 : i1;
        const int a = side_a == 0 ? a0 : a1;
        w[static_cast<std::size_t>(a) * n_ring + i] += integral;
      }
    }
  }
  return w;
}

// The projection of ring sources onto the bore nodes of one configuration's mesh.
class BoreProjector {
 public:
  BoreProjector(const models::EngineConfig& cfg, int ring_nodes)
      : n_ring_(ring_nodes),
        n_theta_(cfg.sapphire.mesh_n_theta),
        n_z_(cfg.sapphire.mesh_n_z),
        length_m_(cfg.sapphire.length_m),
        dz_m_(cfg.sapphire.length_m / cfg.sapphire.mesh_n_z),
        top_end_z_m_(cfg.sapphire.top_end_z_m),
        width_m_(cfg.ring.axial_width_m),
        split_(cfg.sapphire.friction_to_bore_fraction),
        w_theta_(theta_weights(ring_nodes, cfg.sapphire.mesh_n_theta)),
        g_(static_cast<std::size_t>(n_theta_)),
        zint_(static_cast<std::size_t>(n_z_) + 1) {}

  [[nodiscard]] std::size_t node_count() const {
    return static_cast<std::size_t>(n_theta_) * (static_cast<std::size_t>(n_z_) + 1);
  }

  /// Adds weight × the flux (W/m²) of the ring band with top edge at bore z `ring_z_m` and
  /// per-node power `power_W_per_m` (n_ring values) to `q`.
  void add_band(double ring_z_m, const double* power_W_per_m, double weight, std::vector<double>& q,
                const std::string& where) {
    const double c0 = ring_z_m - top_end_z_m_;
    const double c1 = c0 + width_m_;
    const double slack = kBandTol * length_m_;
    if (!(c0 >= -slack && c1 <= length_m_ + slack)) {
      fail(where + ": ring band z = " + num(ring_z_m) + " … " + num(ring_z_m + width_m_) +
           " m (bore z) is off the sapphire cylinder (accepted: within sapphire.top_end_z_m … "
           "top_end_z_m + length_m = " +
           num(top_end_z_m_) + " … " + num(top_end_z_m_ + length_m_) + " m)");
    }
    // Around: G_a = ∫ P N_a dφ (W/m · rad).
    for (int a = 0; a < n_theta_; ++a) {
      double s = 0.0;
      const double* row = &w_theta_[static_cast<std::size_t>(a) * n_ring_];
      for (int i = 0; i < n_ring_; ++i) s += row[i] * power_W_per_m[i];
      g_[static_cast<std::size_t>(a)] = s;
    }
    // Along: (1/b) ∫_band M_j dz (dimensionless), element by element, exact for the linear hats.
    std::fill(zint_.begin(), zint_.end(), 0.0);
    const double lo = std::clamp(c0, 0.0, length_m_);
    const double hi = std::clamp(c1, 0.0, length_m_);
    const int e_first = std::clamp(static_cast<int>(std::floor(lo / dz_m_)), 0, n_z_ - 1);
    const int e_last = std::clamp(static_cast<int>(std::floor(hi / dz_m_)), 0, n_z_ - 1);
    for (int e = e_first; e <= e_last; ++e) {
      const double z0 = e * dz_m_;
      const double u = std::max(lo, z0);
      const double v = std::min(hi, z0 + dz_m_);
      if (!(v > u)) continue;
      const double tm = (0.5 * (u + v) - z0) / dz_m_;  // linear hats: midpoint value × length
      zint_[static_cast<std::size_t>(e)] += (v - u) * (1.0 - tm) / width_m_;
      zint_[static_cast<std::size_t>(e) + 1] += (v - u) * tm / width_m_;
    }
    // q_aj = split · G_a · zint_j / (∫N_a dφ · ∫M_j dz): the lumped areas' R cancels the
    // source's R (P is per unit circumference, the surface element R dφ dz).
    const double d_theta = kTwoPi / n_theta_;
    for (int j = 0; j <= n_z_; ++j) {
      const double zi = zint_[static_cast<std::size_t>(j)];
      if (zi == 0.0) continue;
      const double m_area = (j == 0 || j == n_z_) ? 0.5 * dz_m_ : dz_m_;
      const double f = weight * split_ * zi / (d_theta * m_area);
      for (int a = 0; a < n_theta_; ++a) {
        q[static_cast<std::size_t>(j) * n_theta_ + a] += f * g_[static_cast<std::size_t>(a)];
      }
    }
  }

 private:
  int n_ring_;
  int n_theta_;
  int n_z_;
  double length_m_;
  double dz_m_;
  double top_end_z_m_;
  double width_m_;
  double split_;
  std::vector<double> w_theta_;
  std::vector<double> g_;
  std::vector<double> zint_;
};

// P_si = |f_si|·|U_s| (W/m) for the ring nodes at step s.
void step_power(const CycleResult& res, int step, std::vector<double>& p) {
  const auto n = static_cast<std::size_t>(res.nodes);
  p.resize(n);
  const double u = std::abs(res.ring_velocity_m_per_s[static_cast<std::size_t>(step)]);
  const double* f = &res.friction_N_per_m[static_cast<std::size_t>(step) * n];
  for (std::size_t i = 0; i < n; ++i) p[i] = std::abs(f[i]) * u;
}

// Σ_i P_si·R·2π/nodes (W), unchecked.
double step_total_power_W(const CycleResult& res, double bore_m, int step) {
  const auto n = static_cast<std::size_t>(res.nodes);
  const double u = std::abs(res.ring_velocity_m_per_s[static_cast<std::size_t>(step)]);
  const double* f = &res.friction_N_per_m[static_cast<std::size_t>(step) * n];
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += std::abs(f[i]) * u;
  return sum * 0.5 * bore_m * kTwoPi / res.nodes;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
double hohenberg_htc_W_per_m2K(double volume_m3, double pressure_Pa, double gas_temperature_K,
                               double mean_piston_speed_m_per_s) {
  require_positive(volume_m3, "hohenberg: volume_m3", "m³");
  require_positive(pressure_Pa, "hohenberg: pressure_Pa", "Pa");
  require_positive(gas_temperature_K, "hohenberg: gas_temperature_K", "K");
  require_non_negative(mean_piston_speed_m_per_s, "hohenberg: mean_piston_speed_m_per_s", "m/s");
  const double p_bar = pressure_Pa / kPa_per_bar;
  return kHohenbergC1 * std::pow(volume_m3, kHohenbergVolumeExp) * std::pow(p_bar, kPressureExp) *
         std::pow(gas_temperature_K, kHohenbergTempExp) *
         std::pow(mean_piston_speed_m_per_s + kHohenbergC2_m_per_s, kVelocityExp);
}

double woschni_htc_W_per_m2K(double bore_m, double pressure_Pa, double gas_temperature_K,
                             double gas_velocity_m_per_s) {
  require_positive(bore_m, "woschni: bore_m", "m");
  require_positive(pressure_Pa, "woschni: pressure_Pa", "Pa");
  require_positive(gas_temperature_K, "woschni: gas_temperature_K", "K");
  require_non_negative(gas_velocity_m_per_s, "woschni: gas_velocity_m_per_s", "m/s");
  const double p_kPa = pressure_Pa / kPa_per_kPa;
  return kWoschniC * std::pow(bore_m, kWoschniBoreExp) * std::pow(p_kPa, kPressureExp) *
         std::pow(gas_temperature_K, kWoschniTempExp) *
         std::pow(gas_velocity_m_per_s, kVelocityExp);
}

double woschni_c1(double crank_deg) {
  if (!std::isfinite(crank_deg)) {
    fail("woschni_c1: crank_deg = " + num(crank_deg) + " deg (accepted: finite)");
  }
  const double th = wrap_cycle_deg(crank_deg);
  return th >= kIntakeClose_deg && th < kExhaustOpen_deg ? kWoschniC1Closed : kWoschniC1Exchange;
}

double mean_piston_speed_m_per_s(const models::EngineConfig& cfg) {
  return 2.0 * models::stroke_m(crank(cfg)) * cfg.operating.speed_rpm / 60.0;
}

double cylinder_volume_m3(const models::EngineConfig& cfg, double crank_deg) {
  const auto g = crank(cfg);
  const double area = 0.25 * std::numbers::pi * cfg.geometry.bore_m * cfg.geometry.bore_m;
  const double v_c = area * models::stroke_m(g) / (cfg.geometry.compression_ratio - 1.0);
  return v_c + area * models::piston_motion(g, crank_deg, 0.0).position_m;
}

GasState gas_state(const models::EngineConfig& cfg, double crank_deg) {
  require_valid(cfg, false);
  if (!std::isfinite(crank_deg)) {
    fail("gas_state: crank_deg = " + num(crank_deg) + " deg (accepted: finite)");
  }
  return state_at(cfg, charge(cfg), mean_piston_speed_m_per_s(cfg), crank_deg);
}

CylinderGeometry sapphire_geometry(const models::EngineConfig& cfg) {
  require_valid(cfg, true);
  const auto& s = cfg.sapphire;
  return {0.5 * cfg.geometry.bore_m,
          s.outer_radius_m(cfg.geometry.bore_m),
          s.length_m,
          s.mesh_n_theta,
          s.mesh_n_z,
          s.mesh_n_r};
}

GasSideCycle gas_side_cycle(const models::EngineConfig& cfg, int samples) {
  require_valid(cfg, true);
  if (samples < kMinSamples) {
    fail("gas_side_cycle: samples = " + std::to_string(samples) + " (accepted: ≥ " +
         std::to_string(kMinSamples) + ")");
  }
  const auto& s = cfg.sapphire;
  const auto g = crank(cfg);
  const Charge ch = charge(cfg);
  const double c_m = mean_piston_speed_m_per_s(cfg);
  const int nz1 = s.mesh_n_z + 1;
  const double dz = s.length_m / s.mesh_n_z;
  // Per axial node: ∫_exposed h, ∫_exposed h·T and the exposed count.
  std::vector<double> sum_h(static_cast<std::size_t>(nz1), 0.0), sum_ht(sum_h), count(sum_h);
  double all_h = 0.0, all_ht = 0.0, h_max = 0.0;
  const double d_deg = kCycle_deg / samples;
  for (int k = 0; k < samples; ++k) {
    const double th = (k + 0.5) * d_deg;
    const GasState st = state_at(cfg, ch, c_m, th);
    const double h = st.htc_W_per_m2K;
    all_h += h;
    all_ht += h * st.temperature_K;
    h_max = std::max(h_max, h);
    const double ring_top_z =
        cfg.geometry.top_ring_tdc_z_m + models::piston_motion(g, th, 0.0).position_m;
    for (int j = 0; j < nz1; ++j) {
      const double bore_z = s.top_end_z_m + j * dz;
      if (bore_z < ring_top_z) {
        sum_h[static_cast<std::size_t>(j)] += h;
        sum_ht[static_cast<std::size_t>(j)] += h * st.temperature_K;
        count[static_cast<std::size_t>(j)] += 1.0;
      }
    }
  }
  GasSideCycle out;
  out.samples = samples;
  out.mean_piston_speed_m_per_s = c_m;
  out.trapped_mass_kg = ch.trapped_mass_kg;
  out.htc_mean_W_per_m2K = all_h / samples;
  out.gas_temperature_K = all_ht / all_h;
  out.htc_max_W_per_m2K = h_max;
  const auto nodes = static_cast<std::size_t>(s.mesh_n_theta) * static_cast<std::size_t>(nz1);
  out.htc_node_W_per_m2K.resize(nodes);
  out.gas_temperature_node_K.resize(nodes);
  out.exposed_fraction_node.resize(nodes);
  for (int j = 0; j < nz1; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const double h = sum_h[jj] / samples;
    const double t = sum_h[jj] > 0.0 ? sum_ht[jj] / sum_h[jj] : out.gas_temperature_K;
    const double frac = count[jj] / samples;
    for (int a = 0; a < s.mesh_n_theta; ++a) {
      const std::size_t q =
          jj * static_cast<std::size_t>(s.mesh_n_theta) + static_cast<std::size_t>(a);
      out.htc_node_W_per_m2K[q] = h;
      out.gas_temperature_node_K[q] = t;
      out.exposed_fraction_node[q] = frac;
    }
  }
  return out;
}

double ring_friction_power_W(const CycleResult& res, double bore_m, int step) {
  check_cycle(res);
  check_step(res, step);
  require_positive(bore_m, "ring_friction_power_W: bore_m", "m");
  return step_total_power_W(res, bore_m, step);
}

double cycle_mean_friction_power_W(const CycleResult& res, double bore_m) {
  check_cycle(res);
  require_positive(bore_m, "cycle_mean_friction_power_W: bore_m", "m");
  double sum = 0.0;
  for (int s = 0; s < res.steps; ++s) sum += step_total_power_W(res, bore_m, s);
  return sum / res.steps;
}

std::vector<double> friction_flux_at_step(const models::EngineConfig& cfg, const CycleResult& res,
                                          int step) {
  require_valid(cfg, true);
  check_cycle(res);
  check_step(res, step);
  BoreProjector proj(cfg, res.nodes);
  std::vector<double> q(proj.node_count(), 0.0);
  std::vector<double> p;
  step_power(res, step, p);
  proj.add_band(res.ring_z_m[static_cast<std::size_t>(step)], p.data(), 1.0, q,
                "friction_flux_at_step: step " + std::to_string(step));
  return q;
}

std::vector<double> friction_flux_at_crank(const models::EngineConfig& cfg, const CycleResult& res,
                                           double crank_deg) {
  require_valid(cfg, true);
  check_cycle(res);
  if (!std::isfinite(crank_deg)) {
    fail("friction_flux_at_crank: crank_deg = " + num(crank_deg) + " deg (accepted: finite)");
  }
  const double step_deg = res.crank_step_deg;
  if (!(std::isfinite(step_deg) && step_deg > 0.0 &&
        std::abs(step_deg * res.steps - kCycle_deg) <= 1e-9 * kCycle_deg)) {
    fail("friction_flux_at_crank: CycleResult.crank_step_deg = " + num(step_deg) + " deg with " +
         std::to_string(res.steps) + " steps (accepted: steps × crank_step_deg = 720 deg)");
  }
  if (res.crank_deg.size() != static_cast<std::size_t>(res.steps) ||
      !std::isfinite(res.crank_deg.front())) {
    fail("friction_flux_at_crank: CycleResult.crank_deg has " +
         std::to_string(res.crank_deg.size()) + " values (accepted: " + std::to_string(res.steps) +
         ", finite)");
  }
  const double x = wrap_cycle_deg(crank_deg - res.crank_deg.front()) / step_deg;
  const int s0 = std::min(static_cast<int>(std::floor(x)), res.steps - 1);
  const double t = std::clamp(x - s0, 0.0, 1.0);
  const int s1 = (s0 + 1) % res.steps;
  std::vector<double> p0, p1;
  step_power(res, s0, p0);
  step_power(res, s1, p1);
  for (std::size_t i = 0; i < p0.size(); ++i) p0[i] = (1.0 - t) * p0[i] + t * p1[i];
  const double z = (1.0 - t) * res.ring_z_m[static_cast<std::size_t>(s0)] +
                   t * res.ring_z_m[static_cast<std::size_t>(s1)];
  BoreProjector proj(cfg, res.nodes);
  std::vector<double> q(proj.node_count(), 0.0);
  proj.add_band(z, p0.data(), 1.0, q, "friction_flux_at_crank: crank " + num(crank_deg) + " deg");
  return q;
}

std::vector<double> friction_flux_cycle_mean(const models::EngineConfig& cfg,
                                             const CycleResult& res) {
  require_valid(cfg, true);
  check_cycle(res);
  BoreProjector proj(cfg, res.nodes);
  std::vector<double> q(proj.node_count(), 0.0);
  std::vector<double> p;
  const double weight = 1.0 / res.steps;
  for (int s = 0; s < res.steps; ++s) {
    step_power(res, s, p);
    proj.add_band(res.ring_z_m[static_cast<std::size_t>(s)], p.data(), weight, q,
                  "friction_flux_cycle_mean: step " + std::to_string(s));
  }
  return q;
}

ThermalBcs sapphire_thermal_bcs(const models::EngineConfig& cfg, const GasSideCycle& gas,
                                const std::vector<double>& friction_flux_W_per_m2) {
  const CylinderGeometry geo = sapphire_geometry(cfg);  // validates cfg
  const auto nodes =
      static_cast<std::size_t>(geo.n_theta) * (static_cast<std::size_t>(geo.n_z) + 1);
  const auto size_is = [nodes](const std::vector<double>& v, const char* name, bool may_be_empty) {
    if (v.size() != nodes && !(may_be_empty && v.empty())) {
      fail(std::string("sapphire_thermal_bcs: ") + name + " has " + std::to_string(v.size()) +
           " values (accepted: " + (may_be_empty ? "none or " : "") + std::to_string(nodes) +
           ", one per bore node of the config's mesh)");
    }
  };
  size_is(gas.htc_node_W_per_m2K, "gas.htc_node_W_per_m2K", false);
  size_is(gas.gas_temperature_node_K, "gas.gas_temperature_node_K", false);
  size_is(friction_flux_W_per_m2, "friction_flux_W_per_m2", true);
  require_positive(gas.gas_temperature_K, "sapphire_thermal_bcs: gas.gas_temperature_K", "K");
  const auto& s = cfg.sapphire;
  ThermalBcs b;
  b.inner.convection = {0.0, gas.gas_temperature_K};
  b.inner.h_node_W_per_m2K = gas.htc_node_W_per_m2K;
  b.inner.flux_node_W_per_m2.assign(nodes, 0.0);
  for (std::size_t q = 0; q < nodes; ++q) {
    const double h = gas.htc_node_W_per_m2K[q];
    const double t = gas.gas_temperature_node_K[q];
    if (!(std::isfinite(h) && h >= 0.0 && std::isfinite(t))) {
      fail("sapphire_thermal_bcs: gas node " + std::to_string(q) + ": h = " + num(h) +
           " W/(m²·K), T = " + num(t) + " K (accepted: h finite ≥ 0, T finite)");
    }
    const double friction = friction_flux_W_per_m2.empty() ? 0.0 : friction_flux_W_per_m2[q];
    b.inner.flux_node_W_per_m2[q] = friction + h * (t - gas.gas_temperature_K);
  }
  b.outer = {s.outer_htc_W_per_m2K, s.outer_ambient_K};
  b.end_z0 = {s.top_end_htc_W_per_m2K, s.top_end_temperature_K};
  b.end_zL = {s.bottom_end_htc_W_per_m2K, s.bottom_end_temperature_K};
  return b;
}

}  // namespace ringguard::offline
