// The reduced top-ring estimator the real-time loop steps (ARCHITECTURE.md "Estimator";
// issue 6). Per step, for the N ring nodes (91 on the optical engine):
//
//  1. kinematics (kinematics.hpp) and loads: F_R = (p_back − p_amb + p_e)·b (eq. 16), the
//     cylinder gauge at the top edge, below_ring_factor × it at the bottom edge;
//  2. the bore film (§4.3): the ring's top edge moves to z(θ); downstrokes deposit the film the
//     ring left behind on the cells they uncover, upstrokes pick up the cells they cover and
//     read the supply h̄_i from the exposed cell just above the top edge (or a measured
//     supply); exposed cells evaporate at the rate of their local bore temperature (eq. 23) —
//     evaluated lazily (a cell stores film, time and rate; the film at time t is
//     max(f − ṁ(t − t_f), 0), exactly the full solve's per-step max(f − ṁΔt, 0) repeated),
//     so the step touches only the cells the ring crosses;
//  3. the film by the load balance with the squeeze term, implicit (backward Euler,
//     ḣ = (h − h_prev)/Δt), eq. (15) per node, coupled through the ring (eqs. 15–17):
//         h_i = d_i − [C(F_R − F_L(h))]_i − t₀ − t_x cos φ_i − t_y sin φ_i,
//         Σ (F_R − F_L)·{1, cos φ, sin φ} = 0,
//     with F_L = F_h + F_a from the ring tables (ring_tables.hpp). C is the ring's bending
//     compliance with the rigid modes projected out (P C P, P = I − Q, Q the projector on
//     span{1, cos φ, sin φ}). Eliminating (t₀, t_x, t_y): P(h − d) = −C(F_R − F_L) and
//     Q(F_R − F_L) = 0, i.e. with the ring's bending stiffness S = C⁺ = (C + Q)⁻¹ − Q,
//         G(h) = F_L(h) − F_R − S(h − d) = 0.                                  (*)
//     Solved by (a) one bracketed scalar Newton per node on F_L,i(h_i) = F_R + R_i (exact for
//     the local nonlinearity: squeeze, starvation, the σ branch, the detachment jump) with the
//     ring's elastic reaction frozen at the load the node carried at the end of the last step,
//     R = F_L(h_p) − F_R = S(h_p − d) + G(h_p) (a node held at a detachment limit: S(h_p − d));
//     the nodes iterate in rounds, each round's evaluations together (reduced_sections).
//     |G| ≤ the coupling tolerance on every converged step, so R stays within it of
//     S(h_p − d); a restoring coupled iteration is required (max_coupling_iterations ≥ 1);
//     why not S(h_p − d) itself: ring_estimator.cpp, step (a). A Newton step that would cross a
//     supply-regime boundary (the flooded→starved kink ψ = 1, the detachment jump ψ = ψ_det) stops
//     just across it, the boundary located on its own smooth function (w = 1/ψ, √(ψ_det·w)) — the
//     load curve's slope on one side says nothing about the other, and a bisection over the band
//     where the flooded intake vanishes took ~22 evaluations; a last step within the evaluation's
//     linear band (the film moves by ≤ 10⁻³ relative, friction and the film left along their
//     tangents by ≤ 10⁻² of their values, x₁/b by ≤ 10⁻²) is closed along the tangents instead
//     of evaluated (second-order error), then (b) coupled Newton iterations on (*) with Jacobian
//     −(K + S), K = diag(−dF_L/dh), solved by preconditioned conjugate gradients (single precision:
//     the CG only chooses the direction, the merit is double) with the modal preconditioner V
//     diag(1/(k̄ + s_n)) Vᵀ (S = V diag(s) Vᵀ, k̄ = mean K), which is exact for a uniform film
//     stiffness, and a backtracking line search on max|G_i|/F_R. The CG stops once its residual
//     falls to 10⁻² of the first (the accuracy two iterations give; a near-uniform ring needs one).
//     Cost: one S·x in double per step (the first merit); per coupled iteration N section
//     evaluations per trial (its reactions moved by the CG's own S·δ, ring_estimator.cpp), per
//     CG iteration one S·x and two V products (N² each, single precision). Nodes at a detachment
//     limit are held there (any load in the jump is an equilibrium, as in the section). A coupled
//     trial film within the linear band of the node's last evaluation moves that evaluation along
//     its tangents instead of evaluating again, and so do the outputs at the films (reduced_section
//     reports every output with its h-derivative);
//  4. regime (§3.4) from the load shares and the attachment point, friction (viscous from the
//     tables + μ_b F_a) and friction power, Archard wear (eq. 1) on the asperity load, booked
//     on the bore cells under the face [z, z + b] and on the ring.
//
// The sapphire thermal sub-step (sapphire_risk.hpp) is composed in cylinder_estimator.hpp:
// it takes friction_power_W_per_m() (per node, W per m of circumference) after each step.
//
// Life cycle: RingEstimatorModel is const after construction (it holds the table views — the
// artefact memory must outlive it — and the factorised ring stiffness); RingEstimator holds
// the state and workspace, sized once. Construction allocates and validates (ok(), error());
// step() is noexcept, performs no heap allocation, takes no locks, does no I/O.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ringguard/models/kinematics.hpp"
#include "ringguard/models/ring_section.hpp"
#include "ringguard/models/ring_tables.hpp"
#include "ringguard/models/wear.hpp"

