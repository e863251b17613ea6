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
#include <span>
#include <string>
#include <vector>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_tables.hpp"

namespace ringguard::offline {

/// Grid of the ring tables (10.55 MiB on the optical engine). Defaults chosen by measurement
/// (tests/unit/test_ring_tables.cpp against direct section solves, test_ring_estimator.cpp
/// against the full cycle solve, `ringguard validate --table-grid` for studies;
/// RINGGUARD_TABLE_GRID overrides them in the tests): squeeze J 6 → 9 took the off-grid film
/// p95 from 5.5 % to 2.4 %; G 10 → 16 the film at firing TDC from 0.6 % to 0.3 %, which the
/// asperity load (d ln F_a/d ln h ≈ −13 there) and so the wear need. Then, at equal size,
/// η 33 → 25 and J 9 → 12: on the optical engine (91 × 101, 1° steps, `ringguard validate`)
/// the hot-spot bore-state point's film p95 went 7.4 → 4.5 %, and the direct-solve film
/// p95 of test_ring_tables 1.8 → 1.0 % (cycle-mean friction stayed ≤ 1.1 %). Ŝ node laws
/// denser at ±1 (cosine, sine) were measured worse than the cubic.
struct RingTableGrid {
  double film_log_min{-6.9};         ///< X₀ = ln(h/σ − 1) at the first node (h = 1.001σ)
  double film_log_max{4.6};          ///< X at the last node (h ≈ 100σ)
  int film_nodes{58};                ///< X nodes, uniform (step 0.2)
  int supply_nodes{25};              ///< η nodes on [0, 1], uniform (upstroke face; downstroke: 1)
  int gas_intervals{16};             ///< K: G nodes (k/K)³, k = 0 … K
  int squeeze_intervals{12};         ///< J: Ŝ nodes ±(j/J)³, j = 0 … J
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
/// Exactly ring_table_layout + ring_table_constants + the one part 0 of 1 of
/// generate_ring_table_part + assemble_ring_tables.
[[nodiscard]] models::RingTables generate_ring_tables(
    const models::EngineConfig& cfg, const RingTableGrid& grid = {},
    const std::function<void(const RingTableProgress&)>& progress = {}, int threads = 0,
    RingTableReport* report = nullptr);

// ---- Sharding: the face tables (all but a few milliseconds of the work) split into n
// deterministic parts that can run on different machines and be assembled into tables
// bit-identical to generate_ring_tables (every node's values depend on its coordinates
// only). The unit of work is a column (face, X, G, Ŝ): one flooded solve, ψ_det and the η
// nodes. Columns are numbered upstroke first, c = (iX·nG + iG)·nŜ + iŜ, then downstroke
// (+ nX·nG·nŜ); part i of n holds the columns c ≡ i (mod n), in increasing c, so every part
// gets its share of the (costlier) upstroke columns.

/// Columns of a grid's face tables (2·nX·nG·nŜ).
[[nodiscard]] std::size_t ring_table_columns(const RingTableGrid& grid);

/// The grid as canonical text ("film_log_min=-6.9 … temperature_step_K=0.5", %.17g), equal
/// exactly when every field is: what shard files record and the merge compares.
[[nodiscard]] std::string ring_table_grid_text(const RingTableGrid& grid);

/// The face tables' node sets of the grid (axes filled; values, inlet and detach sized and
/// zero; nothing else set). Throws std::invalid_argument for a bad grid.
[[nodiscard]] models::RingTables ring_table_layout(const RingTableGrid& grid);

/// Everything of the tables that is not a face table: asperity, viscosity and evaporation
/// tables and the scalar constants (milliseconds), written into `t`.
void ring_table_constants(const models::EngineConfig& cfg, const RingTableGrid& grid,
                          models::RingTables& t);

/// Part `index` of `count` of the face-table work.
struct RingTablePart {
  int index{0};
  int count{1};
  std::size_t columns{0};      ///< ring_table_columns of the grid it was made for
  std::vector<float> values;   ///< per column of the part, in increasing column order, its
                               ///< η nodes (upstroke nη, downstroke 1) × kFaceQuantities,
                               ///< η index ascending
  std::vector<double> inlet;   ///< f_in per column of the part
  std::vector<double> detach;  ///< ψ_det per column of the part
  std::size_t solves{0};       ///< section solves (η nodes) of the part
  std::size_t warnings{0};     ///< of them not kConverged (values still used)
};

/// Computes part `index` (0 ≤ index < count, count ≥ 1) — `progress` and `threads` as for
/// generate_ring_tables, progress counting this part's solves. Throws as generate_ring_tables.
[[nodiscard]] RingTablePart generate_ring_table_part(
    const models::EngineConfig& cfg, const RingTableGrid& grid, int index, int count,
    const std::function<void(const RingTableProgress&)>& progress = {}, int threads = 0,
    RingTableReport* report = nullptr);

/// Fills the face values, inlet and detach of `t` (from ring_table_layout of the same grid)
/// from `parts`, given in any order. Throws std::invalid_argument naming the part when the
/// parts disagree on count or columns, a part is missing, given twice or has the wrong size.
void assemble_ring_tables(std::span<const RingTablePart> parts, models::RingTables& t);

/// The estimator's ring data from the same configuration as the cycle solve uses: the ring FE
/// compliance (bending only, as cycle.cpp projects it), the elastic pressure, the dry fit,
/// the bore distortion at the bore cell centres, the geometry.
[[nodiscard]] models::RingEstimatorData make_ring_estimator_data(const models::EngineConfig& cfg);

/// The section inputs the cycle solve builds for a node (face, contact, boundary condition,
/// nodes, tolerance, wear, friction), without the per-step fields. For tests and tools.
[[nodiscard]] models::SectionInputs section_inputs(const models::EngineConfig& cfg);

}  // namespace ringguard::offline
