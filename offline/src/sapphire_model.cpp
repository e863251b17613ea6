#include "ringguard/offline/sapphire_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ringguard/models/kinematics.hpp"
#include "ringguard/offline/h5_writer.hpp"

namespace ringguard::offline {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::size_t sz(int i) { return static_cast<std::size_t>(i); }

// Tributary weight along z of bore row j (end rows half).
double row_weight(const CylinderGeometry& g, int j) { return (j == 0 || j == g.n_z) ? 0.5 : 1.0; }

}  // namespace

StressOutputMap cylinder_stress_outputs(const CylinderThermalFe& fe,
                                        const CylinderThermalStress& stress,
                                        const std::vector<StressPoint>& points) {
  const CylinderGeometry& g = fe.geometry();
  const CylinderGeometry& s = stress.geometry();
  if (g.n_theta != s.n_theta || g.n_z != s.n_z || g.n_r != s.n_r ||
      g.inner_radius_m != s.inner_radius_m || g.outer_radius_m != s.outer_radius_m ||
      g.length_m != s.length_m) {
    fail(
        "cylinder_stress_outputs: the stress FE's geometry differs from the thermal FE's "
        "(accepted: the same radii, length and mesh)");
  }
  StressOutputMap map;
  map.point_count = static_cast<int>(points.size());
  std::vector<int> surface_index;  // j_z·n_theta + i_theta per point
  for (const StressPoint& p : points) {
    if (p.i_theta < 0 || p.i_theta >= g.n_theta || p.j_z < 0 || p.j_z > g.n_z) {
      fail("cylinder_stress_outputs: point (i_theta = " + std::to_string(p.i_theta) +
           ", j_z = " + std::to_string(p.j_z) + ") is off the mesh (accepted: 0 ≤ i_theta < " +
           std::to_string(g.n_theta) + ", 0 ≤ j_z ≤ " + std::to_string(g.n_z) + ")");
    }
    map.temperature_node.push_back(fe.node_index(p.i_theta, p.j_z, p.outer_surface ? g.n_r : 0));
    surface_index.push_back(p.j_z * g.n_theta + p.i_theta);
    char name[64];
    std::snprintf(
        name, sizeof name, "%s_th%03d_z%03dmm", p.outer_surface ? "outer" : "bore",
        static_cast<int>(std::lround(fe.node_theta_rad(p.i_theta) * 180.0 / std::numbers::pi)),
        static_cast<int>(std::lround(fe.node_z_m(p.j_z) * 1e3)));
    map.names.emplace_back(name);
  }
  std::vector<bool> outer;
  for (const StressPoint& p : points) outer.push_back(p.outer_surface);
  map.stress_Pa = [stress, surface_index, outer](const Eigen::VectorXd& temps_K) {
    const ThermalStressField f = stress.solve(temps_K);
    Eigen::VectorXd out(3 * static_cast<Eigen::Index>(surface_index.size()));
    for (std::size_t k = 0; k < surface_index.size(); ++k) {
      const SurfaceStresses& surf = outer[k] ? f.outer : f.inner;
      const auto q = sz(surface_index[k]);
      out.segment(3 * static_cast<Eigen::Index>(k), 3) << surf.hoop_Pa[q], surf.axial_Pa[q],
          surf.shear_theta_z_Pa[q];
    }
    return out;
  };
  return map;
}

std::vector<StressPoint> wall_pair_stress_points(const CylinderThermalFe& fe,
                                                 const ThermalRomOutputs& outputs) {
  const CylinderGeometry& g = fe.geometry();
  const int per_layer = g.n_theta * (g.n_z + 1);
  std::vector<StressPoint> bore, outer;
  for (int node : outputs.wall_inner_nodes) {
    if (node < 0 || node >= per_layer) {
      fail("wall_pair_stress_points: wall_inner_nodes holds " + std::to_string(node) +
           ", not a bore node (accepted: 0 … " + std::to_string(per_layer - 1) + ")");
    }
    const int i = node % g.n_theta, j = node / g.n_theta;
    bore.push_back({i, j, false});
    outer.push_back({i, j, true});
  }
  bore.insert(bore.end(), outer.begin(), outer.end());
  return bore;
}

Eigen::VectorXd zone_mean_flux_W_per_m2(const CylinderThermalFe& fe,
                                        const std::vector<int>& bore_zone_of_node, int zone_count,
                                        const std::vector<double>& flux_node_W_per_m2) {
  const CylinderGeometry& g = fe.geometry();
  const auto nodes = sz(g.n_theta * (g.n_z + 1));
  if (bore_zone_of_node.size() != nodes || flux_node_W_per_m2.size() != nodes) {
    fail("zone_mean_flux_W_per_m2: " + std::to_string(bore_zone_of_node.size()) + " zone and " +
         std::to_string(flux_node_W_per_m2.size()) +
         " flux values (accepted: " + std::to_string(nodes) + " each, one per bore node)");
  }
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(zone_count), weight = sum;
  for (int j = 0; j <= g.n_z; ++j) {
    for (int i = 0; i < g.n_theta; ++i) {
      const auto q = sz(j * g.n_theta + i);
      const int z = bore_zone_of_node[q];
      if (z < 0) continue;
      if (z >= zone_count) fail("zone_mean_flux_W_per_m2: zone index out of range");
      sum[z] += row_weight(g, j) * flux_node_W_per_m2[q];
      weight[z] += row_weight(g, j);
    }
  }
  for (int z = 0; z < zone_count; ++z) {
    if (!(weight[z] > 0.0))
      fail("zone_mean_flux_W_per_m2: zone " + std::to_string(z) + " is empty");
  }
  return sum.cwiseQuotient(weight);
}

