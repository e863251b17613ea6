// The ring estimator with the sapphire thermal sub-step composed in (issue 6, "Speed"): one
// object the real-time loop steps every loop step (ARCHITECTURE.md "Estimator").
//
// Per loop step (Δt, e.g. 100 µs):
//  1. the film temperature the ring sees at each node, T(φ_i, z_ring + b/2), is read from the
//     sapphire model's node temperatures on the bore grid (bilinear, periodic in θ, held at
//     the axial ends), unless the caller gives measured film temperatures; the bore rows the
//     ring refreshes for evaporation this step (RingEstimator::next_evaporation_row()) are
//     filled the same way at the cell centres — the other rows are not read;
//  2. RingEstimator::step() (ring_estimator.hpp);
//  3. the friction heat into the bore is accumulated per heat-input zone: the ring band
//     [z, z + b] carries split × |P_i| (W per m of circumference, P_i =
//     friction_power_W_per_m) uniformly over the band and over node i's arc
//     [φ_i − π/N, φ_i + π/N); its exact integral over zone (c, j) — arc overlap with the zone
//     column × band overlap with the zone row — divided by the zone area is the zone's mean
//     flux (W/m²), the "area-weighted mean of q_friction over the zone" of
//     offline/sapphire_model.hpp (there taken over FE nodes, here over the band itself);
//  4. the sapphire model: every `L = round(model step_s / Δt)` loop steps the sub-interval
//     closes — the time-weighted mean flux Σ q_k Δt_k / Σ Δt_k (plus the fixed fluxes of the
//     other sources, e.g. the gas-side pattern input) starts one thermal step
//     (SapphireRiskModel::begin_phased_step), whose work is then done in L equal phases, one
//     per loop step of the next sub-interval (state rows, node rows, camera rows, stress rows,
//     and the commit with the risk index in the last). So the thermal outputs — and the bore
//     temperature of step 1 — lag the friction by one sub-interval (10 ms at the default
//     10 ms model), a tenth of the wall's fastest thermal time (sapphire diffusion over 1 mm
//     ≈ 0.1 s; heating_rate_window_s = 0.2 s).
//
// Sub-rate. The sub-interval is the reduced model's own step (SapphireRomView::step_s, built
// offline: offline::ThermalRomOptions::step_s, 10 ms by default), a whole number of loop
// steps (100 at the 10 kHz loop: one thermal step's work in 100 phases). What it costs
// in accuracy and time is measured in tests/bench/bench_cylinder_estimator.cpp (models/README.md).
//
// Life cycle: CylinderEstimator holds references to a RingEstimatorModel and a
// SapphireRomView (both must outlive it) and owns the RingEstimator, the SapphireRiskModel
// and the workspace, sized at construction (the only allocation; ok()/error() say whether
// the coupling is valid). step() is noexcept, allocates nothing, takes no lock, does no I/O.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/sapphire_risk.hpp"

namespace ringguard::models {

/// How the ring and the sapphire model meet: heat-input zones, the bore grid, the split.
/// Angles: θ = φ, the ring node angle (node i at 2πi/N from the thrust side). Axial
/// positions: the ring's bore z (down from the deck, RingEstimatorGeometry), not the mesh z.
struct CylinderCouplingView {
  int zone_columns{8};          ///< friction zones round the bore (≥ 1, ≤ ring nodes)
  int zone_rows{4};             ///< friction zones along the bore (≥ 1); zone j·columns + c
  double zone_theta0_rad{0.0};  ///< θ0: column c covers [θ0 + c·2π/columns, … + 2π/columns)
  double zone_z_top_m{0.0};     ///< row j covers [top + j·Δ, top + (j+1)·Δ), bore z (m)
  double zone_z_bottom_m{0.0};  ///< > top; Δ = (bottom − top)/rows
  double friction_to_bore_fraction{0.5};  ///< share of the friction heat into the bore, [0, 1]
  /// Flux of the other sources per model input zone (zone_count values, W/m², e.g. the gas
  /// side's pattern input at its scale); added to the friction zone means. Empty: 0.
  std::span<const double> fixed_zone_flux_W_per_m2;
  /// Bore temperature grid for the ring: node-output indices of the sapphire model at the
  /// bore nodes (θ_a, z_b), [b·n_θ + a]; θ ascending in [0, 2π), z ascending (bore z, m).
  std::span<const double> grid_theta_rad;
  std::span<const double> grid_z_m;
  std::span<const int> grid_node;
  double loop_step_s{1e-4};  ///< the loop's Δt (s): the model's step_s must be a whole
                             ///< number L ≥ 1 of it (within 1e-9 relative)
  /// Thermal steps between IR corrections the Kalman gain was designed for (≥ 1; the
  /// artefact's /sapphire/camera_period_steps): camera frames offered more often are held
  /// (the newest wins) until that many thermal steps have passed since the last correction.
  int camera_period_steps{1};
};

/// Inputs of one composed step: the ring's, without the temperatures it now gets from the
/// sapphire model (RingEstimatorInputs::film_temperature_K / bore_temperature_K are ignored).
struct CylinderEstimatorInputs {
  /// time_step_s: the step's measured Δt (0 < Δt ≤ 0.1 s), for the ring and as the weight of
  /// its friction heat in the sub-interval mean; the sub-interval itself closes after L calls,
  /// and the thermal model then advances by its own step_s = L · coupling.loop_step_s (so a
  /// loop whose steps average the nominal period keeps the thermal clock on time; a skipped
  /// deadline is not made up).
  RingEstimatorInputs ring;
  /// Optional N measured film temperatures (K, finite, > 0), e.g. from the IR camera zones:
  /// used for the ring instead of the model's. The model still gets the friction heat.
  std::span<const double> measured_film_temperature_K;
  /// Optional IR camera zone temperatures (K, the model's camera_count values, zone
  /// c = row · around + column) and a validity flag per zone (non-zero = valid), e.g. a new
  /// frame: held and folded into the next thermal step as its correction
  /// (SapphireRiskModel::begin_phased_step with camera), at most once per
  /// coupling.camera_period_steps thermal steps. Both empty: no frame this step.
  std::span<const double> camera_K;
  std::span<const std::uint8_t> camera_valid;
};

/// What a composed step did: the ring's status and, when a thermal step committed during it,
/// the thermal status.
struct CylinderStatus {
  EstimatorStatus ring{EstimatorStatus::kOk};
  SapphireStatus thermal{SapphireStatus::kOk};  ///< of the last thermal step committed or
                                                ///< rejected (kOk before the first)
  bool thermal_committed{false};                ///< a thermal step completed in this call
  bool correction_begun{false};  ///< a held camera frame went into the thermal step begun now
  SapphireStatus correction{SapphireStatus::kOk};  ///< its status (correct()'s meanings)
};

class CylinderEstimator {
 public:
  /// Checks the coupling against the two models and sizes everything (the only allocation).
  /// On a bad coupling ok() is false, error() names the field, and every step returns
  /// kInvalidInput without advancing anything.
  CylinderEstimator(const RingEstimatorModel& ring_model, const SapphireRomView& thermal_view,
                    const CylinderCouplingView& coupling);

