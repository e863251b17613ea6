// Online thermal risk of the sapphire cylinder: the reduced conduction model built offline
// (offline/thermal_rom.hpp) stepped at its sub-rate, corrected from IR-camera zone
// temperatures, and the risk index the guard watches.
//
// Model. State z (order values): the transformed temperature field V − T_ref ≈ basis · z,
// V(T) = T_ref + ∫_{T_ref}^{T} (k/k_ref)^p (see thermal_rom.hpp). One step of Δt:
//     z⁺ = A_d z + B_d u,   u = [zone heat fluxes (W/m²) ; V(T∞_s) − T_ref for the 4 films],
// exact for fluxes constant over the step: pass the mean flux of the sub-step (e.g. the
// 100 loop steps of 100 µs in the default 10 ms sub-step, time-weighted).
// Outputs, after every step and correction:
//   - node temperatures T_i = V⁻¹(T_ref + row_i · z) at the monitoring grid, the wall pairs
//     and the stress points (the inverse transform by table, linear in V between points);
//   - stresses: per critical point the in-plane components (σ_a, σ_b, τ_ab) =
//     S z + σ₀ + Σ_P s_a (T_a − V_a) (the transform correction at the surface nodes), and
//     the largest in-plane principal stress σ₁ = (σ_a+σ_b)/2 + √(((σ_a−σ_b)/2)² + τ_ab²);
//   - heating rate per monitoring node: the rate of an exponentially weighted history with
//     time constant τ (heating_rate_window_s), exact for a linear ramp, so that the ring's
//     passing at 25–50 Hz does not read as a heating rate; IR corrections move the history
//     with the temperature and do not count as heating.
// IR correction (a camera frame): innovation per valid zone ν = (y − ŷ)·dV/dT(ŷ), ŷ the
// model's zone temperature V⁻¹(T_ref + H z); z += K ν with the offline steady-state gain
// (designed for a frame every offline::ThermalRom::camera_period_steps steps — call correct()
// at that cadence, after the step that ends the frame — and all zones). A zone flagged
// invalid or non-finite is left out (its gain column unused: suboptimal but still a
// correction towards the data). There is deliberately no innovation gate: a hot spot the
// heat input misses (scuffing) shows as a large innovation, and rejecting it would hide it.
//
// Risk index = the largest of
//   surface temperature   (T − base)/(T_limit − base)        (base 0 K: T/T_limit)
//   thermal stress        max(σ₁, 0)/(σ_t(T)/safety factor)  (σ_t by table at the point's T)
//   through-wall ΔT       |T_inner − T_outer|/ΔT_limit
//   heating rate          |dT/dt|/rate limit                  (cooling shock puts the bore
//                                                              surface in tension: counted)
// with the criterion and the place (index in that criterion's list, and its FE node).
//
// Sized once at construction (allocation); every other call is noexcept, allocates nothing,
// takes no lock and does no I/O. Status codes, never exceptions. SI units; temperatures K.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace ringguard::models {

/// Film (ambient) inputs: inner bore, outer surface, end z = 0, end z = L.
inline constexpr int kSapphireAmbientInputs = 4;

/// Tensile strength of sapphire, design minima (PHYSICS.md): 400 MPa at 20 °C, 275 MPa at
/// 500 °C; linear in between, held constant outside (flagged kOutOfTableRange).
inline constexpr std::array<double, 2> kSapphireStrengthTemps_K{293.15, 773.15};
inline constexpr std::array<double, 2> kSapphireStrength_Pa{400e6, 275e6};

/// Limits of the risk criteria. Defaults are assumptions, stated with their reason.
struct SapphireRiskLimits {
  /// Surface temperature limit (K). Assumption: 200 °C — the engine oil (5W-30, flash point
  /// ≈ 220 °C) and the elastomer seals at the liner ends, not the sapphire, set it.
  double surface_temp_limit_K{473.15};
  /// Base of the temperature ratio (K), < the limit: (T − base)/(limit − base); 0 gives the
  /// literal T/T_limit of absolute temperatures.
  double temp_ratio_base_K{0.0};
  /// Through-wall ΔT limit (K). Assumption: the thermal-shock scale R ≈ 140 K (PHYSICS.md)
  /// over the default safety factor 3.
  double wall_dT_limit_K{140.0 / 3.0};
  /// Heating-rate limit (K/s). Assumption: a 10 mm wall heated from one side at rate β
  /// carries ΔT ≈ β L²/(2α) ≈ 3.4 s × β through it, so 10 K/s ≈ 34 K, below the ΔT limit.
  double heating_rate_limit_K_per_s{10.0};
  double heating_rate_window_s{0.2};  ///< τ of the heating-rate history (s), > 0: 5 crank
                                      ///< revolutions at 1500 rpm
  double safety_factor{3.0};          ///< allowable = σ_t(T)/safety_factor, ≥ 1. Assumption:
                                      ///< 3 on the design-minimum strength of a brittle part
  std::span<const double> strength_temps_K;  ///< ascending, ≥ 2 points, finite
  std::span<const double> strength_Pa;       ///< same size, finite, > 0
};

