// The engine configuration: everything the offline solvers and (later) the daemon need to
// know about one engine, as plain values in SI units. Read from TOML by
// tools/config/engine_config_toml.hpp (which reports file, line, key, value and accepted
// range); validate() here checks the cross-field rules once more for configurations built
// in code. The accepted range of every field is stated in its comment and enforced by
// validate().
//
// Coordinates: crank angle θ in degrees, 0–720, 0 = TDC intake. Bore circumferential angle
// φ from the thrust side (rad, 0–2π, dissertation Fig. 12); bore axial position z measured
// down from the top of the bore (the cylinder-head deck), in m. The ring face coordinate
// x runs from the ring's top edge (ring_face.hpp).
//
// Setup-time type: vectors are allowed (nothing here is touched on the RT path).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ringguard/models/greenwood_tripp.hpp"
#include "ringguard/models/lubricant.hpp"
#include "ringguard/models/wear.hpp"

namespace ringguard::models {

/// A 1-D table y(x): x strictly increasing, linear interpolation, clamped outside
/// (extrapolation policy: hold the end values). The units of x and y are those of the field
/// that holds the table (its name and comment say them).
struct Table1D {
  std::vector<double> x;
  std::vector<double> y;
  [[nodiscard]] bool empty() const noexcept { return x.empty(); }
  /// y at xq: linear between the bracketing points, exactly y[i] at x[i], y.front() for
  /// xq ≤ x.front(), y.back() for xq ≥ x.back() (a one-point table is a constant). NaN for a
  /// NaN xq or an empty table. Requires a table that validate() accepts (x strictly
  /// increasing, x and y of equal length; with unequal lengths only the common prefix is
  /// read). Performs no heap allocation.
  [[nodiscard]] double at(double xq) const noexcept;
};

/// A map v(φ, z) over the bore surface on a rectangular grid (a measured bore temperature,
/// distortion or oil-film map, e.g. from the optical engine's IR camera or LIF images).
/// Periodic in φ: linear between neighbouring angles, across the seam from the last angle to
/// the first + 2π (one angle: constant in φ). In z: linear, clamped outside (hold the end
/// rows), like Table1D. The unit of v is that of the field that holds the map.
struct BoreMap {
  std::vector<double> angle_rad;  ///< φ grid (rad), strictly increasing, within [0, 2π)
  std::vector<double> z_m;        ///< z grid (m), strictly increasing, 0 … 1
  std::vector<double> value;      ///< v at (angle_rad[i], z_m[j]) in value[j·angle_rad.size() + i]
  [[nodiscard]] bool empty() const noexcept { return value.empty(); }
  /// v at (φ, z), φ any finite angle (wrapped into [0, 2π)). NaN for a NaN or infinite φ, a
  /// NaN z, or an empty map. Requires a map that validate() accepts (grids strictly
  /// increasing, value.size() = angles × z). Performs no heap allocation.
  [[nodiscard]] double at(double phi_rad, double z_m) const noexcept;
};

struct EngineGeometry {
  double bore_m{0.091};            ///< 0.02 … 0.5
  double stroke_m{0.090};          ///< 0.02 … 0.5 (nominal: 2 × crank radius)
  double conrod_m{0.1692};         ///< > stroke/2 + |pin offset|, ≤ 2
  double pin_offset_m{0.0};        ///< |e| < 0.1 bore; sign as in kinematics.hpp
  double compression_ratio{9.0};   ///< 1.5 … 30 (motored cylinder-pressure model)
  double top_ring_tdc_z_m{0.005};  ///< axial position of the ring's top edge at TDC, 0 … stroke