namespace ringguard::models {

/// Geometry and constants of one engine's ring, as plain values (artefact "engine geometry").
struct RingEstimatorGeometry {
  int nodes{91};                    ///< N ring nodes, node i at φ_i = 2πi/N from the thrust side
  CrankGeometry crank{};            ///< slider-crank (kinematics.hpp)
  double top_ring_tdc_z_m{0.005};   ///< ring top edge at TDC, z down from the deck (m)
  double ring_width_m{1.2e-3};      ///< b (m)
  double elastic_pressure_Pa{0.0};  ///< p_e of the ring tension (Pa)
  double ambient_pressure_Pa{101325.0};  ///< crankcase reference (Pa, absolute)
  int bore_axial_nodes{120};             ///< M cells over [bore_z_top_m, bore_z_bottom_m]
  double bore_z_top_m{0.005};            ///< top of the swept band (m)
  double bore_z_bottom_m{0.1};           ///< bottom of the swept band (m)
  double bore_m{0.091};                  ///< bore diameter (m), for the cell area
  WearMaterial ring_wear{kNitridedSteelRing};
  WearMaterial bore_wear{kGreyIronLiner};
};

/// Solver settings of the estimator (none changes the physics; all change cost/accuracy).
struct RingEstimatorSettings {
  bool coupled{true};                ///< false: each node by its own load balance (C ignored)
  double tolerance{1e-5};            ///< local load balance, relative to F_R (the film error
                                     ///< it leaves is below tolerance/|d ln F/d ln h| ≤ 1e-5;
                                     ///< a last Newton step of ≤ 10⁻³ h whose outputs move
                                     ///< ≤ 10⁻² along their tangents is taken unevaluated:
                                     ///< its own film error is second order, ≲ 10⁻⁶ h)
  double coupling_tolerance{1e-4};   ///< max |G_i| of (*) relative to F_R
  int max_local_iterations{30};      ///< per node and step
  int max_coupling_iterations{3};    ///< coupled Newton iterations per step, ≥ 1 (with none the
                                     ///< carried reaction would drift, step (a))
  int cg_iterations{2};              ///< preconditioned CG iterations per coupled iteration,
                                     ///< at most: they stop at 10⁻² of the first residual
  int evaporation_rows_per_step{1};  ///< bore-temperature rows refreshed per step (round robin;
                                     ///< 120 rows at 10 kHz: all every 12 ms, ≪ the wall's
                                     ///< thermal time; each row costs N exponentials)
};

/// Views of the non-table data (artefact datasets), row-major.
struct RingEstimatorDataView {
  RingEstimatorGeometry geometry;
  std::span<const double> compliance_m_per_N_per_m;  ///< C, N×N (m per N/m), rigid modes
                                                     ///< projected out
  std::span<const double> dry_fit_clearance_m;       ///< N, ring in the bore at TRR, no oil
  std::span<const double> distortion_m;  ///< bore distortion d(φ_i, z_k) at the bore cell
                                         ///< centres, N×M ([i·M + k]); empty: round bore
};

/// Owning storage of a RingEstimatorDataView (setup time).
struct RingEstimatorData {
  RingEstimatorGeometry geometry;
  std::vector<double> compliance_m_per_N_per_m, dry_fit_clearance_m, distortion_m;
  [[nodiscard]] RingEstimatorDataView view() const noexcept {
    return {geometry, compliance_m_per_N_per_m, dry_fit_clearance_m, distortion_m};
  }
};

/// What a step's outputs mean.
enum class EstimatorStatus : std::uint8_t {
  kOk = 0,               ///< load balances and ring coupling met their tolerances
  kNotConverged = 1,     ///< an iteration limit was reached: outputs are the last iterate,
                         ///< residual_rel() says how far from (*) it is; state advanced
  kOutOfTableRange = 2,  ///< converged, but a film or temperature fell outside a table axis
                         ///< and the documented extrapolation was used; outputs valid
  kInvalidInput = 3,     ///< an input is non-finite, out of range or a span has the wrong
                         ///< size: nothing was advanced, outputs are the previous step's
};
[[nodiscard]] const char* to_string(EstimatorStatus s) noexcept;

/// Inputs of one step.
struct RingEstimatorInputs {
  double time_step_s{1e-4};                    ///< Δt (s), > 0 and ≤ 0.1
  double crank_deg{0.0};                       ///< engine crank angle θ (deg), any finite value
  double speed_rpm{1500.0};                    ///< crank speed (rpm), ≥ 0
  double cylinder_pressure_Pa{101325.0};       ///< absolute, > 0
  double back_pressure_Pa{101325.0};           ///< ring back (groove) pressure, absolute, > 0
  std::span<const double> film_temperature_K;  ///< N: oil film temperature at each node (K),
                                               ///< the bore temperature at the ring
  std::span<const double> bore_temperature_K;  ///< optional N×M ([i·M + k]): bore temperature
                                               ///< at the cells, for evaporation; refreshed
                                               ///< `evaporation_rows_per_step` rows a step
                                               ///< (rows next_evaporation_row() …, cyclic):
                                               ///< only those are read and must be > 0
  std::span<const double> supplied_film_m;     ///< optional N: measured supply (m) on upstrokes,
                                               ///< ≥ 0; +inf: flooded
};

/// The film a node's local solve starts from, given its last three films (m; 1, 2 and 3 steps
/// ago) and `history`, the estimator's steps done (set_film counts as one): with ≥ 3 the
/// quadratic through them, 3(h₁ − h₂) + h₃, with 2 the line 2h₁ − h₂, else h₁; clamped to
/// [h₁/2, 2h₁]. (Steps of equal length; a changed step only costs evaluations.)
[[nodiscard]] double predicted_film_m(double h_prev_m, double h_older_m, double h_oldest_m,
                                      int history) noexcept;

class RingEstimatorModel {
 public:
  /// Validates shapes and ranges and factorises the ring stiffness. models/ throws nothing: a
  /// rejected input leaves ok() false and error() naming the field, the value and the
  /// accepted range; an estimator on such a model returns kInvalidInput from every step
  /// (the offline helpers turn it into an exception). The views must outlive the model.
  RingEstimatorModel(const RingTablesView& tables, const RingEstimatorDataView& data,
                     const RingEstimatorSettings& settings = {});
  // tables() points into the model's own axis widths and indices: neither copied nor moved.
  RingEstimatorModel(const RingEstimatorModel&) = delete;
  RingEstimatorModel& operator=(const RingEstimatorModel&) = delete;