SapphireModelSetup sapphire_model_setup(const models::EngineConfig& cfg, const GasSideCycle& gas,
                                        const SapphireModelOptions& options) {
  SapphireModelSetup s;
  s.geometry = sapphire_geometry(cfg);  // validates cfg
  s.bcs = sapphire_thermal_bcs(cfg, gas, {});
  s.gas_flux_W_per_m2 = s.bcs.inner.flux_node_W_per_m2;
  s.zones = options.zones;
  if (options.zones_on_ring_band && !(s.zones.z_max_m > s.zones.z_min_m)) {
    // Friction heat lands only where the ring runs: the rows span its swept band (mesh z).
    const models::CrankGeometry crank{cfg.geometry.crank_radius_m(), cfg.geometry.conrod_m,
                                      cfg.geometry.pin_offset_m};
    const double top = cfg.geometry.top_ring_tdc_z_m - cfg.sapphire.top_end_z_m;
    s.zones.z_min_m = top;
    s.zones.z_max_m = top + models::stroke_m(crank) + cfg.ring.axial_width_m;
  }
  // The gas side's axial variation as the pattern input (a motored engine's T̄(z) is not
  // uniform: low positions see the gas only around BDC, when it is cool).
  s.zones.pattern_W_per_m2 = s.gas_flux_W_per_m2;
  if (pattern_scale_W_per_m2(s.zones) == 0.0) s.zones.pattern_W_per_m2.clear();
  s.grid_stride = options.grid_stride;
  s.wall_stride = options.wall_stride;
  const auto& sc = cfg.sapphire;
  s.camera = CameraLayout{sc.ir_zones_around, sc.ir_zones_axial, 0.0, 0.0, 0.0, 0.0, false};
  s.rom = options.rom;
  s.rom.camera_sigma_K = std::max(sc.ir_noise_K, 0.05);  // 0 would make the gain singular
  s.rom.stress_drop_tolerance = options.stress_drop_tolerance;
  s.reference_at_design = options.reference_at_design;
  s.stress_material.youngs_modulus_Pa = cfg.bore.youngs_modulus_Pa;
  s.stress_material.poisson_ratio = cfg.bore.poisson_ratio;
  s.stress_material.expansion_per_K = options.expansion_per_K;
  s.stress_material.strength_temps_K = sc.tensile_strength_Pa.x;
  s.stress_material.strength_Pa = sc.tensile_strength_Pa.y;
  s.stress_material.safety_factor = sc.safety_factor;
  s.stress_options.ends = options.stress_ends;
  // Limits: the config's, with its strength table (held at the end values online, as the
  // config's Table1D is; a one-point table becomes a flat two-point one).
  s.limits.limits.surface_temp_limit_K = sc.surface_temperature_limit_K;
  s.limits.limits.wall_dT_limit_K = sc.through_wall_delta_limit_K;
  s.limits.limits.heating_rate_limit_K_per_s = sc.heating_rate_limit_K_per_s;
  s.limits.limits.safety_factor = sc.safety_factor;
  s.limits.strength_temps_K = sc.tensile_strength_Pa.x;
  s.limits.strength_Pa = sc.tensile_strength_Pa.y;
  if (s.limits.strength_temps_K.size() == 1) {
    s.limits.strength_temps_K.push_back(s.limits.strength_temps_K.front() + 1.0);
    s.limits.strength_Pa.push_back(s.limits.strength_Pa.front());
  }
  return s;
}