/// A const view over the reduced-model data: what the artefact loader maps, or what
/// offline::ThermalRomOnline::view() gives. Matrices column-major (Eigen's layout: entry
/// (i, j) at [j·rows + i]). n_in = zone_count + 4.
struct SapphireRomView {
  int order{0};                                ///< state dimension, ≥ 1
  int zone_count{0};                           ///< heat-input zones, ≥ 1
  int node_count{0};                           ///< node outputs, ≥ 1
  int camera_count{0};                         ///< IR-camera zones, ≥ 0
  int stress_point_count{0};                   ///< critical points (3 stress rows each), ≥ 0
  double step_s{0.0};                          ///< Δt of one step (s), > 0
  double reference_temp_K{0.0};                ///< T_ref (K), > 0
  std::span<const double> transition;          ///< A_d, order × order
  std::span<const double> input;               ///< B_d, order × n_in
  std::span<const double> uniform_coords;      ///< state of the uniform field V − T_ref = 1 K
  std::span<const double> node_output;         ///< node_count × order: V − T_ref at each node
  std::span<const int> node_fe_index;          ///< node_count: FE node of each node output
  std::span<const int> surface_nodes;          ///< monitoring grid (node-output indices), ≥ 1
  std::span<const int> wall_inner_nodes;       ///< through-wall pairs (node-output indices)
  std::span<const int> wall_outer_nodes;       ///< same size
  std::span<const double> camera_output;       ///< camera_count × order: zone means of V − T_ref
  std::span<const double> kalman_gain;         ///< order × camera_count (per K of V-innovation)
  std::span<const double> stress_output;       ///< 3·points × order (Pa per unit state)
  std::span<const double> stress_offset_Pa;    ///< 3·points: σ at the uniform T_ref
  std::span<const int> stress_corr_row_begin;  ///< CSR, 3·points + 1
  std::span<const int> stress_corr_node;       ///< node-output indices
  std::span<const double> stress_corr_Pa_per_K;  ///< correction coefficients
  std::span<const int> stress_temperature_node;  ///< points: node output of its T
  double transform_t0_K{0.0};                    ///< V table at T = t0 + i·dt
  double transform_dt_K{0.0};
  std::span<const double> transform_V_K;  ///< ≥ 2 points, increasing
  double inverse_v0_K{0.0};               ///< T table at V = v0 + i·dv
  double inverse_dv_K{0.0};
  std::span<const double> inverse_T_K;                     ///< ≥ 2 points, increasing
  std::array<double, kSapphireAmbientInputs> ambient_K{};  ///< default film temperatures (K)
  /// Wall temperature T_w per surface about which the film law is linearised (K, ≥ 0; 0:
  /// T_w = the film temperature itself): ambient input V(T_w) + V'(T_w)(T∞ − T_w) − T_ref
  /// (offline::ThermalRomOptions::film_wall_temp_K explains why).
  std::array<double, kSapphireAmbientInputs> film_wall_K{};
  SapphireRiskLimits limits;
};

/// What a call did. Every value says what the state and outputs mean afterwards.
enum class SapphireStatus : std::uint8_t {
  kOk = 0,               ///< done; state and outputs valid
  kInvalidView = 1,      ///< the view failed validation at construction: nothing is ever
                         ///< computed; outputs NaN, risk index +inf (fails toward alarm)
  kSizeMismatch = 2,     ///< an argument span has the wrong size: nothing changed
  kNonFiniteInput = 3,   ///< step: a flux (or an ambient temperature) is NaN/inf — the step
                         ///< is not taken, state and outputs held (time does not advance);
                         ///< correct: some valid-flagged zone temperatures are non-finite —
                         ///< they were left out, the other zones applied
  kNoMeasurement = 4,    ///< correct: no zone valid and finite; state unchanged
  kOutOfTableRange = 5,  ///< done and valid, but a temperature left the transform or the
                         ///< strength table range (linear extrapolation / end value held)
  kNonFiniteState = 6,   ///< the update overflowed (absurd finite inputs): state and outputs
                         ///< held as before the call
};

