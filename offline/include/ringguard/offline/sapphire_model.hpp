// The sapphire cylinder's thermal model of one engine configuration, and the heat-input
// scenario `ringguard thermal` runs on it (the "sapphire thermal risk" issue).
//
// What the configuration fixes and what is assumed here. The [sapphire] table gives the
// geometry, the FE mesh, the outer and end films, the gas correlation, the friction split,
// the limits and the IR camera's zones and noise (tools/config/README.md). The gas side is
// the cycle average of thermal_loads.hpp: per bore node h̄(z) and T̄(z). The FE carries
// T̄(z) exactly, as the bore film at the whole-cycle T̄ plus the fixed flux
// q_gas(z) = h̄(z)(T̄(z) − T̄) (sapphire_thermal_bcs()). The reduced model has one film
// temperature per surface, so q_gas enters it as the pattern input of BoreZoneLayout (the
// last input, exact in shape; its value max |q_gas| reproduces it), and the ring's friction
// heat through the zones: per zone the area-weighted mean of q_friction over the zone's bore
// nodes (zone_mean_flux_W_per_m2). That step-wise projection is part of the model error
// `ringguard thermal` reports; the online loop feeds its friction zone fluxes the same way.
// Not in the configuration (SapphireModelOptions, defaults stated there): the heat-input
// zones, the monitoring grid, the stress points, the reduced model's step and error target.
//
// Stress outputs. The critical points are surface nodes of the mesh on the bore and on the
// outside; at each the in-surface stress components (σ_θθ, σ_zz, σ_θz) — hoop, axial,
// shear — of the thermo-elastic FE (thermal_stress.hpp, traction-free surface recovery).
// The map T ↦ σ is affine (linear in T − T_stress-free), as StressOutputMap requires; the
// reduced model superposes the components and takes the largest principal stress online.
//
// Scenario (run_thermal_scenario). At t < 0 the cylinder is at the steady state of the gas
// side alone (motored, no friction); at t = 0 the ring's cycle-mean friction heat (from a
// cycle solve, scaled by friction_scale) is switched on and held for duration_s. Truth: the
// nonlinear FE (k(T)), backward Euler at the configured thermal_time_step_s and at half of
// it, Richardson-extrapolated (first order: 2 T(Δt/2) − T(Δt)); the size of that correction
// is reported as the truth's own time-discretisation uncertainty. Reduced: the online kernel
// (models::SapphireRiskModel over ThermalRomOnline) stepped at its own step (10 ms) with
// the zone means, from the reduced steady state of the same gas-only input. Compared at
// every output time: bore temperatures on the monitoring grid, through-wall ΔT at the wall
// pairs, stresses at the critical points, and the risk index, whose FE counterpart is the
// same criteria evaluated on the FE field (heating rate as the FE's backward difference over
// one output interval, the reduced model's as its own filtered rate: compared loosely).
//
// Offline only: allocates; throws std::invalid_argument (bad input, naming the value and the
// accepted range) or std::runtime_error (a solve failed). SI units; temperatures K.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/sapphire_risk.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/thermal_fe.hpp"
#include "ringguard/offline/thermal_loads.hpp"
#include "ringguard/offline/thermal_rom.hpp"
#include "ringguard/offline/thermal_stress.hpp"