SapphireModel build_sapphire_model(SapphireModelSetup setup,
                                   const std::function<void(const std::string&)>& progress) {
  const auto say = [&progress](const std::string& what) {
    if (progress) progress(what);
  };
  const auto t0 = Clock::now();
  SapphireModel m;
  m.setup = std::move(setup);
  const SapphireModelSetup& s = m.setup;
  ThermalSolverOptions fe_opt;
  fe_opt.picard_tolerance_K = 1e-6;
  m.fe = std::make_unique<CylinderThermalFe>(s.geometry, sapphire_material(), s.bcs, fe_opt);
  say("stress FE: assembling and factorising");
  m.stress =
      std::make_unique<CylinderThermalStress>(s.geometry, s.stress_material, s.stress_options);
  m.outputs = bore_monitoring_outputs(*m.fe, 0.0, 0.0, s.grid_stride, s.wall_stride, s.camera);
  m.outputs.stress =
      cylinder_stress_outputs(*m.fe, *m.stress, wall_pair_stress_points(*m.fe, m.outputs));
  m.zone_of_node = bore_zone_map(*m.fe, s.zones);
  // The films linearised about the design point's wall: the mean temperature of each
  // surface in the FE steady state of the gas side alone.
  say("design-point steady state (FE)");
  ThermalRomOptions rom_opt = s.rom;
  {
    ThermalSolveReport rep;
    m.design_steady_K = m.fe->solve_steady(
        Eigen::VectorXd::Constant(m.fe->node_count(), s.rom.reference_temp_K), &rep);
    if (!rep.converged) throw std::runtime_error("sapphire model: steady state did not converge");
    const Eigen::VectorXd& t = m.design_steady_K;
    const CylinderGeometry& g = s.geometry;
    double inner = 0.0, outer = 0.0, w_io = 0.0, end0 = 0.0, endl = 0.0;
    for (int j = 0; j <= g.n_z; ++j) {
      for (int i = 0; i < g.n_theta; ++i) {
        inner += row_weight(g, j) * t[m.fe->node_index(i, j, 0)];
        outer += row_weight(g, j) * t[m.fe->node_index(i, j, g.n_r)];
        w_io += row_weight(g, j);
      }
    }
    for (int k = 0; k <= g.n_r; ++k) {
      for (int i = 0; i < g.n_theta; ++i) {
        end0 += t[m.fe->node_index(i, 0, k)];
        endl += t[m.fe->node_index(i, g.n_z, k)];
      }
    }
    const double n_end = static_cast<double>((g.n_r + 1) * g.n_theta);
    rom_opt.film_wall_temp_K = {inner / w_io, outer / w_io, end0 / n_end, endl / n_end};
    if (s.reference_at_design) rom_opt.reference_temp_K = inner / w_io;
  }
  m.setup.rom = rom_opt;
  say("reduced model: Krylov, balancing, order, Kalman gain");
  m.rom = build_thermal_rom(*m.fe, s.zones, m.outputs, rom_opt);
  m.online = std::make_unique<ThermalRomOnline>(m.rom, s.limits);
  // Inputs of the gas side alone: zero on the zones, the scale on the pattern input.
  m.gas_zone_flux_W_per_m2 = Eigen::VectorXd::Zero(m.rom.zone_count);
  if (!s.zones.pattern_W_per_m2.empty()) {
    m.gas_zone_flux_W_per_m2[m.rom.zone_count - 1] = pattern_scale_W_per_m2(s.zones);
  }
  m.build_s = seconds_since(t0);
  return m;
}

namespace {

// The risk criteria of models/sapphire_risk.hpp evaluated on an FE field: surface temperature
// on the monitoring grid, stress at the points (strength held at the table's ends, as
// online), through-wall ΔT at the pairs, heating rate by the backward difference `prev`.
struct FeRisk {
  double index{0.0};
  int criterion{static_cast<int>(models::RiskCriterion::kNone)};
};

FeRisk fe_risk(const SapphireModel& m, const Eigen::VectorXd& t, const Eigen::VectorXd& stress,
               const Eigen::VectorXd* prev, double interval_s) {
  const auto& l = m.setup.limits.limits;
  FeRisk r;
  const auto take = [&r](double ratio, models::RiskCriterion c) {
    if (ratio > r.index || r.criterion == static_cast<int>(models::RiskCriterion::kNone)) {
      r.index = ratio;
      r.criterion = static_cast<int>(c);
    }
  };
  for (int node : m.outputs.surface_nodes) {
    take((t[node] - l.temp_ratio_base_K) / (l.surface_temp_limit_K - l.temp_ratio_base_K),
         models::RiskCriterion::kSurfaceTemperature);
    if (prev != nullptr) {
      take(std::abs(t[node] - (*prev)[node]) / interval_s / l.heating_rate_limit_K_per_s,
           models::RiskCriterion::kHeatingRate);
    }
  }
  for (std::size_t w = 0; w < m.outputs.wall_inner_nodes.size(); ++w) {
    take(std::abs(t[m.outputs.wall_inner_nodes[w]] - t[m.outputs.wall_outer_nodes[w]]) /
             l.wall_dT_limit_K,
         models::RiskCriterion::kWallTemperatureDifference);
  }
  // Held at the table's ends, as online and as the configuration's Table1D.
  const models::Table1D strength{m.setup.limits.strength_temps_K, m.setup.limits.strength_Pa};
  for (int p = 0; p < m.outputs.stress.point_count; ++p) {
    const double s1 = surface_max_principal_Pa(stress[3 * p], stress[3 * p + 1], stress[3 * p + 2]);
    const double allow = strength.at(t[m.outputs.stress.temperature_node[sz(p)]]) / l.safety_factor;
    take(std::max(s1, 0.0) / allow, models::RiskCriterion::kThermalStress);
  }
  return r;
}

double max_principal(const Eigen::VectorXd& stress) {
  double best = 0.0;
  for (Eigen::Index p = 0; 3 * p + 2 < stress.size(); ++p) {
    best = std::max(best,
                    surface_max_principal_Pa(stress[3 * p], stress[3 * p + 1], stress[3 * p + 2]));
  }
  return best;
}

std::vector<double> surface_layer(const CylinderThermalFe& fe, const Eigen::VectorXd& t,
                                  bool outer) {
  const CylinderGeometry& g = fe.geometry();
  std::vector<double> out;
  out.reserve(sz(g.n_theta * (g.n_z + 1)));
  for (int j = 0; j <= g.n_z; ++j) {
    for (int i = 0; i < g.n_theta; ++i) out.push_back(t[fe.node_index(i, j, outer ? g.n_r : 0)]);
  }
  return out;
}

}  // namespace

