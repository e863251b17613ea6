// The full 3-D top-ring cycle solve (dissertation chapters 3–4): 91 ring nodes × 101 face
// nodes each crank step, coupled through the ring's conformability, over a bore film grid
// with deposition, evaporation and supply, with Archard wear accumulated on bore and ring.
//
// Per step (crank angle θ, time step Δt = Δθ/(6·rpm)):
//  1. kinematics and gas pressures: cylinder (table or motored polytropic), ring back
//     pressure (factor × cylinder gauge, or a table), pressure under the ring;
//  2. the ring's top edge moves to z(θ): downstrokes uncover bore cells, which receive the
//     film the ring left (§4.3.1); upstrokes cover cells, whose oil the ring picks up;
//  3. per node i, the section (ring_section.hpp) with the local viscosity μ(T_bore), face
//     twist from piston tilt, the supply h̄_i on upstrokes (bore state, a constant, or none)
//     and implicit squeeze; the nodes are coupled by the ring's conformability (eqs. 15–17):
//         h_i = d_i − [C (F_R − F_L(h))]_i − t₀ − t_x cos φ_i − t_y sin φ_i,
//     with d the bore distortion at the ring, C the ring's bending compliance (modes n ≥ 2,
//     ring_fe.hpp), F_R = (p_back + p_e)·b the applied load, F_L = F_h + F_a the lubrication
//     reaction, and the ring's mean radius t₀ and translation (t_x, t_y) free: the ring
//     floats in its groove and its tension is carried as the constant elastic pressure p_e.
//     Three balances close the system: Σ(F_R − F_L)·{1, cos φ, sin φ} = 0. Newton on
//     (h, t₀, t_x, t_y) with the sections' analytic stiffness, to `coupling_tolerance`
//     (the load balance to `tolerance`); where it stalls at a section's detachment limit,
//     the same system is solved for the nodal loads W with h = h(W) (solve_load). A step
//     that meets neither is counted, flagged (step_converged = 0) and keeps the film
//     Newton's last state;
//  4. exposed bore cells evaporate (eq. 23); wear is booked on the cells under the ring.
// Cycles repeat until the film history repeats to `repeat_tolerance`.
//
// Setup-time and offline: allocates, may take seconds. Not for the RT path.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <vector>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/offline/ring_fe.hpp"

namespace ringguard::offline {

struct CycleProgress {
  int cycle{0};  ///< 1-based
  int max_cycles{0};
  int step{0};  ///< 0-based within the cycle
  int steps{0};
};

struct MassBalance {
  double deposited_m3{0}, evaporated_m3{0}, picked_up_m3{0}, stored_change_m3{0};
  double residual_rel{0};  ///< |change − (deposited − evaporated − picked up)| / deposited
};

struct CycleResult {
  int nodes{0}, steps{0}, axial_nodes{0}, cycles_run{0};
  bool repeated{false};
  double repeat_error{0};  ///< max relative change of h_min and h̄ between the last two cycles
  double elastic_pressure_Pa{0};  ///< p_e used
  double crank_step_deg{0};
  // Per step of the last cycle.
  std::vector<double> crank_deg, time_s, ring_velocity_m_per_s, ring_z_m, p_cylinder_Pa, p_back_Pa,
      p_below_Pa;
  std::vector<std::uint8_t> step_converged;  ///< ring coupling met its tolerance
  std::vector<int> step_iterations;          ///< coupling Newton iterations
  // Per step × node of the last cycle, row-major [step · nodes + node].
  std::vector<double> h_min_m, load_hydro_N_per_m, load_asperity_N_per_m, friction_N_per_m,
      x1_over_b, supply_m, film_left_m, bore_film_trr_m;
  std::vector<std::uint8_t> regime, status;
  // Bore grid, [node · axial_nodes + k].
  std::vector<double> bore_phi_rad, bore_z_m, bore_temperature_K, bore_wear_m,
      bore_film_after_intake_m, bore_film_after_power_m;
  std::vector<double> ring_wear_m;           ///< face wear depth per node over the last cycle
  Eigen::MatrixXd compliance_m_per_N_per_m;  ///< ring bending compliance, N × N
  std::vector<double> dry_fit_clearance_m;   ///< ring pressed into the bore at TRR, no oil
  std::vector<MassBalance> mass;             ///< per cycle
  int nonconverged_steps{0};                 ///< last cycle
  int section_warnings{0};                   ///< section statuses other than converged, last cycle
  double wall_s{0}, sections_s{0}, coupling_s{0};  ///< timings over all cycles run
  long section_solves{0};                          ///< section solves (film or load), all cycles
  long film_evaluations{0};                        ///< Reynolds + asperity evaluations inside them
};

/// The top ring of a configuration as the cycle solve models it — shared with everything
/// that must agree with it (the ring tables of the reduced estimator): the ring FE (section
/// for the bore, topology), the elastic pressure p_e (ring.elastic_pressure_Pa, else from
/// the tangential tension, else from the free gap) and the bending compliance P C P on the
/// nodes_around grid, P removing the n = 0, 1 content (the floating ring's mean radius and
/// translation). Requires a configuration that validate() accepts.
struct ConfiguredRing {
  RingFe fe;
  double elastic_pressure_Pa{0.0};
  Eigen::MatrixXd bending_compliance_m_per_N_per_m;
};
[[nodiscard]] ConfiguredRing configured_ring(const models::EngineConfig& cfg);

/// Runs cycles of the configured engine. Throws std::invalid_argument for a configuration
/// that validate() rejects (message lists the issues).
[[nodiscard]] CycleResult run_cycles(
    const models::EngineConfig& cfg,
    const std::function<void(const CycleProgress&)>& progress = {});

}  // namespace ringguard::offline
