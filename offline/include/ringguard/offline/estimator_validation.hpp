// Accuracy of the reduced ring estimator (models/ring_estimator.hpp) against the full 3-D
// cycle solve (cycle.hpp) at held-out operating points — the comparison `ringguard validate`
// runs (issue 6, "Accuracy").
//
// For each point the configuration is modified (speed, intake pressure, bore temperature
// shift, supply, hot spots), the full solve runs until its film repeats, and the estimator is
// driven with the same inputs the full solve builds (crank angle, speed, cylinder and back
// pressure, the bore temperature at the ring for each node, the bore temperature field for
// evaporation, the configured supply) for as many cycles from the same dry start, at the same
// crank step (or `substeps` finer steps). The last cycle is compared per step × node.
// Dead centres — crank angles within `dead_centre_window_deg` of 0/180/360/540° — are
// reported separately: the film there is carried by squeeze alone and the full solve itself
// switches branches (σ barrier, detachment limit) there.
//
// Setup-time and offline (allocates, runs whole cycles). Throws like run_cycles.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_tables.hpp"
#include "ringguard/offline/ring_tables.hpp"

namespace ringguard::offline {

/// One held-out operating point: changes applied to the base configuration.
struct HeldOutPoint {
  std::string label;
  double speed_rpm{1500.0};
  double intake_pressure_Pa{115114.5};
  double bore_temperature_shift_K{0.0};    ///< added to every bore temperature (axial table or map)
  double supply_constant_m{0.0};           ///< > 0: supply = constant; 0: keep the base's supply
  std::vector<models::HotSpot> hot_spots;  ///< added to the base's hot spots
};

/// Median / 95th percentile / largest of a set of relative errors (dimensionless).
struct ErrorStats {
  std::size_t count{0};
  double median{0.0}, p95{0.0}, max{0.0};
};

struct PointValidation {
  std::string label;
  int cycles{0};                     ///< cycles both ran
  double full_solve_s{0.0};          ///< wall time of the full solve
  double estimator_s{0.0};           ///< wall time of the estimator over all cycles
  double estimator_step_us{0.0};     ///< mean wall time of one estimator step
  double evaluations_per_step{0.0};  ///< mean reduced-section evaluations per step (all nodes)
  double coupling_iterations_per_step{0.0};  ///< mean coupled Newton iterations per step
  ErrorStats h_min;               ///< |h_est − h_full|/h_full, node-steps away from dead centres
  ErrorStats h_min_dead_centres;  ///< the same within the dead-centre window
  ErrorStats h_min_reference_unconverged;  ///< node-steps whose full-solve step did not
                                           ///< converge (step_converged = 0): reported, not
                                           ///< counted above (the reference is the last
                                           ///< Newton iterate there)
  ErrorStats supply;  ///< upstroke supply h̄ from the bore state, |h̄_est − h̄_full|/h̄_full over
                      ///< node-steps away from dead centres where the full solve's h̄ is finite
                      ///< and > 1 nm (tells bore-state drift from table error)
  ErrorStats film_left;      ///< downstroke film left behind (what the bore state receives),
                             ///< relative, node-steps away from dead centres with a film > 1 nm
  ErrorStats friction_step;  ///< per step, ring total |ΔF_f|/mean ring total (away from DC)
  double friction_mean_rel{0.0};        ///< cycle-mean friction (ring total), relative error
  double friction_power_mean_rel{0.0};  ///< cycle-mean friction power, relative error
  double wear_cycle_rel{0.0};           ///< bore wear volume per cycle, relative error
  double ring_wear_cycle_rel{0.0};      ///< ring wear per cycle, relative error
  double asperity_mean_rel{0.0};        ///< cycle-mean asperity load (ring total), relative error
  double regime_agreement{0.0};         ///< share of node-steps with the same regime
  int estimator_not_converged{0};       ///< estimator steps (last cycle) not converged
  int full_not_converged{0};            ///< full-solve steps (last cycle) not converged
  // Traces over the last cycle, per step (for plots and diagnosis).
  std::vector<double> crank_deg;                        ///< θ (deg)
  std::vector<double> h_node0_full_m, h_node0_est_m;    ///< film at node 0 (m)
  std::vector<double> friction_full_N, friction_est_N;  ///< ring total Σ_i F_f,i (N/m summed)
  std::vector<double> asperity_full_N, asperity_est_N;  ///< ring total Σ_i F_a,i
};

struct ValidationSettings {
  double dead_centre_window_deg{10.0};
  int substeps{1};  ///< estimator steps per full-solve step
  models::RingEstimatorSettings estimator{};
  RingTableGrid grid{};
};

struct ValidationReport {
  std::vector<PointValidation> points;
  RingTableReport tables;  ///< generation of the tables (when generated here)
  std::size_t table_bytes{0};
  ErrorStats h_min_all;  ///< over all points, away from the dead centres
  ErrorStats h_min_dead_centres_all;
};

/// Where a validation run is (for progress displays).
struct ValidationProgress {
  std::size_t point{0};   ///< 0-based index of the point being run
  std::size_t points{0};  ///< points in all
  int cycle{0};           ///< full solve: 1-based cycle; 0 once the estimator runs
  int max_cycles{0};
  int step{0};  ///< 0-based within the cycle
  int steps{0};
};

/// The configuration of a held-out point (base with the point's changes).
[[nodiscard]] models::EngineConfig apply(const models::EngineConfig& base, const HeldOutPoint& p);

/// Median / p95 / max of `errors` (reorders it).
[[nodiscard]] ErrorStats error_stats(std::vector<double>& errors);

/// Runs the comparison. `tables` may be null: then they are generated from `base` with
/// `settings.grid` (the tables do not depend on speed, pressure, temperature or supply —
/// ring_tables.hpp — so one set serves every point).
[[nodiscard]] ValidationReport validate_estimator(
    const models::EngineConfig& base, const std::vector<HeldOutPoint>& points,
    const ValidationSettings& settings = {}, const models::RingTables* tables = nullptr,
    const std::function<void(const ValidationProgress&)>& progress = {});

}  // namespace ringguard::offline