void check_thermal_scenario(const models::EngineConfig& cfg, double rom_step_s,
                            const ThermalScenarioOptions& o) {
  if (!(std::isfinite(o.duration_s) && o.duration_s > 0.0)) {
    fail("thermal scenario: duration_s = " + num(o.duration_s) + " (accepted: finite > 0 s)");
  }
  if (!(std::isfinite(o.friction_scale) && o.friction_scale >= 0.0)) {
    fail("thermal scenario: friction_scale = " + num(o.friction_scale) + " (accepted: finite ≥ 0)");
  }
  const double dt = cfg.sapphire.thermal_time_step_s;
  const double steps_per_out_d = o.output_interval_s / dt;
  const int steps_per_out = static_cast<int>(std::lround(steps_per_out_d));
  if (!(std::isfinite(o.output_interval_s) && o.output_interval_s > 0.0) || steps_per_out < 1 ||
      std::abs(steps_per_out_d - steps_per_out) > 1e-9 * steps_per_out_d) {
    fail("thermal scenario: output_interval_s = " + num(o.output_interval_s) +
         " (accepted: a whole number ≥ 1 of sapphire.thermal_time_step_s = " + num(dt) + " s)");
  }
  const int outputs_n = static_cast<int>(std::lround(o.duration_s / o.output_interval_s));
  if (outputs_n < 1 ||
      std::abs(outputs_n * o.output_interval_s - o.duration_s) > 1e-9 * o.duration_s) {
    fail("thermal scenario: duration_s = " + num(o.duration_s) +
         " (accepted: a whole number ≥ 1 of output_interval_s = " + num(o.output_interval_s) +
         " s)");
  }
  const double rom_steps_d = o.output_interval_s / rom_step_s;
  const int rom_steps = static_cast<int>(std::lround(rom_steps_d));
  if (rom_steps < 1 || std::abs(rom_steps_d - rom_steps) > 1e-9 * rom_steps_d) {
    fail("thermal scenario: output_interval_s = " + num(o.output_interval_s) +
         " (accepted: a whole number of the reduced model's step " + num(rom_step_s) + " s)");
  }
}