[[nodiscard]] const char* to_string(SapphireStatus s) noexcept;

enum class RiskCriterion : std::uint8_t {
  kSurfaceTemperature = 0,
  kThermalStress = 1,
  kWallTemperatureDifference = 2,
  kHeatingRate = 3,
  kNone = 4,  ///< no result (invalid view)
};
inline constexpr int kRiskCriterionCount = 4;

[[nodiscard]] const char* to_string(RiskCriterion c) noexcept;

/// One criterion's worst place.
struct RiskTerm {
  double ratio{0.0};  ///< value / limit (dimensionless); the criterion's largest
  int location{-1};   ///< index in the criterion's list: surface node, stress point, wall
                      ///< pair, surface node
  int fe_node{-1};    ///< FE node there (stress: the point's temperature node)
  double value{0.0};  ///< T (K), σ₁ (Pa), ΔT (K) or dT/dt (K/s), signed
  double limit{0.0};  ///< the limit it was divided by (K, Pa, K, K/s)
};

struct SapphireRisk {
  double index{0.0};                              ///< the largest ratio; +inf when invalid
  RiskCriterion criterion{RiskCriterion::kNone};  ///< the criterion that gave it
  int location{-1};                               ///< its place (see RiskTerm)
  int fe_node{-1};
  std::array<RiskTerm, kRiskCriterionCount> terms{};  ///< per criterion, indexed by the enum
};

/// Checks a view: sizes consistent, indices in range, finite, tables increasing, limits
/// positive. kOk or kInvalidView. Setup-time (O(size)), noexcept.
[[nodiscard]] SapphireStatus validate(const SapphireRomView& view) noexcept;

class SapphireRiskModel {
 public:
  /// Validates the view (status() says whether it passed) and sizes the workspace — the
  /// only allocation. The view's memory must outlive the model. Starts at the uniform
  /// temperature T_ref with the view's film temperatures.
  explicit SapphireRiskModel(const SapphireRomView& view);

  [[nodiscard]] SapphireStatus status() const noexcept { return status_; }
  [[nodiscard]] int order() const noexcept { return view_.order; }

  /// Uniform field at temp_K (finite, > 0): state, outputs and heating-rate history reset.
  SapphireStatus reset(double temp_K) noexcept;

  /// Sets the state (order values, finite), e.g. a steady state computed offline or one
  /// restored after a restart; outputs and risk updated, heating-rate history reset to the
  /// new temperatures (rate 0). kSizeMismatch / kNonFiniteInput leave everything alone.
  SapphireStatus set_state(std::span<const double> state) noexcept;

  /// Film temperatures (K), 4 values (inner, outer, end z = 0, end z = L), finite, > 0.
  SapphireStatus set_ambient(std::span<const double> ambient_K) noexcept;

  /// One step of Δt with the zone fluxes (W/m², zone_count values, the mean over the step,
  /// positive into the wall). Outputs and risk() are updated.
  SapphireStatus step(std::span<const double> zone_flux_W_per_m2) noexcept;

  /// The same step split into `phases` pieces of about equal arithmetic (the real-time loop
  /// spreads one thermal sub-step over the loop steps of its sub-interval, so that no loop
  /// step carries it all). begin_phased_step() checks and copies the fluxes (and the
  /// current ambient inputs) — the statuses of step() for bad input, nothing started then —
  /// and does no product; each advance_phased_step() does the next 1/phases of the work:
  /// A_d z, B_d u, then the node, camera and stress rows at the new state, column range by
  /// column range (work ∝ rows × columns), then the node temperatures and the stress rows'
  /// nonlinearity corrections, node range by node range and stress point by stress point,
  /// into phase buffers; the call that does the last phase converts the camera zones, commits
  /// the new state and outputs, sets `result` to what step() would have returned and returns
  /// true. Until then state(), the outputs and risk() are those before the step. The arithmetic is
  /// step()'s, in step()'s order: bit-identical results. A new begin_phased_step() abandons an
  /// unfinished one. step(), correct(), reset() and set_state() must not be called while a phased
  /// step is pending (phased_step_pending(); they would be overwritten at its commit). noexcept, no
  /// allocation.
  ///
  /// With camera zone temperatures (camera_count values and flags, as correct()), the phased
  /// step is correct() followed by step(), bit-identical to that pair: begin forms the
  /// corrected state z + K ν from the model's current camera outputs (cheap: order × camera
  /// products), the first work segment forms the corrected surface-node temperatures (for
  /// the heating-rate history, as correct() shifts it), the step proceeds from the corrected
  /// state. last_correction_status() says what the correction did (correct()'s statuses;
  /// kNoMeasurement / kNonFiniteState: not applied, the step goes on uncorrected). Wrong
  /// sizes: kSizeMismatch, nothing started.
  SapphireStatus begin_phased_step(std::span<const double> zone_flux_W_per_m2, int phases,
                                   std::span<const double> camera_temps_K = {},
                                   std::span<const std::uint8_t> camera_valid = {}) noexcept;
  /// The status of the correction folded into the last begun phased step (kOk without one).
  [[nodiscard]] SapphireStatus last_correction_status() const noexcept { return corr_status_; }
  bool advance_phased_step(SapphireStatus& result) noexcept;
  [[nodiscard]] bool phased_step_pending() const noexcept { return phase_pending_; }

