// Model reduction of the sapphire-cylinder heat conduction (thermal_fe.hpp) to a small
// state-space model for the real-time guard (models/sapphire_risk.hpp), with the
// steady-state Kalman gain that corrects it from IR-camera zone temperatures.
//
// Inputs u: a uniform heat flux into the bore per heat-input zone (W/m², zones partition
// the bore nodes: BoreZoneLayout) and, per surface, the ambient temperature of its film.
// Outputs: temperatures at chosen FE nodes (bore monitoring grid, outer surface, stress
// points), averages of them (IR-camera zones), through-wall differences of two of them and
// stresses from a caller-supplied linear map of the nodal temperature field.
//
// 1. Temperature dependence. k(T) of sapphire falls from 34 to 25 W/(m·K) between 57 and
//    100 °C, so a model linear in T is several per cent off for a 30 K hot band. The state
//    is a transformed temperature
//        V(T) = T_ref + ∫_{T_ref}^{T} (k(s)/k_ref)^p ds,   k_ref = k(T_ref),
//    and the model is the FE linearised at T_ref in V; every temperature output is mapped
//    back node by node, T = V⁻¹(V). p = 1 is the Kirchhoff transform (steady conduction
//    with flux boundaries exact; capacity ρc·k_ref/k wrong in transients, and the films'
//    h·(T − T∞) becomes h·(V − V∞)); p = ½ keeps the effusivity √(kρc) — which sets the
//    surface response of a short heat pulse — at its reference value (with ρc constant) and
//    splits the error between conduction and capacity; p = 0 is the plain linear model.
//    Measured against the nonlinear FE (tests/unit/test_thermal_rom.cpp, printed), a ring
//    with a growing scuffing spot over 3 s, 46 K peak rise, T_ref mid-band: bore
//    temperature error 3.0 / 0.8 / 3.0 % of the rise for p = 0 / ½ / 1, through-wall ΔT
//    2.9 / 1.35 / 5.0 %, stress 4.8 / 1.5 / 5.6 % of peak; steady states with convective
//    films (prototype) likewise favour p ≤ ½. Default p = ½. The error grows with the
//    distance from T_ref (T_ref at the start temperature instead: bore 1.0 %, ΔT 2.1 %),
//    so T_ref belongs in the middle of the band where accuracy matters.
//    Film temperatures enter as V(T∞). Stresses: the stress map is linear in the field T;
//    the model gives the field V, so σ = S·(V − T_ref) + S_P·(V⁻¹(V) − V)_P + σ(T_ref),
//    the nonlinear correction taken at the surface monitoring nodes P (the hottest nodes:
//    under a bore heat load the correction T − V is largest there and decays inwards;
//    without it the stress error above is 4.8 % instead of 1.5 %).
// 2. Reduction, in two stages (the system is linear in V: C V̇ + (K + H)(V − T_ref) = B u).
//    a. Intermediate model, rational Krylov (moment matching): the space spanned by
//       (K + s C)⁻¹ B for every input column at the shifts s ∈ krylov_shifts_per_s (s = 0
//       first: the exact steady responses), C-orthonormalised with deflation, Galerkin
//       projection, diagonalised (Ritz rates μ > 0). Galerkin with (K + sC)⁻¹B in the space
//       reproduces the full transfer function at every shift exactly — at s = 0 that is
//       the static correction: the steady state of every input is exact. On meshes of at
//       most full_node_limit nodes the intermediate model is the full FE system itself.
//       Why not modal truncation: a flux on the bore excites a thin thermal boundary layer
//       (√(αt) ≈ 4 mm at 1 s) whose response over seconds involves most of the mesh's
//       modes; with the static correction, 128 of 528 modes still left 2.6 % error on a
//       moving ring over 3 s, where balanced truncation needs ≈ 60 states for 0.2 %.
//    b. Balanced truncation (square-root method) of the diagonal intermediate model, with
//       the zone inputs scaled by flux_scale_W_per_m2, the ambient ones by 10 K and the
//       outputs (monitoring grid, wall and camera nodes, stresses scaled to the same peak
//       steady gain as the temperatures): the Gramians are explicit in diagonal coordinates,
//       (W)_ij = (bᵢ·bⱼ)/(μᵢ + μⱼ). Truncation is exact at high frequency but not at s = 0,
//       so the retained field basis is corrected, Ψ' = Ψ + E with E X_r = X₀ − Ψ X_r (X₀ the
//       exact steady responses, X_r = −A_r⁻¹B_r the reduced ones): every output built from
//       Ψ' then has the exact steady state and there is no instantaneous feedthrough (which
//       would pass the ring's 25–50 Hz heating ripple straight to the outputs). Of all such
//       E the one of least transient energy, min ‖E Σ_r^½‖ (Σ_r the reduced Gramian),
//       E = (X₀ − Ψ X_r)(X_rᵀ Σ_r⁻¹ X_r)⁺ X_rᵀ Σ_r⁻¹; the minimum-norm E spoiled mid-range
//       orders ten-fold. Exact when X_r has full column rank (order ≥ inputs; the bore
//       film input is h × the sum of the zone inputs when the zones cover the bore — that
//       dependency is exact in X₀ too and costs nothing).
// 3. Discretisation. The reduced A_r is dense (balancing does not keep it symmetric), so
//    z⁺ = A_d z + B_d u with A_d = e^(A_r Δt), B_d = ∫₀^Δt e^(A_r s) ds B_r (Van Loan's
//    augmented exponential, Padé), exact for an input constant over the step (the mean flux
//    of the sub-step).
// 4. Order. For each candidate balanced order the step responses of the (scaled) inputs
//    on the node outputs, at log-spaced times from Δt to 3 × the slowest time constant,
//    are compared with the intermediate model. The error of a test lasting t_w is the
//    largest deviation up to t_w as a fraction of the peak response up to t_w, worst over
//    every t_w ≥ error_window_s and over the cases: each zone alone (against its own peak —
//    a local hot spot), all zones together (against their peak — the ring heating the
//    band; single-zone errors add up there) and each ambient input (against the all-zones
//    peak: film temperatures are slow parameters whose error counts in kelvin against the
//    heating the guard watches). The smallest order meeting error_target is used;
//    error_vs_order records the table and the Hankel singular values (H∞ error ≤ 2 Σ of the
//    discarded ones, before the steady fix).
// 5. Kalman. The camera samples every camera_period_steps model steps (t_cam). Assumed
//    noise: (a) the zone heat fluxes are off by errors independent between zones, 1σ =
//    flux_sigma_W_per_m2, correlated over flux_correlation_s (friction heat is wrong by a
//    slowly varying factor, not by white noise) — represented without extra states by the
//    white noise of the same low-frequency power (PSD 2σ²τ_c), a constant per frame of
//    variance 2σ²τ_c/t_cam through the exact ZOH input map over the frame; (b) the level of
//    the whole field walks randomly, level_sigma_K_per_sqrt_s per √s along the uniform
//    field (the heat balance — film coefficients, gas temperature — is uncertain); (c) the
//    camera zone temperatures carry white noise 1σ = camera_sigma_K. With (a) alone the
//    filter believes the cylinder's level known to ≈ ±0.7 K (flux noise integrates slowly
//    into it) and a wrong start of 15 K decayed with a 28 s time constant. The discrete
//    algebraic Riccati equation of the sampled system is solved by the structure-preserving
//    doubling algorithm and its residual checked; the gain is the steady-state
//    measurement-update gain K = P Hᵀ (H P Hᵀ + R)⁻¹ (P the prior covariance).
//
// Offline only: allocates, throws std::invalid_argument (bad input, naming the value and the
// accepted range) or std::runtime_error (a numerical step failed). SI units; temperatures K.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "ringguard/models/sapphire_risk.hpp"
#include "ringguard/offline/thermal_fe.hpp"