ThermalScenarioResult run_thermal_scenario(const models::EngineConfig& cfg,
                                           const CycleResult& cycle, const SapphireModel& m,
                                           const ThermalScenarioOptions& o,
                                           const std::function<void(int, int)>& progress) {
  check_thermal_scenario(cfg, m.rom.step_s, o);
  const double dt = cfg.sapphire.thermal_time_step_s;
  const int steps_per_out = static_cast<int>(std::lround(o.output_interval_s / dt));
  const int outputs_n = static_cast<int>(std::lround(o.duration_s / o.output_interval_s));
  const int rom_steps = static_cast<int>(std::lround(o.output_interval_s / m.rom.step_s));

  ThermalScenarioResult r;
  const CylinderGeometry& g = m.fe->geometry();
  const auto bore_nodes = sz(g.n_theta * (g.n_z + 1));
  // Loads.
  r.gas_flux_W_per_m2 = m.setup.gas_flux_W_per_m2;
  r.friction_flux_W_per_m2 = friction_flux_cycle_mean(cfg, cycle);
  for (double& q : r.friction_flux_W_per_m2) q *= o.friction_scale;
  r.friction_power_W = o.friction_scale * cfg.sapphire.friction_to_bore_fraction *
                       cycle_mean_friction_power_W(cycle, cfg.geometry.bore_m);
  ThermalBcs gas_only = m.setup.bcs, heated = m.setup.bcs;
  for (std::size_t q = 0; q < bore_nodes; ++q) {
    heated.inner.flux_node_W_per_m2[q] += r.friction_flux_W_per_m2[q];
  }
  const Eigen::VectorXd u_gas = m.gas_zone_flux_W_per_m2;
  const int n_grid = m.setup.zones.n_theta * m.setup.zones.n_z;
  Eigen::VectorXd u_heated = u_gas;
  u_heated.head(n_grid) +=
      zone_mean_flux_W_per_m2(*m.fe, m.zone_of_node, n_grid, r.friction_flux_W_per_m2);

  // FE truth.
  auto t_fe = Clock::now();
  CylinderThermalFe fe = *m.fe;
  fe.set_bcs(gas_only);
  const Eigen::VectorXd& start = m.design_steady_K;  // the gas side alone, as built
  {
    const SurfaceHeatFlows hf = fe.heat_flows(start);
    r.gas_heat_in_W = hf.flux_in_W - hf.convection_out_inner_W;  // ∫ h̄(z)(T̄(z) − T) dA
  }
  fe.set_bcs(heated);
  const int total_steps = outputs_n * steps_per_out * (o.richardson ? 4 : 2);
  std::vector<Eigen::VectorXd> zoned_fields;
  int done = 0;
  std::vector<Eigen::VectorXd> coarse, fine;
  const auto march = [&](int sub, std::vector<Eigen::VectorXd>& out) {
    Eigen::VectorXd t = start;
    out.push_back(t);
    for (int k = 0; k < outputs_n; ++k) {
      for (int s = 0; s < steps_per_out * sub; ++s) {
        ThermalSolveReport sr;
        t = fe.step(t, dt / sub, &sr);
        if (!sr.converged) {
          throw std::runtime_error("thermal scenario: FE step did not converge (Picard change " +
                                   num(sr.last_change_K) + " K)");
        }
        ++r.fe_steps;
        if (progress) progress(++done, total_steps);
      }
      out.push_back(t);
    }
  };
  march(1, coarse);
  if (o.richardson) march(2, fine);
  std::vector<Eigen::VectorXd> truth = coarse;
  r.richardson_change_K.assign(sz(outputs_n + 1), 0.0);
  if (o.richardson) {
    for (std::size_t k = 0; k < truth.size(); ++k) {
      truth[k] = 2.0 * fine[k] - coarse[k];
      r.richardson_change_K[k] = (truth[k] - fine[k]).cwiseAbs().maxCoeff();
    }
  }
  // The FE again with the reduced model's own input — the friction heat as zone means —
  // at the configured step: separates the zones' projection of the load from the
  // reduction error.
  {
    ThermalBcs zoned = gas_only;
    const Eigen::VectorXd u_fric = u_heated.head(n_grid) - u_gas.head(n_grid);
    for (std::size_t q = 0; q < bore_nodes; ++q) {
      const int z = m.zone_of_node[q];
      if (z >= 0 && z < n_grid) zoned.inner.flux_node_W_per_m2[q] += u_fric[z];
    }
    fe.set_bcs(zoned);
    r.zone_projection_K.assign(sz(outputs_n + 1), 0.0);
    march(1, zoned_fields);
  }
  r.fe_s = seconds_since(t_fe);

  // Reduced model, online kernel.
  const auto t_rom = Clock::now();
  models::SapphireRiskModel model(m.online->view());
  if (model.status() != models::SapphireStatus::kOk) {
    throw std::runtime_error(
        std::string("thermal scenario: the reduced model's view is invalid: ") +
        models::to_string(model.status()));
  }
  const Eigen::VectorXd z0 = rom_steady_state(m.rom, u_gas);
  (void)model.set_state(std::span<const double>(z0.data(), sz(static_cast<int>(z0.size()))));
  const std::vector<double> u_vec(u_heated.data(), u_heated.data() + u_heated.size());

  const auto& rom = m.rom;
  const auto surface_fe = [&rom](int out) { return rom.node_output_fe_node[sz(out)]; };
  Eigen::VectorXd prev_truth;
  std::vector<double> rom_start;  // the reduced model's own start, for its rise
  for (int k = 0; k <= outputs_n; ++k) {
    if (k > 0) {
      for (int s = 0; s < rom_steps; ++s) (void)model.step(u_vec);
    }
    const Eigen::VectorXd& tr = truth[sz(k)];
    const auto node_t = model.node_temperatures_K();
    if (k == 0) rom_start.assign(node_t.begin(), node_t.end());
    double max_fe = 0.0, max_rom = 0.0, err = 0.0;
    for (int out : rom.surface_outputs) {
      const double a = tr[surface_fe(out)], b = node_t[sz(out)];
      max_fe = std::max(max_fe, a);
      max_rom = std::max(max_rom, b);
      err = std::max(err, std::abs(a - b));
      r.peak_rise_K = std::max(r.peak_rise_K, a - truth[0][surface_fe(out)]);
      r.rom_peak_rise_K = std::max(r.rom_peak_rise_K, b - rom_start[sz(out)]);
    }
    double wall_fe = 0.0, wall_rom = 0.0, wall_err = 0.0;
    for (std::size_t w = 0; w < rom.wall_inner_outputs.size(); ++w) {
      const int a = rom.wall_inner_outputs[w], b = rom.wall_outer_outputs[w];
      const double d_fe = tr[surface_fe(a)] - tr[surface_fe(b)];
      const double d_rom = node_t[sz(a)] - node_t[sz(b)];
      wall_fe = std::max(wall_fe, std::abs(d_fe));
      wall_rom = std::max(wall_rom, std::abs(d_rom));
      wall_err = std::max(wall_err, std::abs(d_fe - d_rom));
    }
    const Eigen::VectorXd s_fe = m.outputs.stress.stress_Pa(tr);
    const auto s_rom_span = model.stresses_Pa();
    const Eigen::Map<const Eigen::VectorXd> s_rom(s_rom_span.data(),
                                                  static_cast<Eigen::Index>(s_rom_span.size()));
    const double s_err = (s_fe - s_rom).cwiseAbs().maxCoeff();
    r.peak_stress_Pa = std::max(r.peak_stress_Pa, s_fe.cwiseAbs().maxCoeff());
    const FeRisk risk = fe_risk(m, tr, s_fe, k > 0 ? &prev_truth : nullptr, o.output_interval_s);
    prev_truth = tr;

    r.time_s.push_back(k * o.output_interval_s);
    r.fe_max_bore_K.push_back(max_fe);
    r.rom_max_bore_K.push_back(max_rom);
    r.fe_max_wall_dT_K.push_back(wall_fe);
    r.rom_max_wall_dT_K.push_back(wall_rom);
    r.fe_max_principal_Pa.push_back(max_principal(s_fe));
    r.rom_max_principal_Pa.push_back(max_principal(s_rom));
    r.fe_risk_index.push_back(risk.index);
    r.fe_risk_criterion.push_back(risk.criterion);
    r.rom_risk_index.push_back(model.risk().index);
    r.rom_risk_criterion.push_back(static_cast<int>(model.risk().criterion));
    {  // zone projection: FE with zone-mean friction vs FE with the exact map, same step
      double proj = 0.0, red = 0.0;
      for (int out : rom.surface_outputs) {
        const int nd = surface_fe(out);
        proj = std::max(proj, std::abs(zoned_fields[sz(k)][nd] - coarse[sz(k)][nd]));
        red = std::max(red, std::abs(node_t[sz(out)] - zoned_fields[sz(k)][nd]));
      }
      const Eigen::VectorXd s_zoned = m.outputs.stress.stress_Pa(zoned_fields[sz(k)]);
      const double s_red = (s_zoned - s_rom).cwiseAbs().maxCoeff();
      r.stress_reduction_error_Pa.push_back(s_red);
      r.max_stress_reduction_error_Pa = std::max(r.max_stress_reduction_error_Pa, s_red);
      r.zone_projection_K[sz(k)] = proj;
      r.reduction_error_K.push_back(red);
      r.max_zone_projection_K = std::max(r.max_zone_projection_K, proj);
      r.max_reduction_error_K = std::max(r.max_reduction_error_K, red);
    }
    r.bore_error_K.push_back(err);
    r.wall_error_K.push_back(wall_err);
    r.stress_error_Pa.push_back(s_err);
    r.max_bore_error_K = std::max(r.max_bore_error_K, err);
    r.max_wall_error_K = std::max(r.max_wall_error_K, wall_err);
    r.max_stress_error_Pa = std::max(r.max_stress_error_Pa, s_err);
    if (k == 0) r.initial_max_bore_K = max_fe;
    if (k == outputs_n) {
      const auto s1 = model.principal_stresses_Pa();
      for (int p = 0; p < m.outputs.stress.point_count; ++p) {
        r.point_fe_principal_Pa.push_back(
            surface_max_principal_Pa(s_fe[3 * p], s_fe[3 * p + 1], s_fe[3 * p + 2]));
        r.point_rom_principal_Pa.push_back(std::max(s1[sz(p)], 0.0));
      }
    }
  }
  const auto zs = model.state();
  const Eigen::VectorXd z_end =
      Eigen::Map<const Eigen::VectorXd>(zs.data(), static_cast<Eigen::Index>(zs.size()));
  const Eigen::VectorXd rom_field = rom_field_K(rom, z_end);
  r.rom_s = seconds_since(t_rom);

  // End fields.
  const Eigen::VectorXd& t_end = truth.back();
  r.fe_bore_K = surface_layer(*m.fe, t_end, false);
  r.fe_outer_K = surface_layer(*m.fe, t_end, true);
  r.rom_bore_K = surface_layer(*m.fe, rom_field, false);
  r.rom_outer_K = surface_layer(*m.fe, rom_field, true);
  const ThermalStressField f = m.stress->solve(t_end);
  r.fe_bore_hoop_Pa = f.inner.hoop_Pa;
  r.fe_bore_axial_Pa = f.inner.axial_Pa;
  r.fe_outer_hoop_Pa = f.outer.hoop_Pa;
  r.fe_outer_axial_Pa = f.outer.axial_Pa;
  r.fe_bore_principal_Pa = f.inner.max_principal_Pa;
  r.fe_outer_principal_Pa = f.outer.max_principal_Pa;
  return r;
}