namespace ringguard::offline {

/// A stress point: the surface node (i_theta, j_z) on the bore or on the outside.
struct StressPoint {
  int i_theta{0};
  int j_z{0};
  bool outer_surface{false};
};

/// The thermo-elastic FE as the reduced model's stress map: per point (σ_θθ, σ_zz, σ_θz)
/// of the surface recovery at its node (Pa), temperature node = the point's node, names
/// like "bore_th090_z024mm". `stress` must be on fe's geometry; it is copied (its
/// factorisation is shared). Throws for a point off the mesh.
StressOutputMap cylinder_stress_outputs(const CylinderThermalFe& fe,
                                        const CylinderThermalStress& stress,
                                        const std::vector<StressPoint>& points);

/// Stress points at every through-wall pair of `outputs` (bore node and outer node at the
/// same θ, z): both surfaces, bore first.
std::vector<StressPoint> wall_pair_stress_points(const CylinderThermalFe& fe,
                                                 const ThermalRomOutputs& outputs);

/// Area-weighted zone means (W/m²) of a bore flux given per bore node (W/m², index
/// j_z·n_theta + i_theta): the input the reduced model gets for that flux. Bore nodes of no
/// zone are left out; each zone's nodes weigh by their tributary length in z.
Eigen::VectorXd zone_mean_flux_W_per_m2(const CylinderThermalFe& fe,
                                        const std::vector<int>& bore_zone_of_node, int zone_count,
                                        const std::vector<double>& flux_node_W_per_m2);

/// What is not in the configuration. Assumptions, stated with their reason.
struct SapphireModelOptions {
  /// Heat-input zones: 8 × 4 (45° × ≈ 23 mm on the optical engine's 91 mm ring band) — the
  /// ring's cycle-mean heat varies slowly round the bore; along the stroke it peaks near the
  /// dead centres, which the rows resolve only coarsely (`ringguard thermal` reports the
  /// projection error separately).
  BoreZoneLayout zones{8, 4, 0.0, 0.0, 0.0, {}};
  /// Rows over the ring's swept band (mesh z from the ring's top edge at TDC to its bottom
  /// edge at BDC) unless zones gives its own z range; false: the whole length.
  bool zones_on_ring_band{true};
  /// Monitoring grid: every grid_stride-th bore node in θ and z (4 on the 72 × 60 mesh:
  /// 20° × 8 mm); through-wall pairs and stress points at every wall_stride-th grid point.
  int grid_stride{4};
  int wall_stride{2};
  ThermalRomOptions rom{};  ///< step 10 ms, camera every 4 steps (40 ms), error target 0.5 %
                            ///< (thermal_rom.hpp)
  /// T_ref of the reduced model = the mean bore temperature of the design point (the FE
  /// steady state of the gas side alone) instead of rom.reference_temp_K. The transform is
  /// exact at T_ref and its error grows with the distance: measured on the coarse optical
  /// engine (tests/integration/test_cli_thermal.py), 20 K between T_ref = 348 K and the
  /// 329 K wall gave 1.5 K of steady error, against 0.15 K at the design point.
  bool reference_at_design{true};
  /// Stress-correction entries below this × the row's largest are dropped: the correction
  /// of a surface node's transform error acts locally, and the dense map would cost more
  /// online than the rest of the step. Measured: the moving-ring test (46 K rise, 12 × 10 ×
  /// 3 mesh, real stress FE) gives 1.60 % of the peak stress with 1e-6 and with 3e-2; the
  /// coarse optical engine with friction × 20 (tests/integration/test_cli_thermal.py's case)
  /// 0.482 MPa with 1e-6, 1e-3, 3e-2 and 1e-1 alike; on the optical engine's 72 × 60 × 4
  /// model 1e-3 kept 74 187 entries and cost about half of the 139 µs online step.
  double stress_drop_tolerance{3e-2};
  double expansion_per_K{7.7e-6};  ///< α (1/K), see ThermoElasticMaterial
  EndCondition stress_ends{EndCondition::kFree};
};

/// Everything the sapphire model of a configuration is built from.
struct SapphireModelSetup {
  CylinderGeometry geometry;
  ThermalBcs bcs;                         ///< gas side + [sapphire] films; flux = q_gas only
  std::vector<double> gas_flux_W_per_m2;  ///< q_gas per bore node (W/m²)
  BoreZoneLayout zones;
  int grid_stride{0}, wall_stride{0};
  CameraLayout camera;    ///< ir_zones_around × ir_zones_axial over the whole bore
  ThermalRomOptions rom;  ///< as built (film wall temperatures, T_ref filled in)
  bool reference_at_design{true};
  ThermoElasticMaterial stress_material;
  ThermalStressOptions stress_options;
  SapphireLimitsConfig limits;  ///< from [sapphire]
};

/// The setup of cfg (validate(cfg) empty, sapphire.enabled) with the cycle-averaged gas side.
SapphireModelSetup sapphire_model_setup(const models::EngineConfig& cfg, const GasSideCycle& gas,
                                        const SapphireModelOptions& options = {});

/// The built model: FE, stress FE, outputs, the reduced model and its online layout.
struct SapphireModel {
  SapphireModelSetup setup;
  std::unique_ptr<CylinderThermalFe> fe;
  std::unique_ptr<CylinderThermalStress> stress;
  ThermalRomOutputs outputs;
  std::vector<int> zone_of_node;
  ThermalRom rom;
  std::unique_ptr<ThermalRomOnline> online;
  Eigen::VectorXd gas_zone_flux_W_per_m2;  ///< reduced-model inputs of the gas side alone
  Eigen::VectorXd design_steady_K;         ///< FE steady state of the gas side alone (K): the film
                                           ///< wall temperatures, T_ref and the scenario's start
  double build_s{0.0};                     ///< wall time of the reduction (s)
};

/// Builds FE, stress FE and the reduced model for a setup (seconds to a minute on the
/// default 72 × 60 × 4 mesh). `progress` (may be empty) gets short stage names.
SapphireModel build_sapphire_model(SapphireModelSetup setup,
                                   const std::function<void(const std::string&)>& progress = {});

struct ThermalScenarioOptions {
  double duration_s{60.0};        ///< friction heat on for this long (s), > 0
  double output_interval_s{1.0};  ///< comparison times (s), > 0; a whole number of FE steps
  double friction_scale{1.0};     ///< factor on the cycle's friction heat, ≥ 0
  bool richardson{true};          ///< truth = Richardson of Δt and Δt/2 (else Δt alone)
};

/// Histories at the output times (index k: t_k = k·output_interval_s, k = 0 … n) and the
/// fields at the end, FE ("fe") and reduced ("rom").
struct ThermalScenarioResult {
  std::vector<double> time_s;
  // Scalars per output time.
  std::vector<double> fe_max_bore_K, rom_max_bore_K;
  std::vector<double> fe_max_wall_dT_K, rom_max_wall_dT_K;        ///< max |T_in − T_out|
  std::vector<double> fe_max_principal_Pa, rom_max_principal_Pa;  ///< over the points
  std::vector<double> fe_risk_index, rom_risk_index;
  std::vector<int> fe_risk_criterion, rom_risk_criterion;  ///< models::RiskCriterion
  std::vector<double> bore_error_K;                        ///< max |Δ| over the monitoring grid
  std::vector<double> wall_error_K;                        ///< max |Δ| of ΔT over the pairs
  std::vector<double> stress_error_Pa;                     ///< max |Δ| over the points' components
  std::vector<double> richardson_change_K;  ///< max |T_true − T(Δt/2)| (0 without)
  /// The bore error split: the FE once more with the reduced model's own input (friction
  /// as zone means), at Δt. zone_projection = max |FE(zones) − FE(exact map)| (both at Δt),
  /// reduction = max |reduced − FE(zones)| (includes the FE's Δt error), on the grid.
  std::vector<double> zone_projection_K, reduction_error_K;
  double max_zone_projection_K{0.0}, max_reduction_error_K{0.0};
  /// The same split for the stresses: max |reduced − FE(zones)| over the components (Pa).
  std::vector<double> stress_reduction_error_Pa;
  double max_stress_reduction_error_Pa{0.0};
  // Summary.
  double initial_max_bore_K{0.0};
  double peak_rise_K{0.0};      ///< max over t, grid of T_fe − T_fe(0)
  double rom_peak_rise_K{0.0};  ///< the same for the reduced model, T_rom − T_rom(0)
  double peak_stress_Pa{0.0};   ///< max over t, points of |σ| (FE)
  double max_bore_error_K{0.0}, max_wall_error_K{0.0}, max_stress_error_Pa{0.0};
  double friction_power_W{0.0};  ///< into the bore (after the split and the scale)
  double gas_heat_in_W{0.0};     ///< gas side into the bore, ∫ h̄(z)(T̄(z) − T) dA (W),
                                 ///< at t = 0 (negative: the wall heats the gas)
  int fe_steps{0};
  double fe_s{0.0}, rom_s{0.0};  ///< wall times (s)
  // Fields at t = duration_s. Surface arrays n_theta·(n_z+1), index j_z·n_theta + i_theta.
  std::vector<double> fe_bore_K, fe_outer_K, rom_bore_K, rom_outer_K;
  std::vector<double> fe_bore_hoop_Pa, fe_bore_axial_Pa, fe_outer_hoop_Pa, fe_outer_axial_Pa;
  std::vector<double> fe_bore_principal_Pa, fe_outer_principal_Pa;
  std::vector<double> friction_flux_W_per_m2, gas_flux_W_per_m2;  ///< per bore node
  // ROM outputs at the end, per stress point: principal stress FE and ROM.
  std::vector<double> point_fe_principal_Pa, point_rom_principal_Pa;
};

/// Checks the options against cfg and the reduced model's step (s): durations finite and
/// > 0, output_interval_s a whole number of sapphire.thermal_time_step_s and of rom_step_s,
/// duration_s a whole number of output_interval_s, friction_scale finite ≥ 0. Throws
/// std::invalid_argument naming the value and what is accepted.
void check_thermal_scenario(const models::EngineConfig& cfg, double rom_step_s,
                            const ThermalScenarioOptions& options);

/// Runs the scenario of the file comment. `cycle` is a cycle solve of the same cfg.
/// `progress(done, total)` (may be empty) after each FE step.
ThermalScenarioResult run_thermal_scenario(const models::EngineConfig& cfg,
                                           const CycleResult& cycle, const SapphireModel& model,
                                           const ThermalScenarioOptions& options,
                                           const std::function<void(int, int)>& progress = {});

/// Identification written with a scenario file.
struct ThermalFileInfo {
  std::string program_version;
  std::string config_name;
  std::string config_hash;
  std::string config_file;
};

/// Writes the scenario to `path` (truncating it). HDF5 layout, schema "ringguard.thermal/1";
/// every dataset has "units" ("1" dimensionless) and "description"; K output times,
/// Nθ × Nz1 surface maps (rows j_z along the cylinder from the top end, columns i_theta),
/// P stress points, R rows of the order table:
///   /                 attributes schema, program, program_version, config_name,
///                     config_hash, config_file, and the summary figures
///   /mesh/theta_rad [Nθ], z_m [Nz1] (mesh z = bore z − sapphire.top_end_z_m), r_m [Nr1]
///   /history/time_s [K], fe_max_bore_K, rom_max_bore_K, fe_max_wall_dT_K,
///         rom_max_wall_dT_K, fe_max_principal_Pa, rom_max_principal_Pa, fe_risk_index,
///         rom_risk_index, fe_risk_criterion (int32, models::RiskCriterion),
///         rom_risk_criterion, bore_error_K, wall_error_K, stress_error_Pa,
///         zone_projection_K, reduction_error_K, stress_reduction_error_Pa,
///         richardson_change_K
///   /final/fe_bore_K [Nz1×Nθ], fe_outer_K, rom_bore_K, rom_outer_K, fe_bore_hoop_Pa,
///         fe_bore_axial_Pa, fe_outer_hoop_Pa, fe_outer_axial_Pa, fe_bore_principal_Pa,
///         fe_outer_principal_Pa
///   /loads/friction_flux_W_per_m2 [Nz1×Nθ], gas_flux_W_per_m2, gas_htc_W_per_m2K
///   /points/theta_rad [P], z_m, outer (uint8), fe_principal_Pa, rom_principal_Pa
///   /rom/order (int32) [R], step_error, hankel_tail; hankel_singular_values
void write_thermal_h5(const std::string& path, const SapphireModel& model,
                      const ThermalScenarioResult& result, const ThermalScenarioOptions& options,
                      const ThermalFileInfo& info);

}  // namespace ringguard::offline