  [[nodiscard]] bool ok() const noexcept { return error_.empty(); }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

  /// One loop step (file comment). kInvalidInput in .ring: nothing advanced.
  [[nodiscard]] CylinderStatus step(const CylinderEstimatorInputs& in) noexcept;

  [[nodiscard]] const RingEstimator& ring() const noexcept { return ring_; }
  [[nodiscard]] RingEstimator& ring() noexcept { return ring_; }
  /// The sapphire model. Do not step, reset or correct it while a phased step is pending
  /// (thermal().phased_step_pending(); between sub-intervals it is not).
  [[nodiscard]] const SapphireRiskModel& thermal() const noexcept { return thermal_; }
  [[nodiscard]] SapphireRiskModel& thermal() noexcept { return thermal_; }

  /// Loop steps per thermal step (L).
  [[nodiscard]] int substep_loop_steps() const noexcept { return substeps_; }
  /// The mean zone flux (W/m², zone_count values) of the last closed sub-interval: the input
  /// of the thermal step now in progress (or last committed).
  [[nodiscard]] std::span<const double> last_zone_flux_W_per_m2() const noexcept { return flux_; }
  /// The film temperatures the ring got in the last step (K, N values).
  [[nodiscard]] std::span<const double> film_temperature_K() const noexcept { return film_t_; }
  /// Bore temperature (K) at angle θ and bore z from the model's current node temperatures.
  [[nodiscard]] double bore_temperature_K(double theta_rad, double z_m) const noexcept;

 private:
  // Linear interpolation between two grid lines: lower and upper index, weight of the upper.
  struct GridWeights {
    int lo{0}, hi{0};
    double w{0.0};
  };
  [[nodiscard]] GridWeights theta_weights(double theta_rad) const noexcept;
  [[nodiscard]] GridWeights z_weights(double z_m) const noexcept;
  [[nodiscard]] double bore_temperature_K(const GridWeights& th,
                                          const GridWeights& z) const noexcept;

  const RingEstimatorModel& ring_model_;
  CylinderCouplingView c_;
  std::string error_;
  RingEstimator ring_;
  SapphireRiskModel thermal_;
  int n_{0}, cells_{0}, zones_{0}, substeps_{1}, in_interval_{0};
  double interval_s_{0.0};
  // Node i's arc in up to two zone columns: column and share of the arc.
  std::vector<int> col_a_, col_b_;
  std::vector<double> share_a_, share_b_;
  std::vector<double> column_sum_;       // Σ split·|P_i|·share·(columns/N) per column (W/m)
  std::vector<double> heat_, flux_;      // ∫ q dt per zone (J/m²) this interval; last mean
  std::vector<double> film_t_, bore_t_;  // ring inputs: N; N×M (rows filled on demand)
  // The grid weights that do not move: node i's angle, bore cell row k's centre (the film's
  // z, under the ring, is located once per step).
  std::vector<GridWeights> node_theta_, row_z_;
  std::vector<double> cam_k_;            // the held camera frame …
  std::vector<std::uint8_t> cam_valid_;  // … and its flags
  bool cam_held_{false};
  int steps_since_correction_{0};  // thermal steps begun since the last correction
  CylinderStatus last_{};
};

}  // namespace ringguard::models
