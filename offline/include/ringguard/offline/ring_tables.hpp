// Generator of the ring tables (models/ring_tables.hpp) and of the reduced estimator's ring
// data (models/ring_estimator.hpp) from an EngineConfig.
//
// Every face-table node is one prescribed-film section solve (RingSectionSolver::solve_film,
// explicit squeeze, no warm start — so a node's values depend on its coordinates only) with
// the configured face profile, roughness, boundary condition, face nodes and below-ring
// factor, at the source (μU, μḣ, p_top) that the node's (X, η, G, Ŝ) stand for (reference
// load scale N = 1000 N/m, μ = 0.01 Pa·s: any choice gives the same values, the section being
// homogeneous in its sources — ring_tables.hpp); per (face, X, G, Ŝ) the flooded solve comes
// first and gives q_fl, then ψ_det = min q(x₁)/q_fl (48 samples + golden section), and the
// η < 1 nodes get h̄ = ψ·q_fl/U, ψ = ψ_det + max(η, 1e-4)(1 − ψ_det). The sliding share a/N
// is floored at 1e-6 so
// that the U → 0⁺ limit (starved, with finite h̄) is what the edge nodes hold.
// Parallel over nodes with TBB; results are bit-identical for any thread count.
//
// Setup-time and offline: allocates, may take seconds, throws std::invalid_argument for a
// configuration validate() rejects or the estimator does not support (piston tilt), and
// std::runtime_error if a section solve fails at a node.
#pragma once

#include <cstddef>
#include <functional>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_tables.hpp"

namespace ringguard::offline {

/// Grid of the ring tables (10.3 MiB on the optical engine). Defaults chosen by measurement
/// (tests/unit/test_ring_tables.cpp against direct section solves, test_ring_estimator.cpp
/// against the full cycle solve; RINGGUARD_TABLE_GRID overrides them there for studies):
/// squeeze J 6 → 9 took the off-grid film p95 from 5.5 % to 2.4 %; η 17 → 33 the starved
/// friction error from 5 % to 2 %; G 10 → 16 the film at firing TDC from 0.6 % to 0.3 %,
/// which the asperity load (d ln F_a/d ln h ≈ −13 there) and so the wear need.
struct RingTableGrid {
  double film_log_min{-6.9};         ///< X₀ = ln(h/σ − 1) at the first node (h = 1.001σ)
  double film_log_max{4.6};          ///< X at the last node (h ≈ 100σ)
  int film_nodes{58};                ///< X nodes, uniform (step 0.2)
  int supply_nodes{33};              ///< η nodes on [0, 1], uniform (upstroke face; downstroke: 1)
  int gas_intervals{16};             ///< K: G nodes (k/K)³, k = 0 … K
  int squeeze_intervals{9};          ///< J: Ŝ nodes ±(j/J)³, j = 0 … J
  int asperity_nodes{256};           ///< λ = h/σ nodes on [1/32, 8] (step 1/32)
  double temperature_min_K{233.15};  ///< viscosity / evaporation tables, uniform in T
  double temperature_max_K{773.15};
  double temperature_step_K{0.5};
};

struct RingTableProgress {
  std::size_t done{0};   ///< section solves finished
  std::size_t total{0};  ///< section solves in all
};

struct RingTableReport {
  std::size_t solves{0};
  std::size_t warnings{0};  ///< solves whose status was not kConverged (values still used)
  double wall_s{0.0};
};

/// Generates the tables. `progress` (may be empty) is called from worker threads, serialised
/// (never concurrently), at most every 1/200 of the work; `threads` ≤ 0: TBB's default.
[[nodiscard]] models::RingTables generate_ring_tables(
    const models::EngineConfig& cfg, const RingTableGrid& grid = {},
    const std::function<void(const RingTableProgress&)>& progress = {}, int threads = 0,
    RingTableReport* report = nullptr);

/// The estimator's ring data from the same configuration as the cycle solve uses: the ring FE
/// compliance (bending only, as cycle.cpp projects it), the elastic pressure, the dry fit,
/// the bore distortion at the bore cell centres, the geometry.
[[nodiscard]] models::RingEstimatorData make_ring_estimator_data(const models::EngineConfig& cfg);

/// The section inputs the cycle solve builds for a node (face, contact, boundary condition,
/// nodes, tolerance, wear, friction), without the per-step fields. For tests and tools.
[[nodiscard]] models::SectionInputs section_inputs(const models::EngineConfig& cfg);

}  // namespace ringguard::offline