  /// Crank radius r = stroke/2 (m), as kinematics.hpp's CrankGeometry takes it.
  [[nodiscard]] double crank_radius_m() const noexcept { return 0.5 * stroke_m; }
};

/// kSplit: the real ring, its gap at the anti-thrust side (φ = π); kClosed: an idealised
/// closed ring, rotationally invariant — for symmetry studies (it cannot breathe).
enum class RingTopology : std::uint8_t { kSplit, kClosed };

struct RingConfig {
  double axial_width_m{1.2e-3};        ///< b, 2e-4 … 1e-2
  double radial_thickness_m{3.5e-3};   ///< a, 5e-4 … 2e-2
  double crown_height_m{6e-6};         ///< barrel δ, 0 … 1e-4
  double crown_offset_m{0.0};          ///< |offset| < b/2
  std::vector<double> profile_drop_m;  ///< optional measured drop at evenly spaced points
                                       ///< (2 … 64, each |g| ≤ 1e-4); replaces the barrel
                                       ///< when given
  double free_gap_m{0.0};              ///< free end gap (m), 0 … 0.1 bore; or use tension
  double tangential_tension_N{0.0};    ///< tangential tension (N), 0 … 500; exactly one of
                                       ///< gap and tension > 0 (at most one when the elastic
                                       ///< pressure is given)
  double elastic_pressure_Pa{0.0};     ///< derived by the ring FE when 0; otherwise given,
                                       ///< 0 … 1e7
  double youngs_modulus_Pa{210e9};     ///< 5e10 … 5e11
  double poisson_ratio{0.3};           ///< 0 … 0.5
  RingTopology topology{RingTopology::kSplit};  ///< the ring FE's shape (offline/ring_fe.hpp)
  WearMaterial wear{kNitridedSteelRing};        ///< is_valid(wear)
};

/// One bore distortion order: radial deviation A(z)·cos(n(φ − φ0(z))), outward positive,
/// with A(z) = amplitude_m · axial_scale(z) and φ0(z) = phase_rad + axial_phase_rad(z).
struct DistortionOrder {
  int order{2};             ///< 0 … 12 (0 = uniform expansion)
  double amplitude_m{0.0};  ///< |A| ≤ 1e-4 at the reference; scaled by the axial table
  double phase_rad{0.0};    ///< φ0, finite
  Table1D axial_scale;      ///< optional factor (finite) vs z (m); empty = 1 everywhere
  Table1D axial_phase_rad;  ///< optional phase added to phase_rad (rad, finite) vs z (m);
                            ///< empty = 0 everywhere
};

/// A local hot spot on the bore: Gaussian bump of amplitude ΔT, widths are 1/e half-widths.
struct HotSpot {
  double angle_rad{0.0};        ///< φ of its centre, 0 … 2π
  double axial_m{0.0};          ///< z of its centre, 0 … 1
  double amplitude_K{0.0};      ///< 0 … 500
  double width_angle_rad{0.1};  ///< > 0 … π
  double width_axial_m{0.003};  ///< > 0 … 1
};

struct BoreConfig {
  double youngs_modulus_Pa{345e9};          ///< bore material (sapphire default), 5e10 … 1e12
  double poisson_ratio{0.27};               ///< 0 … 0.5
  double sigma_m{0.2e-6};                   ///< composite roughness σ, 0 … 1e-5
  double sigma_beta_eta{0.04};              ///< 0 … 1 (excluded 0)
  double sigma_over_beta{1e-3};             ///< 0 … 1 (excluded 0)
  double boundary_friction{0.1};            ///< μ_b, 0 … 1
  WearMaterial wear{kSapphireBore};         ///< is_valid(wear)
  std::vector<DistortionOrder> distortion;  ///< Fourier orders; or distortion_map_m
  BoreMap distortion_map_m;     ///< optional measured radial deviation (m, outward), |d| ≤ 1e-4;
                                ///< replaces the orders (giving both is refused)
  Table1D temperature_axial_K;  ///< bore temperature vs z (m), z 0 … 1, T 200 … 1000;
                                ///< exactly one of it and temperature_map_K
  std::vector<HotSpot> hot_spots;     ///< added to temperature_axial_K (not with the map)
  BoreMap temperature_map_K;          ///< measured bore temperature (K), 200 … 1000; replaces the
                                      ///< axial profile and the hot spots
  double gas_htc_W_per_m2K{400.0};    ///< gas-side heat transfer coefficient for h_D
                                      ///< (Chilton–Colburn), 1 … 1e5 (assumption)
  double gas_density_kg_per_m3{1.2};  ///< in the combustion chamber, for h_D, > 0
  double gas_cp_J_per_kgK{1100.0};    ///< > 0
  double gas_lewis_number{1.0};       ///< > 0