namespace ringguard::offline {

/// Heat-input zones on the bore: n_theta × n_z patches. Zone column c takes the bore nodes
/// with θ in [θ0 + c·2π/n_theta, θ0 + (c+1)·2π/n_theta) (θ0 = theta_start_rad, nodes
/// within 1e-9 rad below a boundary count in the next column); zone row j the nodes with z
/// in [z_min + j·Δ, z_min + (j+1)·Δ), Δ = (z_max − z_min)/n_z, the last row closed at
/// z_max. Nodes outside [z_min, z_max] belong to no zone (no flux input there). Zone index
/// j·n_theta + c. Each zone needs at least one node.
struct BoreZoneLayout {
  int n_theta{8};               ///< zones round the bore, ≥ 1
  int n_z{6};                   ///< zones along the axis, ≥ 1
  double theta_start_rad{0.0};  ///< θ0 (rad), finite
  double z_min_m{0.0};          ///< lower axial bound (m), < z_max_m (may be < 0)
  double z_max_m{0.0};          ///< upper axial bound (m); ≤ z_min_m: the full length [0, L]
  /// Optional extra input for a load of known shape (the gas side's axial variation, whose
  /// step-wise projection onto zones would be coarse): a flux per bore node (W/m², index
  /// j_z·n_theta + i_theta; empty: none). It becomes one more input "zone", the last (index
  /// n_theta·n_z), over the whole bore, with the pattern normalised to max |q| = 1: input
  /// value × pattern / max |pattern| is the flux, so the input max |pattern| (W/m²)
  /// reproduces the pattern exactly. Not all zero; finite.
  std::vector<double> pattern_W_per_m2;
};

/// Input count of a layout: n_theta·n_z, + 1 with a pattern.
int zone_input_count(const BoreZoneLayout& zones);
/// max |pattern| (W/m²): the pattern input that reproduces it (0 without a pattern).
double pattern_scale_W_per_m2(const BoreZoneLayout& zones);

/// Zone of every bore node (index j_z·n_theta + i_theta; −1 = none) for fe's mesh.
std::vector<int> bore_zone_map(const CylinderThermalFe& fe, const BoreZoneLayout& zones);

/// IR-camera zones: n_theta × n_z rectangles on one surface over θ ∈ [θ_lo, θ_hi) and
/// z ∈ [z_lo, z_hi] (same node-assignment rule as BoreZoneLayout); each measurement is the
/// area-weighted mean of the surface nodes in its rectangle (tributary areas, exact for the
/// FE's bilinear surface field). A single camera sees a sector of the cylinder: set the θ
/// range to it; the default is the full circumference.
struct CameraLayout {
  int n_theta{4};             ///< ≥ 1
  int n_z{4};                 ///< ≥ 1
  double theta_min_rad{0.0};  ///< θ_lo (rad)
  double theta_max_rad{0.0};  ///< θ_hi (rad); ≤ θ_lo: the full circle from θ_lo
  double z_min_m{0.0};        ///< (m)
  double z_max_m{0.0};        ///< (m); ≤ z_min_m: the full length
  bool outer_surface{false};  ///< false: bore nodes (r = r_i); true: outer nodes (r = r_o)
};

/// A linear (affine) map from the nodal temperature field T (K, size node_count()) to
/// 3·point_count stresses (Pa): per critical point the in-plane components (σ_a, σ_b, τ_ab)
/// on the surface there, tensile positive (e.g. hoop, axial, shear). Must be affine in T:
/// the builder evaluates it at T_ref·1 and at T_ref·1 + each basis vector / unit node field.
struct StressOutputMap {
  int point_count{0};
  std::function<Eigen::VectorXd(const Eigen::VectorXd& nodal_temps_K)> stress_Pa;
  std::vector<int> temperature_node;  ///< per point the FE node whose temperature sets the
                                      ///< allowable stress there (added as a node output)
  std::vector<std::string> names;     ///< per point, e.g. "bore_hoop_th090_z012"
};

/// What the reduced model puts out.
struct ThermalRomOutputs {
  std::vector<int> surface_nodes;     ///< FE nodes of the monitoring grid (temperature and
                                      ///< heating-rate criteria; the stress correction nodes P)
  std::vector<int> wall_inner_nodes;  ///< through-wall ΔT = T(inner) − T(outer), per pair
  std::vector<int> wall_outer_nodes;
  CameraLayout camera;     ///< measurement zones (n_theta·n_z ≥ 1)
  StressOutputMap stress;  ///< optional (point_count = 0: none)
};

/// Monitoring grid: every grid_stride-th bore node in θ and in z (from θ = 0, z = 0; ≥ 1)
/// with z in [z_min, z_max] (z_max ≤ z_min: all), and the through-wall pairs (bore node,
/// outer node at the same θ, z) at every wall_stride-th grid point in θ and z (≥ 1).
ThermalRomOutputs bore_monitoring_outputs(const CylinderThermalFe& fe, double z_min_m,
                                          double z_max_m, int grid_stride, int wall_stride,
                                          CameraLayout camera);

struct ThermalRomOptions {
  /// T_ref (K): the transform is exact there and its error grows with the distance, so put
  /// it in the middle of the band where accuracy matters — between the running bore
  /// temperature (≈ 60 °C) and the alarm levels, not at the cold start. 75 °C.
  double reference_temp_K{348.15};
  double transform_exponent{0.5};  ///< p of V(T) above, 0 … 1
  /// Δt of the discrete model (s), > 0. The real-time loop needs it a whole number L of its
  /// own step and spreads each model step's products over the L loop steps of the next
  /// interval (models/cylinder_estimator.hpp), so the thermal outputs lag the friction by Δt.
  /// 10 ms: the sapphire's time constants are seconds (heating-rate window 0.2 s, diffusion
  /// over 1 mm ≈ 0.1 s). Measured on the optical engine (tests/bench/
  /// bench_cylinder_estimator.cpp, 3 s of identical friction history): against 1 ms the
  /// bore grid differs by < 1e-4 K (1.5 K rise) and the risk index by 1.4e-9, while the
  /// thermal share of each 100 µs loop step falls from ≈ 5 to ≈ 0.5 µs (composed step
  /// median 20.3–22.7 → 16.6–18.3 µs over three runs). The order chosen is the same at both
  /// steps (200 on that engine's 72 × 60 × 4 mesh, 80 on test_thermal_rom's 12 × 10 × 3): the
  /// error that sets it comes from the response over seconds, not from its first 10 ms; the
  /// Kalman design sees Δt only through t_cam. Changing it: keep camera_period_steps · step_s
  /// the camera's frame period (the gain is designed for that cadence).
  double step_s{1e-2};
  double error_target{0.005};  ///< step-response error (fraction of peak) the order
                               ///< must meet, > 0
  double error_window_s{0.5};  ///< shortest test duration the error target covers (s)
  std::vector<int> candidate_orders{20, 30, 40, 50, 60, 80, 100, 120, 160, 200};  ///< ascending
  /// Krylov shifts s (1/s), ≥ 0, distinct; 0 (the steady state) is always included.
  std::vector<double> krylov_shifts_per_s{0.0, 0.01, 0.03, 0.1,   0.3,  1.0,
                                          3.0, 10.0, 30.0, 100.0, 300.0};
  double krylov_tolerance{1e-10};    ///< deflation: directions below this × the largest dropped
  int full_node_limit{400};          ///< N ≤ this: the intermediate model is the full system
  double flux_scale_W_per_m2{1e4};   ///< typical zone flux, weights the inputs in balancing
  double transform_min_K{200.0};     ///< transform tables span [min, max] (K), with
  double transform_max_K{1200.0};    ///< linear extrapolation outside (flagged online)
  double transform_spacing_K{0.25};  ///< table spacing in T and in V (K)
  /// Wall temperature per surface (inner, outer, end_z0, end_zL; K, > 0) about which each
  /// film law h·(T − T∞) is linearised in V: the ambient input is
  ///     u_s = V(T_w) + V'(T_w)·(T∞ − T_w) − T_ref,
  /// so the film flux h·(V − V(T_w) − V'(T_w)(T∞ − T_w)) is exact (to first order) while
  /// the wall is near T_w, however far T∞ is (a 500 K gas on a 330 K bore: V(T∞) instead
  /// would understate the gas heat by ≈ 15 %); with T_w = T∞ it is V(T∞), exact at the
  /// equilibrium T = T∞. Empty: T_w = T∞ on every surface. Set it to the steady wall
  /// temperature of each surface at the design point.
  std::vector<double> film_wall_temp_K;
  double stress_drop_tolerance{1e-6};  ///< stress correction entries below this × the row's
                                       ///< largest are dropped
  // Kalman
  int camera_period_steps{4};            ///< model steps between camera samples (≥ 1); 40 ms
                                         ///< at Δt = 10 ms (a 25 Hz camera)
  double camera_sigma_K{2.0};            ///< IR zone temperature noise, 1σ (K), > 0
  double flux_sigma_W_per_m2{1e4};       ///< zone flux error, 1σ (W/m²), > 0: ≈ 30 % of a
                                         ///< scuffing-level cycle-mean flux under the ring
  double flux_correlation_s{1.0};        ///< its correlation time (s), > 0 (≥ t_cam used)
  double level_sigma_K_per_sqrt_s{0.3};  ///< random walk of the whole field's level (K/√s),
                                         ///< ≥ 0: the uncertain heat balance (films, gas)
};

/// One row of the order table.
struct RomOrderError {
  int order{0};             ///< balanced order r
  double step_error{0.0};   ///< as in step 4 of the file comment (fraction)
  double hankel_tail{0.0};  ///< 2 Σ of the discarded Hankel singular values / the largest
};

/// Everything the online model needs, plain Eigen matrices and metadata (the artefact
/// writer stores it as is). Matrices over "order" are in the reduced coordinates z.
struct ThermalRom {
  std::string schema{"ringguard.thermal_rom/1"};
  // --- metadata
  CylinderGeometry geometry;
  BoreZoneLayout zones;
  ThermalRomOptions options;
  int intermediate_order{0};     ///< dimension of the Krylov (or full) intermediate model
  int order{0};                  ///< state dimension r
  double step_s{0.0};            ///< Δt (s)
  double reference_temp_K{0.0};  ///< T_ref (K)
  double reference_conductivity_W_per_mK{0.0};  ///< k_ref = k(T_ref)
  double transform_exponent{0.0};               ///< p
  std::vector<RomOrderError> error_vs_order;    ///< the table the order was chosen from
  Eigen::VectorXd hankel_singular_values;       ///< of the intermediate model (scaled)
  double steady_state_error{0.0};  ///< max |steady reduced − intermediate| / max steady gain
  // --- inputs: zone fluxes (W/m²), then 4 ambient channels V(T∞_s) − T_ref (K) for the
  //     surfaces inner, outer, end_z0, end_zL
  int zone_count{0};
  Eigen::VectorXd zone_area_m2;  ///< effective area per zone (m²): flux × area = W
  Eigen::MatrixXd zone_bounds;   ///< zone_count × 4: θ_lo, θ_hi (rad), z_lo, z_hi (m)
                                 ///< of the node tributary region the zone covers
  Eigen::Vector4d ambient_K{Eigen::Vector4d::Zero()};    ///< the bcs' T∞ per surface (K)
  Eigen::Vector4d film_wall_K{Eigen::Vector4d::Zero()};  ///< T_w per surface (K), see
                                                         ///< ThermalRomOptions::film_wall_temp_K
  // --- dynamics: z' = A z + B u (continuous), z⁺ = A_d z + B_d u (step Δt, exact ZOH)
  Eigen::MatrixXd system;          ///< A (1/s), order × order
  Eigen::MatrixXd input_rate;      ///< B, order × (zone_count + 4)
  Eigen::MatrixXd transition;      ///< A_d, order × order
  Eigen::MatrixXd input;           ///< B_d, order × (zone_count + 4)
  Eigen::VectorXd uniform_coords;  ///< state of the uniform field V − T_ref = 1 K
  Eigen::MatrixXd basis;           ///< N × order: the field V − T_ref = basis · z (for
                                   ///< checks and the lead's stress FE; not online)
  // --- transform tables (uniform grids): V at T = t0 + i·dt and T at V = v0 + i·dv
  double transform_t0_K{0.0}, transform_dt_K{0.0};
  Eigen::VectorXd transform_V_K;
  double inverse_v0_K{0.0}, inverse_dv_K{0.0};
  Eigen::VectorXd inverse_T_K;
  // --- outputs
  std::vector<int> node_output_fe_node;  ///< FE node of each node output
  std::vector<std::string> node_output_names;
  Eigen::MatrixXd node_output;       ///< n_node × order: V − T_ref at each node output
  std::vector<int> surface_outputs;  ///< node-output indices of the monitoring grid
  std::vector<int> wall_inner_outputs, wall_outer_outputs;  ///< node-output indices
  std::vector<int> camera_row_begin;  ///< CSR, n_camera + 1: the zones' FE nodes and
  std::vector<int> camera_fe_node;    ///< tributary-area weights (sum 1 per zone) —
  std::vector<double> camera_weight;  ///< what camera_output averages
  std::vector<std::string> camera_names;
  int stress_point_count{0};
  std::vector<std::string> stress_names;
  Eigen::MatrixXd stress_output;           ///< 3·points × order (Pa per unit coordinate)
  Eigen::VectorXd stress_offset_Pa;        ///< σ at the uniform field T_ref (Pa)
  std::vector<int> stress_corr_row_begin;  ///< CSR, 3·points + 1
  std::vector<int> stress_corr_output;     ///< surface node-output indices
  std::vector<double> stress_corr_Pa_per_K;
  std::vector<int> stress_temperature_output;  ///< node-output index per point
  // --- Kalman
  int camera_period_steps{0};
  double camera_sigma_K{0.0};
  double flux_sigma_W_per_m2{0.0};
  double flux_correlation_s{0.0};
  double level_sigma_K_per_sqrt_s{0.0};
  Eigen::MatrixXd camera_output;     ///< n_camera × order: H, the zone means of V − T_ref;
                                     ///< the camera temperature is V⁻¹(T_ref + H z) (the
                                     ///< mean taken before the inverse transform: error
                                     ///< second order in the spread within the zone)
  Eigen::MatrixXd kalman_gain;       ///< order × n_camera (per K of V-innovation)
  Eigen::MatrixXd prior_covariance;  ///< order × order: steady-state P (prior)
  double riccati_residual{0.0};      ///< ‖DARE(P) − P‖_F / ‖P‖_F
  int riccati_iterations{0};         ///< doubling steps
  double closed_loop_radius{0.0};    ///< spectral radius of A^M (I − K H) (< 1)
};

/// The default thermal model of the optical engine's sapphire liner. Assumptions (the
/// dissertation gives none of these): wall 10 mm (r_o = 55.5 mm on the 91 mm bore), length
/// 100 mm (stroke 90 mm + top land); mesh 24 × 20 × 4 (12 mm × 5 mm × 2.5 mm); films: gas
/// 400 W/(m²·K) (the engine config's gas_htc) at 343.15 K on the bore, still air 15 W/(m²·K)
/// at 298.15 K outside, the metal spacers 200 W/(m²·K) at 353.15 K (the oil) at both ends;
/// heat-input zones 8 × 4 (45° × 25 mm); monitoring grid every 2nd bore node (30° × 10 mm),
/// wall pairs at every grid point; camera 4 × 4 zones over the full circumference (a single
/// camera sees a sector: narrow the θ range to it).
struct ThermalRomDefaults {
  CylinderGeometry geometry{0.0455, 0.0555, 0.100, 24, 20, 4};
  ThermalBcs bcs;
  BoreZoneLayout zones{8, 4, 0.0, 0.0, 0.0, {}};
  int grid_stride{2};
  int wall_stride{1};
  CameraLayout camera{4, 4, 0.0, 0.0, 0.0, 0.0, false};
  ThermalRomOptions options;
};
ThermalRomDefaults optical_engine_thermal_rom_defaults();

/// The ambient input of surface s (0 inner, 1 outer, 2 end_z0, 3 end_zL) for a film
/// temperature ambient_K: V(T_w) + V'(T_w)(T∞ − T_w) − T_ref (K), V' the table's slope.
double rom_ambient_input_K(const ThermalRom& rom, int surface, double ambient_K);

/// V(T) on the transform grid: the forward and inverse tables of `rom` (K).
double rom_transform_K(const ThermalRom& rom, double temp_K);
double rom_inverse_transform_K(const ThermalRom& rom, double v_K);

/// Builds the reduced model of fe (its mesh, material and bcs; bcs().inner.flux_node_W_per_m2
/// is ignored — the flux enters through the zones) with the outputs asked for, the order
/// chosen from options.error_target.
ThermalRom build_thermal_rom(const CylinderThermalFe& fe, const BoreZoneLayout& zones,
                             const ThermalRomOutputs& outputs, const ThermalRomOptions& options);

/// The same at a prescribed balanced order (no selection; error_vs_order has that one row);
/// order = 0 keeps the intermediate model unbalanced — with N ≤ full_node_limit that is the
/// full FE system, exactly (in its own eigen-coordinates).
ThermalRom build_thermal_rom_with_order(const CylinderThermalFe& fe, const BoreZoneLayout& zones,
                                        const ThermalRomOutputs& outputs,
                                        const ThermalRomOptions& options, int order);

/// Offline simulation of the reduced model (for studies and tests; the online kernel is
/// models/sapphire_risk.hpp): one exact step from state z with zone fluxes u (W/m²) and the
/// rom's ambient temperatures.
Eigen::VectorXd rom_step(const ThermalRom& rom, const Eigen::VectorXd& state,
                         const Eigen::VectorXd& zone_flux_W_per_m2);
/// State of a uniform temperature field (K).
Eigen::VectorXd rom_uniform_state(const ThermalRom& rom, double temp_K);
/// Steady state for constant zone fluxes (W/m²) and the rom's ambient temperatures.
Eigen::VectorXd rom_steady_state(const ThermalRom& rom, const Eigen::VectorXd& zone_flux_W_per_m2);
/// Node-output temperatures (K) of a state (transform inverted node by node).
Eigen::VectorXd rom_node_temperatures_K(const ThermalRom& rom, const Eigen::VectorXd& state);
/// Camera zone temperatures (K): V⁻¹ of the zone means of V (see camera_output).
Eigen::VectorXd rom_camera_temperatures_K(const ThermalRom& rom, const Eigen::VectorXd& state);
/// Stresses (Pa) of a state, with the surface-node transform correction.
Eigen::VectorXd rom_stresses_Pa(const ThermalRom& rom, const Eigen::VectorXd& state);
/// Full nodal temperature field (K) reconstructed from a state (N values).
Eigen::VectorXd rom_field_K(const ThermalRom& rom, const Eigen::VectorXd& state);

/// Risk limits for the online model, owning the strength table (the defaults: PHYSICS.md's
/// design minima and the assumptions documented in models::SapphireRiskLimits).
struct SapphireLimitsConfig {
  models::SapphireRiskLimits limits{};  ///< its two spans are ignored (set from below)
  std::vector<double> strength_temps_K{models::kSapphireStrengthTemps_K.begin(),
                                       models::kSapphireStrengthTemps_K.end()};
  std::vector<double> strength_Pa{models::kSapphireStrength_Pa.begin(),
                                  models::kSapphireStrength_Pa.end()};
};

/// The reduced model in the online layout: copies of a ThermalRom's matrices
/// and the limits, and a models::SapphireRomView over them (what the artefact loader will
/// provide over mapped memory).
class ThermalRomOnline {
 public:
  explicit ThermalRomOnline(const ThermalRom& rom, SapphireLimitsConfig limits = {});
  /// Spans into this object: valid while it lives (moving it keeps them valid, vectors
  /// keep their buffers; it cannot be copied).
  [[nodiscard]] models::SapphireRomView view() const;
  ThermalRomOnline(const ThermalRomOnline&) = delete;
  ThermalRomOnline& operator=(const ThermalRomOnline&) = delete;
  ThermalRomOnline(ThermalRomOnline&&) = default;
  ThermalRomOnline& operator=(ThermalRomOnline&&) = default;
  ~ThermalRomOnline() = default;

 private:
  models::SapphireRomView base_;  // counts and scalars; spans filled by view()
  SapphireLimitsConfig limits_;
  std::vector<double> transition_, input_, uniform_, node_output_, camera_output_, gain_;
  std::vector<double> stress_output_, stress_offset_, stress_corr_, transform_v_, inverse_t_;
  std::vector<int> node_fe_, surface_, wall_in_, wall_out_, corr_begin_, corr_node_, stress_t_;
};

/// Solves the filter DARE P = A P Aᵀ − A P Hᵀ (H P Hᵀ + R)⁻¹ H P Aᵀ + Q by structure-preserving
/// doubling (Q symmetric PSD, R SPD, (A, H) detectable). Returns P; iterations and the
/// relative residual through the pointers. Throws std::runtime_error when the residual
/// stays above 1e-8.
Eigen::MatrixXd solve_filter_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& h,
                                  const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                                  int* iterations = nullptr, double* residual = nullptr);

}  // namespace ringguard::offline