void write_thermal_h5(const std::string& path, const SapphireModel& m,
                      const ThermalScenarioResult& r, const ThermalScenarioOptions& o,
                      const ThermalFileInfo& info) {
  using Dims = std::vector<std::uint64_t>;
  const CylinderGeometry& g = m.fe->geometry();
  const auto nt = static_cast<std::uint64_t>(g.n_theta);
  const auto nz1 = static_cast<std::uint64_t>(g.n_z + 1);
  H5Writer w(path);
  w.attribute("/", "schema", "ringguard.thermal/1");
  w.attribute("/", "program", "ringguard thermal");
  w.attribute("/", "program_version", info.program_version);
  w.attribute("/", "config_name", info.config_name);
  w.attribute("/", "config_hash", info.config_hash);
  w.attribute("/", "config_file", info.config_file);
  w.attribute("/", "duration_s", o.duration_s);
  w.attribute("/", "output_interval_s", o.output_interval_s);
  w.attribute("/", "friction_scale", o.friction_scale);
  w.attribute("/", "richardson", o.richardson ? 1.0 : 0.0);
  w.attribute("/", "rom_order", static_cast<double>(m.rom.order));
  w.attribute("/", "rom_intermediate_order", static_cast<double>(m.rom.intermediate_order));
  w.attribute("/", "rom_step_s", m.rom.step_s);
  w.attribute("/", "rom_reference_temp_K", m.rom.reference_temp_K);
  w.attribute("/", "initial_max_bore_K", r.initial_max_bore_K);
  w.attribute("/", "peak_rise_K", r.peak_rise_K);
  w.attribute("/", "peak_stress_Pa", r.peak_stress_Pa);
  w.attribute("/", "max_bore_error_K", r.max_bore_error_K);
  w.attribute("/", "max_wall_error_K", r.max_wall_error_K);
  w.attribute("/", "max_stress_error_Pa", r.max_stress_error_Pa);
  w.attribute("/", "max_zone_projection_K", r.max_zone_projection_K);
  w.attribute("/", "max_reduction_error_K", r.max_reduction_error_K);
  w.attribute("/", "max_stress_reduction_error_Pa", r.max_stress_reduction_error_Pa);
  w.attribute("/", "friction_power_W", r.friction_power_W);
  w.attribute("/", "gas_heat_in_W", r.gas_heat_in_W);

  w.group("/mesh");
  std::vector<double> th, zz, rr;
  for (int i = 0; i < g.n_theta; ++i) th.push_back(m.fe->node_theta_rad(i));
  for (int j = 0; j <= g.n_z; ++j) zz.push_back(m.fe->node_z_m(j));
  for (int k = 0; k <= g.n_r; ++k) rr.push_back(m.fe->node_radius_m(k));
  w.dataset("/mesh/theta_rad", th, {nt}, "rad", "node angle from the thrust side");
  w.dataset("/mesh/z_m", zz, {nz1}, "m", "mesh z from the top end face");
  w.dataset("/mesh/r_m", rr, {rr.size()}, "m", "node radius");

  w.group("/history");
  const Dims k{r.time_s.size()};
  const auto hist = [&w, &k](const char* name, const std::vector<double>& v, const char* units,
                             const char* what) {
    w.dataset(std::string("/history/") + name, v, k, units, what);
  };
  hist("time_s", r.time_s, "s", "time since the friction heat was switched on");
  hist("fe_max_bore_K", r.fe_max_bore_K, "K", "hottest monitoring-grid bore node, FE");
  hist("rom_max_bore_K", r.rom_max_bore_K, "K", "hottest monitoring-grid bore node, reduced");
  hist("fe_max_wall_dT_K", r.fe_max_wall_dT_K, "K", "largest |T_bore - T_outer| at the pairs, FE");
  hist("rom_max_wall_dT_K", r.rom_max_wall_dT_K, "K", "the same, reduced");
  hist("fe_max_principal_Pa", r.fe_max_principal_Pa, "Pa",
       "largest principal stress at the points, FE");
  hist("rom_max_principal_Pa", r.rom_max_principal_Pa, "Pa", "the same, reduced");
  hist("fe_risk_index", r.fe_risk_index, "1", "risk criteria evaluated on the FE field");
  hist("rom_risk_index", r.rom_risk_index, "1", "risk index of the online model");
  const std::vector<std::int32_t> fc(r.fe_risk_criterion.begin(), r.fe_risk_criterion.end());
  const std::vector<std::int32_t> rc(r.rom_risk_criterion.begin(), r.rom_risk_criterion.end());
  const char* crit = "0 surface temperature, 1 thermal stress, 2 through-wall dT, 3 heating rate";
  w.dataset("/history/fe_risk_criterion", std::span<const std::int32_t>(fc), k, "1", crit);
  w.dataset("/history/rom_risk_criterion", std::span<const std::int32_t>(rc), k, "1", crit);
  hist("bore_error_K", r.bore_error_K, "K", "max |reduced - FE| over the monitoring grid");
  hist("wall_error_K", r.wall_error_K, "K", "max |reduced - FE| of the through-wall dT");
  hist("stress_error_Pa", r.stress_error_Pa, "Pa", "max |reduced - FE| of the stress components");
  hist("zone_projection_K", r.zone_projection_K, "K",
       "max |FE with zone-mean friction - FE with the exact map| (both at dt)");
  hist("reduction_error_K", r.reduction_error_K, "K",
       "max |reduced - FE with zone-mean friction (at dt)|");
  hist("stress_reduction_error_Pa", r.stress_reduction_error_Pa, "Pa",
       "max |reduced - FE with zone-mean friction| of the stress components");
  hist("richardson_change_K", r.richardson_change_K, "K",
       "max |truth - backward Euler at dt/2|: the truth's time-step uncertainty");

  w.group("/final");
  const Dims map{nz1, nt};
  const auto fin = [&w, &map](const char* name, const std::vector<double>& v, const char* units,
                              const char* what) {
    w.dataset(std::string("/final/") + name, v, map, units, what);
  };
  fin("fe_bore_K", r.fe_bore_K, "K", "bore temperature at the end, FE");
  fin("fe_outer_K", r.fe_outer_K, "K", "outer-surface temperature at the end, FE");
  fin("rom_bore_K", r.rom_bore_K, "K",
      "bore temperature at the end, reduced (field reconstruction)");
  fin("rom_outer_K", r.rom_outer_K, "K", "outer temperature at the end, reduced");
  fin("fe_bore_hoop_Pa", r.fe_bore_hoop_Pa, "Pa", "bore hoop stress at the end, FE");
  fin("fe_bore_axial_Pa", r.fe_bore_axial_Pa, "Pa", "bore axial stress at the end, FE");
  fin("fe_outer_hoop_Pa", r.fe_outer_hoop_Pa, "Pa", "outer hoop stress at the end, FE");
  fin("fe_outer_axial_Pa", r.fe_outer_axial_Pa, "Pa", "outer axial stress at the end, FE");
  fin("fe_bore_principal_Pa", r.fe_bore_principal_Pa, "Pa", "bore largest principal stress, FE");
  fin("fe_outer_principal_Pa", r.fe_outer_principal_Pa, "Pa", "outer largest principal stress, FE");

  w.group("/loads");
  w.dataset("/loads/friction_flux_W_per_m2", r.friction_flux_W_per_m2, map, "W/m^2",
            "cycle-mean ring friction heat into the bore (split and scale applied)");
  w.dataset("/loads/gas_flux_W_per_m2", r.gas_flux_W_per_m2, map, "W/m^2",
            "gas-side flux h(z)(T(z) - T_mean) beyond the film at the whole-cycle gas T");
  w.dataset("/loads/gas_htc_W_per_m2K", m.setup.bcs.inner.h_node_W_per_m2K, map, "W/(m^2 K)",
            "cycle-mean gas-side film coefficient");

  w.group("/points");
  std::vector<double> pt, pz;
  std::vector<std::uint8_t> po;
  const int per_layer = g.n_theta * (g.n_z + 1);
  for (int node : m.outputs.stress.temperature_node) {
    const int layer = node % per_layer;
    pt.push_back(m.fe->node_theta_rad(layer % g.n_theta));
    pz.push_back(m.fe->node_z_m(layer / g.n_theta));
    po.push_back(node >= per_layer ? 1 : 0);
  }
  const Dims pd{pt.size()};
  w.dataset("/points/theta_rad", pt, pd, "rad", "stress point angle");
  w.dataset("/points/z_m", pz, pd, "m", "stress point mesh z");
  w.dataset("/points/outer", std::span<const std::uint8_t>(po), pd, "1", "1 outer surface, 0 bore");
  w.dataset("/points/fe_principal_Pa", r.point_fe_principal_Pa, pd, "Pa",
            "largest principal stress at the end, FE");
  w.dataset("/points/rom_principal_Pa", r.point_rom_principal_Pa, pd, "Pa",
            "largest principal stress at the end, reduced");

  w.group("/rom");
  std::vector<std::int32_t> ord;
  std::vector<double> se, ht;
  for (const auto& e : m.rom.error_vs_order) {
    ord.push_back(e.order);
    se.push_back(e.step_error);
    ht.push_back(e.hankel_tail);
  }
  const Dims rd{ord.size()};
  w.dataset("/rom/order", std::span<const std::int32_t>(ord), rd, "1", "candidate balanced order");
  w.dataset("/rom/step_error", se, rd, "1", "step-response error (fraction of peak)");
  w.dataset("/rom/hankel_tail", ht, rd, "1", "2 x discarded Hankel singular values / largest");
  const auto& hsv = m.rom.hankel_singular_values;
  w.dataset("/rom/hankel_singular_values",
            std::span<const double>(hsv.data(), sz(static_cast<int>(hsv.size()))),
            {static_cast<std::uint64_t>(hsv.size())}, "1",
            "of the intermediate model (scaled inputs)");
  w.close();
}

}  // namespace ringguard::offline