  /// Bore temperature (K) at (φ, z): temperature_map_K when given, otherwise
  /// temperature_axial_K(z) plus every hot spot ΔT·exp(−(Δφ/w_φ)² − (Δz/w_z)²), Δφ wrapped
  /// into [−π, π). NaN when neither is given. Performs no heap allocation.
  [[nodiscard]] double temperature_K(double phi_rad, double z_m) const noexcept;
  /// Radial bore distortion (m, outward) at (φ, z): distortion_map_m when given, otherwise
  /// the sum of the orders (0 without any). Performs no heap allocation.
  [[nodiscard]] double distortion_m(double phi_rad, double z_m) const noexcept;
};

struct OilConfig {
  Lubricant lubricant{};  ///< is_valid(lubricant)
  OilSpecies species{OilSpecies::kSqualane};
  double temperature_K{373.15};  ///< oil temperature where not given by the bore, 250 … 500
};

enum class CylinderPressureModel : std::uint8_t { kTable, kMotoredPolytropic };
/// Where the film supplied to the ring on an upstroke comes from: the bore film state the
/// cycle solver carries (kBoreState), supply_constant_m (kConstant), a measured map
/// supply_map_m (kMap, e.g. LIF data), or unlimited oil (kFlooded).
enum class SupplyMode : std::uint8_t { kBoreState, kConstant, kFlooded, kMap };

struct OperatingPoint {
  double speed_rpm{1500.0};          ///< 50 … 20000
  double intake_pressure_Pa{115e3};  ///< absolute, 1e4 … 1e6
  CylinderPressureModel pressure_model{CylinderPressureModel::kMotoredPolytropic};
  double polytropic_index{1.32};         ///< 1 … 1.67
  Table1D cylinder_pressure_Pa;          ///< absolute vs crank angle (deg) for kTable
                                         ///< (required then; ignored otherwise)
  double ambient_pressure_Pa{101325.0};  ///< crankcase / below-ring reference, absolute,
                                         ///< 1e4 … 1e6
  double back_pressure_factor{1.0};      ///< ring back pressure = factor × cylinder gauge,
                                         ///< 0 … 2
  Table1D back_pressure_Pa;              ///< optional absolute vs crank angle; replaces it
  double below_ring_factor{0.2};         ///< pressure under the ring = factor × cylinder
                                         ///< gauge, 0 … 1
  Table1D piston_tilt_rad;               ///< optional vs crank angle (deg), |tilt| < 0.1
  Table1D piston_lateral_m;              ///< optional lateral (secondary) displacement of the
                                         ///< piston axis towards the thrust side (φ = 0) vs
                                         ///< crank angle (deg), |y| ≤ 1e-3
  // Every crank-angle table must cover 0 … 720° (first x ≤ 0, last x ≥ 720); pressures in
  // them are > 0 … 1e8 Pa absolute.
  SupplyMode supply{SupplyMode::kBoreState};
  double supply_constant_m{2e-6};  ///< for kConstant, 0 … 1e-4
  BoreMap supply_map_m;            ///< for kMap (required then; ignored otherwise): supplied
                                   ///< film (m) vs bore (φ, z), 0 … 1e-4
};

struct Numerics {
  double crank_step_deg{0.5};               ///< 0.01 … 5; 720 must be a whole number of steps
  int nodes_around{91};                     ///< ring FE nodes, 12 … 361
  int nodes_across{101};                    ///< section nodes, 5 … 401
  int bore_axial_nodes{120};                ///< bore grid over the swept band, 10 … 2000
  double tolerance{1e-6};                   ///< relative load residual per node, 1e-12 … 1e-2
  double coupling_tolerance{1e-7};          ///< ring compliance coupling, relative film change,
                                            ///< 1e-12 … 1e-2
  int max_cycles{10};                       ///< 1 … 100
  double repeat_tolerance{1e-4};            ///< bore film state relative change that ends the run,
                                            ///< 1e-12 … 1e-1
  std::string boundary{"half-sommerfeld"};  ///< or "reynolds"
};

/// Gas-side heat transfer correlation of the motored cylinder (offline/thermal_loads.hpp):
/// Hohenberg (1979) or Woschni (1967) without its combustion term.
enum class GasCorrelation : std::uint8_t { kHohenberg, kWoschni };

/// The sapphire cylinder as a thermal body (the optical engine's liner, dissertation §6.7.2)
/// and the limits the thermal risk is judged by. `enabled = false` (the default, and what the
/// TOML loader sets when the file has no [sapphire] table) means the engine has no sapphire
/// cylinder (an iron bore): nothing reads the other fields then, but their ranges are still
/// checked so that a disabled table cannot hide a typo. The cross-field rules (the cylinder
/// must hold the ring's swept band) apply only when enabled.
///
/// Axial coordinate: the thermal mesh's z (thermal_fe.hpp, 0 … length_m) is the bore z of the
/// file comment (down from the deck, the coordinate of geometry.top_ring_tdc_z_m and of the
/// cycle solver's ring_z_m) minus top_end_z_m. The mesh's θ is the bore φ (from the thrust
/// side, same sense).
struct SapphireConfig {
  bool enabled{false};             ///< true: the bore is this sapphire cylinder
  double wall_thickness_m{0.012};  ///< radial wall (outer radius = bore/2 + this), 1e-3 … 0.1 m
  /// Axial length, 0.01 … 1 m; with top_end_z_m it must hold the ring's swept band (enabled).
  double length_m{0.120};
  /// Bore z of the top end face, −1 … 1 m; ≤ geometry.top_ring_tdc_z_m (enabled).
  double top_end_z_m{0.0};
  double outer_htc_W_per_m2K{20.0};     ///< outside to the cell, 0 (adiabatic) … 1e4 W/(m²·K)
  double outer_ambient_K{298.15};       ///< test-cell air, 200 … 500 K
  double top_end_htc_W_per_m2K{300.0};  ///< top face (mesh z = 0) to the head, 0 … 1e5 W/(m²·K)
  double top_end_temperature_K{333.15};    ///< the head, 200 … 1000 K
  double bottom_end_htc_W_per_m2K{300.0};  ///< bottom face (z = L) to the block, 0 … 1e5 W/(m²·K)
  double bottom_end_temperature_K{353.15};                   ///< the block, 200 … 1000 K
  GasCorrelation gas_correlation{GasCorrelation::kWoschni};  ///< hohenberg or woschni
  /// Charge temperature at intake-valve closing (BDC): trapped mass and gas T, 200 … 500 K.
  double intake_temperature_K{300.15};
  /// Share of the ring's friction heat that enters the bore (the rest the ring), 0 … 1.
  double friction_to_bore_fraction{0.45};
  int mesh_n_theta{72};                        ///< thermal FE elements around, 8 … 720
  int mesh_n_z{60};                            ///< elements along the axis, 2 … 2000
  int mesh_n_r{4};                             ///< elements through the wall, 1 … 64
  double thermal_time_step_s{0.5};             ///< thermal model's step, 1e-4 … 600 s
  double surface_temperature_limit_K{423.15};  ///< bore or outer surface, 250 … 2000 K
  double through_wall_delta_limit_K{70.0};  ///< |T_inner − T_outer| at a (θ, z), > 0 … 500 K
  double heating_rate_limit_K_per_s{5.0};   ///< |dT/dt| of a surface node, > 0 … 1000 K/s
  /// Design tensile strength (Pa, > 0 … 1e10) vs temperature (K, 200 … 2300), 1 … 64 points.
  Table1D tensile_strength_Pa{{293.15, 773.15}, {400e6, 275e6}};
  double safety_factor{2.0};  ///< allowed stress = strength(T) / this, 1 … 10
  int ir_zones_around{8};     ///< IR camera zones around the bore, 1 … 360
  int ir_zones_axial{10};     ///< IR camera zones along the cylinder, 1 … 500
  double ir_noise_K{1.0};     ///< 1σ noise of one zone's temperature, 0 … 50 K