  [[nodiscard]] bool ok() const noexcept { return error_.empty(); }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

  /// The tables the estimator samples: the views it was given, the face axes carrying their
  /// inverse widths and bin indices (ring_tables.hpp AxisView::inv_width, AxisView::index; the
  /// same samples, fewer divisions and compares).
  [[nodiscard]] const RingTablesView& tables() const noexcept { return tables_; }
  [[nodiscard]] const RingEstimatorGeometry& geometry() const noexcept { return geo_; }
  [[nodiscard]] const RingEstimatorSettings& settings() const noexcept { return settings_; }
  [[nodiscard]] int nodes() const noexcept { return geo_.nodes; }
  [[nodiscard]] std::span<const double> dry_fit_clearance_m() const noexcept { return dry_fit_; }
  /// S = C⁺ (N/m per m), the ring's bending stiffness on the nodes.
  [[nodiscard]] const Eigen::MatrixXd& stiffness() const noexcept { return stiff_; }

 private:
  friend class RingEstimator;
  RingTablesView tables_;            // the caller's views, the face axes attached to lookups_
  std::vector<AxisLookup> lookups_;  // the two faces' four axes' (AxisView::inv_width, index)
  RingEstimatorGeometry geo_;
  RingEstimatorSettings settings_;
  std::span<const double> dry_fit_, distortion_;
  Eigen::MatrixXd stiff_;  // S
  // The coupled CG's, in single precision: V (columns: eigenvectors of S), S and s_n ≥ 0.
  Eigen::MatrixXf modes_f_, stiff_f_;
  Eigen::VectorXf mode_k_f_;
  std::string error_;
};

class RingEstimator {
 public:
  /// State sized for the model (the only allocation). The model must outlive this object.
  explicit RingEstimator(const RingEstimatorModel& model);