  /// IR correction with camera zone temperatures (K, camera_count values) and a validity
  /// flag per zone (non-zero = valid). Outputs and risk() are updated.
  SapphireStatus correct(std::span<const double> camera_temps_K,
                         std::span<const std::uint8_t> valid) noexcept;

  /// The risk index of the current outputs.
  [[nodiscard]] const SapphireRisk& risk() const noexcept { return risk_; }

  [[nodiscard]] std::span<const double> state() const noexcept { return z_; }
  [[nodiscard]] std::span<const double> node_temperatures_K() const noexcept { return node_t_; }
  /// (σ_a, σ_b, τ_ab) per stress point (Pa).
  [[nodiscard]] std::span<const double> stresses_Pa() const noexcept { return stress_; }
  /// Largest in-plane principal stress per point (Pa).
  [[nodiscard]] std::span<const double> principal_stresses_Pa() const noexcept { return sigma1_; }
  /// Heating rate per monitoring node (K/s).
  [[nodiscard]] std::span<const double> heating_rates_K_per_s() const noexcept { return rate_; }
  /// The model's camera zone temperatures (K), as of the last step or correction.
  [[nodiscard]] std::span<const double> camera_temperatures_K() const noexcept { return cam_t_; }

 private:
  bool update_outputs() noexcept;                      // from z_; false if a table range was left
  SapphireStatus finish_step(bool in_range) noexcept;  // heating rates and risk after a step
  void correct_stress_rows(std::span<const double> node_t, std::span<const double> node_v,
                           std::size_t r0, std::size_t r1, double* stress) const noexcept;
  static void principal_stresses(std::span<const double> stress, std::size_t p0, std::size_t p1,
                                 double* sigma1) noexcept;
  // The camera innovation into nu (camera_count values); returns the zones used.
  int form_innovation(std::span<const double> camera_temps_K, std::span<const std::uint8_t> valid,
                      double* nu, bool& non_finite) const noexcept;
  [[nodiscard]] std::size_t segment_rows(int seg) const noexcept;
  [[nodiscard]] std::size_t segment_cols(int seg) const noexcept;
  bool update_risk(bool in_range) noexcept;  // in_range, cleared if the strength table was left
  [[nodiscard]] double to_v(double temp_K, bool& in_range) const noexcept;
  [[nodiscard]] double to_t(double v_K, bool& in_range) const noexcept;
  [[nodiscard]] double dv_dt(double temp_K) const noexcept;
  [[nodiscard]] double strength_Pa(double temp_K, bool& in_range) const noexcept;

  SapphireRomView view_;
  SapphireStatus status_{SapphireStatus::kInvalidView};
  std::vector<double> z_, z_next_, u_;
  std::vector<double> node_v_, node_t_, cam_t_, stress_, sigma1_;
  std::vector<double> history_, rate_, innovation_;
  // Phased step (begin_phased_step): the products at the new state and the cursor.
  std::vector<double> phase_z_, phase_bu_, phase_node_v_, phase_cam_v_, phase_stress_, phase_u_;
  std::vector<double> phase_node_t_, phase_sigma1_;  // node temperatures, σ₁ at the new state
  bool phase_in_range_{true};  // … and whether the node conversions stayed in range
  // A correction folded into the phased step: the corrected state, V at the surface nodes.
  std::vector<double> corr_z_, corr_v_;
  bool corr_pending_{false};
  SapphireStatus corr_status_{SapphireStatus::kOk};
  std::size_t phase_work_total_{0}, phase_work_done_{0}, phase_col_{0};
  int phases_{1}, phase_{0}, phase_seg_{0};
  bool phase_pending_{false};
  double rate_gain_per_s_{0.0};  // β/((1 − β)Δt)
  double history_beta_{0.0};     // 1 − e^(−Δt/τ)
  SapphireRisk risk_{};
};

}  // namespace ringguard::models