  /// Outer radius (m) for a bore of bore_m: bore_m/2 + wall_thickness_m.
  [[nodiscard]] double outer_radius_m(double bore_m) const noexcept {
    return 0.5 * bore_m + wall_thickness_m;
  }
};

// ---------------------------------------------------------------------------------------
// The real-time side ([loop], [guard], [inputs]; rt/README.md). These are the daemon's run
// settings: they are not part of canonical_text()/config_hash() (tools/config), so changing a
// guard limit does not invalidate an artefact made from the same engine.

/// Guard levels, ordered: a higher value is a more severe level.
enum class GuardLevel : std::uint8_t { kOk = 0, kWarn = 1, kAlarm = 2, kShutdown = 3 };

/// What the loop does when a step overruns (ends after the next deadline): kSkip counts it
/// and skips the deadlines already passed (the next step runs at the first grid deadline
/// after the overrun); kCount counts it and keeps the deadline grid (the missed steps run
/// back to back); kEscalate is kSkip and, after overrun_escalate_count overruns within the
/// last overrun_window_steps steps, raises the guard's loop health to overrun_level.
enum class OverrunPolicy : std::uint8_t { kSkip, kCount, kEscalate };

struct LoopConfig {
  double step_period_s{100e-6};  ///< fixed step, 50e-6 … 1e-3 s
  OverrunPolicy overrun_policy{OverrunPolicy::kEscalate};
  int overrun_escalate_count{10};                ///< N, 1 … overrun_window_steps
  int overrun_window_steps{10000};               ///< M (steps; 1 s at 100 µs), 1 … 1000000
  GuardLevel overrun_level{GuardLevel::kAlarm};  ///< loop health level, warn … shutdown
  double histogram_bin_s{1e-6};  ///< latency / compute histogram bin width, 1e-8 … 1e-4 s
  int histogram_bins{2000};      ///< bins (the last one collects overflow), 10 … 1000000
  /// Telemetry (film, wear, sapphire records) every this long, rounded to whole steps:
  /// step_period_s … 10 s.
  double telemetry_period_s{0.01};
  /// Guard status on every change and at least this often: step_period_s … 10 s.
  double status_period_s{0.1};
  /// Loop statistics record this often: step_period_s … 60 s.
  double health_period_s{1.0};
  /// The RT thread (ringguardd; replay runs without): SCHED_FIFO priority 1 … 99, the CPU it
  /// is pinned to (−1: not pinned; 0 … 1023), mlockall of current and future pages. Each is
  /// tried and reported; one not permitted is a warning, not a failure.
  int rt_priority{80};
  int cpu{-1};
  bool lock_memory{true};
  /// Wake-up latency the CPUs may add by idling (PM QoS, /dev/cpu_dma_latency, held while
  /// the process runs): 0 keeps them out of deep idle states, as cyclictest does; −1 leaves
  /// the host's setting. −1 … 100000 µs.
  int cpu_dma_latency_us{0};
};

/// One guard level of one quantity. The level's condition holds while the value is beyond
/// the threshold (above it for a quantity that alarms HIGH, below for one that alarms LOW);
/// the level becomes active once the condition has held for on_delay_s without a break, and
/// clears when the value is back past threshold ∓ deadband (the clearing point).
struct GuardLimit {
  bool enabled{true};      ///< false: this level is not monitored for this quantity
  double threshold{0.0};   ///< in the quantity's unit (GuardConfig); its range there
  double on_delay_s{0.0};  ///< 0 … 60 s
  double deadband{0.0};    ///< ≥ 0, in the quantity's unit; the clearing point stays in its range
};

struct GuardQuantityConfig {
  GuardLimit warn;
  GuardLimit alarm;
  GuardLimit shutdown;
  /// Level taken at once (no on-delay) when the value is NaN, infinite or outside the
  /// quantity's range: alarm or shutdown, never lower.
  GuardLevel invalid_level{GuardLevel::kAlarm};
};

/// Per quantity its unit, direction and the range of its thresholds. Stricter levels must be
/// nested in looser ones: for a HIGH quantity warn < alarm < shutdown thresholds and the
/// clearing points (threshold − deadband) non-decreasing in the same order; for a LOW one the
/// mirror image. Disabled levels are skipped in that check. The sapphire quantities are
/// monitored only when [sapphire] is enabled, and then their strictest enabled threshold may
/// not exceed the [sapphire] limit (surface, through-wall ΔT, heating rate; stress ratio ≤ 1).
struct GuardConfig {
  /// Minimum film ratio h_min/σ over the ring's nodes, LOW, 0 … 100 (dimensionless).
  GuardQuantityConfig film_ratio{{true, 1.0, 0.020, 0.2},
                                 {true, 0.7, 0.040, 0.2},
                                 {true, 0.5, 0.080, 0.2},
                                 GuardLevel::kAlarm};
  /// Share of the ring load carried by asperity contact, HIGH, 0 … 1 (dimensionless).
  GuardQuantityConfig asperity_share{{true, 0.3, 0.020, 0.05},
                                     {true, 0.5, 0.040, 0.05},
                                     {true, 0.7, 0.080, 0.05},
                                     GuardLevel::kAlarm};
  /// Highest Archard wear depth rate on the bore, HIGH, 0 … 1e-6 m/s.
  GuardQuantityConfig wear_rate{{true, 2e-12, 0.100, 0.5e-12},
                                {true, 1e-11, 0.100, 2e-12},
                                {true, 5e-11, 0.200, 1e-11},
                                GuardLevel::kAlarm};
  /// Highest sapphire surface temperature, HIGH, 250 … 2000 K.
  GuardQuantityConfig surface_temperature{{true, 403.15, 1.0, 3.0},
                                          {true, 413.15, 0.5, 3.0},
                                          {true, 423.15, 0.2, 3.0},
                                          GuardLevel::kAlarm};
  /// Largest through-wall |T_inner − T_outer|, HIGH, 0 … 500 K.
  GuardQuantityConfig through_wall_delta{
      {true, 50.0, 1.0, 3.0}, {true, 60.0, 0.5, 3.0}, {true, 70.0, 0.2, 3.0}, GuardLevel::kAlarm};
  /// Thermal stress over the allowed stress (strength(T)/safety factor), HIGH, 0 … 10.
  GuardQuantityConfig stress_ratio{
      {true, 0.7, 0.5, 0.05}, {true, 0.85, 0.2, 0.05}, {true, 1.0, 0.1, 0.05}, GuardLevel::kAlarm};
  /// Highest |dT/dt| of a sapphire surface node, HIGH, 0 … 1000 K/s.
  GuardQuantityConfig heating_rate{
      {true, 3.0, 1.0, 0.5}, {true, 4.0, 0.5, 0.5}, {true, 5.0, 0.2, 0.5}, GuardLevel::kAlarm};
  /// Level of an input channel that is invalid (rt/inputs.hpp), taken within one step:
  /// alarm or shutdown.
  GuardLevel invalid_input_level{GuardLevel::kAlarm};
};

/// kRequired: no sample, or a stale one, makes the channel invalid. kOptional: no sample or
/// a stale one means "absent" (the loop uses its model, e.g. the motored pressure); a sample
/// that fails a check still makes it invalid. kOff: not read.
enum class InputMode : std::uint8_t { kRequired, kOptional, kOff };

/// Checks of one input channel, in the channel's unit (InputsConfig says which).
struct InputChannelConfig {
  InputMode mode{InputMode::kRequired};
  double min{0.0};             ///< lowest plausible value; finite, < max
  double max{1.0};             ///< highest plausible value; finite
  double max_rate_per_s{0.0};  ///< highest plausible |dv/dt| between samples; 0: not checked; ≥ 0
  double stale_after_s{1.0};   ///< a sample older than this is stale; step period … 60 s
};

/// The crank-angle encoder channel and its tracker (rt/crank_tracker.hpp). Always required.
struct CrankInputConfig {
  double stale_after_s{0.002};     ///< encoder lost after this without a sample, step … 1 s
  double jump_tolerance_deg{2.0};  ///< a sample this far from the prediction is a jump, > 0 … 90
  double slip_tolerance{0.05};     ///< |ω_encoder − ω_speed|/ω_speed for a slip, > 0 … 1
  double slip_time_constant_s{0.02};  ///< filter of the encoder speed for the slip test, > 0 … 10 s
  int reacquire_samples{3};           ///< consistent samples before valid again, 1 … 1000
};

/// Most IR zones the real-time input carries (rt/inputs.hpp IrFrame); with [sapphire] enabled
/// and the ir_zones channel not off, ir_zones_around × ir_zones_axial must not exceed it.
inline constexpr int kMaxOnlineIrZones = 256;

struct InputsConfig {
  CrankInputConfig crank_angle;
  /// rpm; rpm/s.
  InputChannelConfig speed{InputMode::kRequired, 0.0, 3000.0, 20000.0, 0.020};
  /// Pa absolute; rate not used. Optional: modelled from the intake pressure when absent.
  InputChannelConfig cylinder_pressure{InputMode::kOptional, 1e3, 2e7, 0.0, 0.010};
  /// K; K/s.
  InputChannelConfig oil_temperature{InputMode::kRequired, 253.15, 453.15, 5.0, 1.0};
  /// K; K/s.
  InputChannelConfig coolant_temperature{InputMode::kOptional, 253.15, 393.15, 5.0, 1.0};
  /// K per zone; K/s per zone.
  InputChannelConfig ir_zones{InputMode::kOptional, 253.15, 773.15, 50.0, 0.5};
  /// m; m/s.
  InputChannelConfig supplied_film{InputMode::kOptional, 0.0, 1e-4, 0.0, 0.5};
};

struct EngineConfig {
  std::string name{"engine"};  ///< non-empty, no control characters
  EngineGeometry geometry;
  RingConfig ring;
  BoreConfig bore;
  OilConfig oil;
  OperatingPoint operating;
  Numerics numerics;
  SapphireConfig sapphire;  ///< disabled unless the engine has a sapphire cylinder
  LoopConfig loop;          ///< the real-time loop's step and overrun policy
  GuardConfig guard;        ///< guard levels per monitored quantity
  InputsConfig inputs;      ///< input channel checks
};

/// One problem with a configuration: the key path (e.g. "ring.axial_width_m"), the value
/// as text and what is accepted.
struct ConfigIssue {
  std::string key;
  std::string value;
  std::string accepted;
};

/// Every range stated above plus the cross-field rules: conrod > stroke/2 + |pin offset|;
/// |pin offset| < 0.1 bore; top-ring z ≤ stroke; |crown offset| < b/2; free gap ≤ 0.1 bore;
/// exactly one of free gap and tension > 0 unless the elastic pressure is given (then at
/// most one); profile 0 or 2 … 64 points; 720/crank_step a whole number within 1e-9; tables
/// with finite, strictly increasing x and as many y as x; maps with strictly increasing
/// grids and angles × z values; the lubricant, both wear materials and the enums valid;
/// exactly one of the bore temperature table and map, hot spots only with the table;
/// distortion orders or a distortion map, not both; numerics.boundary "half-sommerfeld" or
/// "reynolds"; kTable with a cylinder-pressure table covering 0 … 720°; kMap with a supply
/// map; the sapphire ranges always, and when it is enabled: top_end_z_m ≤ top_ring_tdc_z_m and
/// top_end_z_m + length_m ≥ top_ring_tdc_z_m + actual stroke (kinematics.hpp) + ring width
/// (the ring's swept band lies on the cylinder); the [loop], [guard] and [inputs] ranges and
/// rules stated at their structs (nested guard levels, sapphire limits, staleness ≥ one step,
/// IR zone count).
/// Empty when valid; otherwise one issue per problem, in field order, keyed in struct terms
/// ("ring.wear.hardness_Pa", "bore.hot_spots[2].angle_rad", "bore.temperature_axial_K.y[3]")
/// with the value in SI as the struct holds it. Setup-time (allocates).
[[nodiscard]] std::vector<ConfigIssue> validate(const EngineConfig& c);

/// "invalid engine configuration:" and one line "  key = value (accepted: …)" per issue;
/// empty for no issues. The message every consumer of a configuration gives.
[[nodiscard]] std::string issues_text(const std::vector<ConfigIssue>& issues);

}  // namespace ringguard::models