  /// Advances one step. noexcept, no heap allocation (see the file comment).
  [[nodiscard]] EstimatorStatus step(const RingEstimatorInputs& in) noexcept;

  /// Sets every bore cell's evaporation rate from a bore temperature field (N×M, K), bringing
  /// each cell's film up to date first. O(N·M); no allocation. Returns false on a wrong size.
  bool set_bore_temperature(std::span<const double> bore_temperature_K) noexcept;
  /// Clears the accumulated wear (bore and ring).
  void reset_wear() noexcept;
  /// Sets the accumulated wear (a restored state): bore N×M and ring N values, each finite
  /// and ≥ 0 (m). Returns false (nothing changed) on a wrong size or a bad value.
  bool set_wear(std::span<const double> bore_wear_m, std::span<const double> ring_wear_m) noexcept;
  /// Forgets the film history (next step starts like the first: uncoupled, no squeeze).
  void reset_film() noexcept;
  /// Sets the film history to h (N values, m, > 0): the next step squeezes from it. Returns
  /// false (state unchanged) on a wrong size or a non-positive value.
  bool set_film(std::span<const double> h_m) noexcept;

  // Outputs of the last step (per node unless noted), valid until the next step.
  [[nodiscard]] std::span<const double> h_min_m() const noexcept { return h_; }
  [[nodiscard]] std::span<const double> load_hydro_N_per_m() const noexcept { return f_hyd_; }
  [[nodiscard]] std::span<const double> load_asperity_N_per_m() const noexcept { return f_asp_; }
  [[nodiscard]] std::span<const double> friction_N_per_m() const noexcept { return fric_; }
  [[nodiscard]] std::span<const double> friction_power_W_per_m() const noexcept { return power_; }
  [[nodiscard]] std::span<const double> film_left_m() const noexcept { return film_left_; }
  [[nodiscard]] std::span<const double> supply_m() const noexcept { return supply_; }
  [[nodiscard]] std::span<const double> x1_over_b() const noexcept { return x1_; }
  [[nodiscard]] std::span<const double> bore_wear_rate_m2_per_s() const noexcept {
    return wear_rate_;
  }
  [[nodiscard]] std::span<const Regime> regime() const noexcept { return regime_; }
  /// Accumulated bore wear per cell, [i·M + k] (worn volume per unit circumference spread over
  /// the cells under the face, per cell height: m), and ring face wear depth per node (m).
  [[nodiscard]] std::span<const double> bore_wear_m() const noexcept { return bore_wear_; }
  [[nodiscard]] std::span<const double> ring_wear_m() const noexcept { return ring_wear_; }
  /// Bore film of cell (i, k) now (m).
  [[nodiscard]] double bore_film_m(int i, int k) const noexcept;
  [[nodiscard]] double ring_z_m() const noexcept { return z_ring_; }
  [[nodiscard]] double ring_velocity_m_per_s() const noexcept { return v_; }
  [[nodiscard]] double applied_load_N_per_m() const noexcept { return f_r_; }
  [[nodiscard]] double residual_rel() const noexcept { return residual_; }
  [[nodiscard]] int local_evaluations() const noexcept { return evaluations_; }
  /// The films the last step's local solves started from (predicted_film_m of the last films;
  /// the first step's uncoupled start excepted).
  [[nodiscard]] std::span<const double> start_film_m() const noexcept { return h_pred_; }
  [[nodiscard]] int coupling_iterations() const noexcept { return coupling_its_; }
  [[nodiscard]] double total_friction_power_W() const noexcept { return total_power_; }
  /// The first bore row (k) the next step refreshes from bore_temperature_K; it refreshes
  /// settings().evaporation_rows_per_step rows from there, cyclically. A caller that owns
  /// the bore field may fill just those rows.
  [[nodiscard]] int next_evaporation_row() const noexcept { return rate_row_; }
  [[nodiscard]] double time_s() const noexcept { return time_s_; }

 private:
  // Step (a), the local solve of node i on target_[i] (ring_estimator.cpp): it starts from
  // last_[i] at last_h_[i]: start_node() sets the film (h_start, clamped to the film range)
  // and resets the bracket, the caller evaluates every node's at once; local_update() is one
  // iteration on last_[i] (the film it leaves in h_[i]: the solution when done, else the next film
  // to evaluate); solve_locals() runs every node's iterations in rounds; solve_asperity() is the
  // full-boundary branch (h ≤ σ). The bools: the load balance met its tolerance.
  enum class LocalStep : std::uint8_t { kNext, kConverged, kStopped, kAsperity };
  void start_node(int i, double h_start) noexcept;
  LocalStep local_update(int i) noexcept;
  bool finish_local(int i, LocalStep r) noexcept;
  bool solve_asperity(int i) noexcept;
  bool solve_locals() noexcept;
  double film_now(std::size_t cell) const noexcept;
  void move_ring(double z_new) noexcept;
  double cell_supply(int i) const noexcept;
  void refresh_rates(std::span<const double> t_K) noexcept;
  double distortion(int i, double z) const noexcept;

  const RingEstimatorModel& m_;
  int n_, m_cells_;
  double dz_, cell_area_;
  // Film state.
  std::vector<double> h_, h_prev_, h_older_, h_oldest_, h_pred_;  // films: now, 1–3 steps ago
  std::vector<NodeConditions> cond_;
  std::vector<ReducedSection> last_;                     // last evaluation per node …
  std::vector<double> last_h_;                           // … and its film
  std::vector<double> target_, k_, d_, f_l_, reaction_;  // reaction_: F_L − F_R, last step
  int steps_done_{0};
  // Outputs.
  std::vector<double> f_hyd_, f_asp_, fric_, power_, film_left_, supply_, x1_, wear_rate_;
  std::vector<Regime> regime_;
  std::vector<std::uint8_t> limit_;       // node at its detachment limit (local_update)
  std::vector<double> lo_, hi_;           // local solve: bracket (−1: no side yet) …
  std::vector<ReducedSection> lo_eval_;   // … the evaluation at lo_ …
  std::vector<int> active_;               // … and the nodes still iterating (solve_locals;
                                          // in the coupling: the nodes to evaluate)
  std::vector<int> all_nodes_;            // 0 … N − 1 (every node's evaluation at once)
  std::vector<double> visc_T_, visc_mu_;  // viscosity lookup per node: temperature → μ …
  std::vector<std::uint8_t> visc_oor_;    // … and its out-of-range flag
  std::vector<double> deposit_;           // film to deposit at the next move (downstroke only)
  // Bore film cells (lazy evaporation) and wear.
  std::vector<double> cell_film_, cell_time_, cell_rate_, bore_wear_, ring_wear_;
  std::vector<double> cell_T_;  // the temperature cell_rate_ was set from (NaN: none yet)
  int rate_row_{0};
  double time_s_{0.0}, z_ring_{0.0}, v_{0.0}, f_r_{0.0}, residual_{0.0}, total_power_{0.0};
  int evaluations_{0}, coupling_its_{0};
  // Coupling workspace.
  Eigen::VectorXd x_, r_, q_, y_, dh_, tmp_, y_x_;  // y_x_: y_ at x_ during the line search
  Eigen::VectorXf kf_, zf_, pf_, qf_, yf_, tf_, dhf_, syf_, sdhf_;  // the CG's; sdhf_ = S·dhf_
};

}  // namespace ringguard::models
