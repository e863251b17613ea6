// Ring tables: the top-ring face section (ring_section.hpp) condensed into lookup tables for
// the reduced estimator (ring_estimator.hpp). Generated offline (offline/ring_tables.hpp),
// stored by the artefact container, read here through const views.
//
// Why four axes, and why they are exact. For a fixed face profile, roughness σ and ratio
// r = p_bottom/p_top (the configured below-ring factor), the section's film at h_min (eq. 5
// with the flow factors of eqs. 6–7, the half-Sommerfeld/Reynolds conditions of eqs. 9–10
// and the starvation flux balance q(x₁) = U·h̄ of eqs. 20–22) depends on the sources
//     μU (sliding),  μḣ (squeeze),  p_top (gas pressure; p_bottom = r·p_top)
// only linearly before cavitation, and the cavitation clip (p ≥ 0), the Reynolds
// complementarity and the flux balance (μq = μU·h̄ on both sides) are all positively
// homogeneous of degree one. So the hydrodynamic load, the viscous friction and μ·flux are
// homogeneous of degree one in (μU, μḣ, p_top), and x₁ and the film left behind (q_out/U)
// of degree zero: the section is a function of the film, the supply and the *direction* of
// the source vector — not of μ, U, ḣ or p separately. With the load scales of a barrel face
// of curvature α = 4δ/b² (δ = crown height, floored at 10σ so that a flat face has a scale)
//     a = μU/(αh)              sliding load scale (N/m): the parabolic slider's F_h ∝ μU/(αh)
//     c = μḣ/(αh)^{3/2}        squeeze load scale (N/m, signed, ḣ > 0 separating): the
//                              closed-form parabolic squeeze film carries ∝ μ|ḣ|/(αh)^{3/2}
//     g = p_top·b              gas load scale (N/m)
//     N = a + |c| + g,
// the section is tabulated as
//     F_h = N·f_load(X, η, G, Ŝ),  F_visc = N·f_fric(…),  x₁/b = f_x1(…),
//     film_left = f_q(…)·h·N/a   (f_q = film_left·a/(N·h), finite as U → 0),
// on the axes
//     X = ln(h/σ − 1)          film above the roughness (h ≤ σ carries no hydrodynamic load,
//                              PHYSICS.md: φx = 0), uniform;
//     ψ = U·h̄/q_fl ∈ [0, 1]   supplied oil flux over the flux the flooded film takes in,
//                              q_fl = q(x₁ = 0) (eqs. 20–22: the section is flooded exactly
//                              when U·h̄ ≥ q_fl), uniform; ψ ≥ 1 (or q_fl ≤ 0) is flooded
//                              and held at ψ = 1 — exact, not an extrapolation. Aligning
//                              the flooded→starved kink (x₁ = max(0, …)) with the node ψ = 1
//                              keeps it out of every cell; a plain h̄/h axis cuts it at a
//                              film-dependent place (measured: 10–15 % film errors on
//                              starved upstrokes). q_fl is itself tabulated,
//                              μq_fl = N·h·f_in(X, G, Ŝ) (homogeneous of degree one), from
//                              the flooded solves. The other end is aligned too: below
//                              ψ_det = min_x₁ q(x₁)/q_fl no attached film can carry the supply
//                              and the film detaches (x₁ = b, F_h = 0 — a jump of the load,
//                              the section's kDetachmentLimit); ψ_det(X, G, Ŝ) is tabulated
//                              and the axis is η = (ψ − ψ_det)/(1 − ψ_det) ∈ [0, 1], so no
//                              cell straddles the jump either (measured: it removed 5–10 %
//                              film and 30–80 % friction errors late on starved upstrokes).
//                              Downstroke faces are always flooded in the cycle solve: one
//                              node, η = 1;
//     G = g/N ∈ [0, 1]         gas share of the source, cubic spacing (k/K)³;
//     Ŝ = (c/N)/(1 − G) ∈ [−1, 1]  squeeze share of the rest, signed cubic spacing.
// G and Ŝ span the whole simplex |c|/N + g/N ≤ 1, so the dead centres (U → 0, where a
// μU-normalised table would blow up) are ordinary interior/edge points: the sliding share
// a/N = (1 − G)(1 − |Ŝ|) → 0 there. Interpolation is multilinear in (X, η, G, Ŝ) — linear
// in G and Ŝ themselves (not in their cube roots), so a response linear in the gas or squeeze
// share, as it is wherever cavitation does not move, is reproduced exactly between nodes.
//
// Asperity load: Greenwood–Tripp, eq. (11) integrated over the face (eq. 14) with the section
// solver's own quadrature, tabulated as ln F_a against λ = h/σ (uniform, linear in ln F_a;
// the section cuts its nodes beyond λ = 8, so F_a = 0 there). Viscosity and evaporation rate
// against temperature: ln μ and ln ṁ''/ρ linear on uniform temperature grids.
//
// Extrapolation policy (every axis):
//   X < X₀ (σ < h < σ(1 + e^{X₀})): f held at X₀ (the load stays N·f, finite; the section's
//     load grows without bound as h → σ⁺, so this under-states it in a band of width
//     σ·e^{X₀}); h ≤ σ: F_h = 0, exactly as the section. X > X_max: f held (F_h ∝ N, the
//     thick-film asymptote of every source). Both flagged (out_of_range).
//   η, G, Ŝ: cover their whole domain; no extrapolation (ψ < ψ_det: detached, exact).
//   λ < 0: ln F_a continued linearly with the first interval's slope; λ > λ_max: 0.
//   Temperature outside a 1-D table: value held at the end node, flagged.
//
// Views are plain (pointer, size) spans over contiguous row-major arrays, so the artefact
// container can store and map them without copies. Face values are interleaved per node:
// value[((((iX·nη + iη)·nG + iG)·nŜ + iŜ)·kFaceQuantities + q]; the flooded inlet flux
// f_in and ψ_det at [(iX·nG + iG)·nŜ + iŜ].
// Every evaluation function is noexcept and performs no heap allocation.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace ringguard::models {

/// The quantities stored at each face-table node, in this order.
enum FaceQuantity : int {
  kLoad = 0,      ///< f_load = F_h/N (dimensionless)
  kFriction = 1,  ///< f_fric = F_visc/N (dimensionless)
  kAttach = 2,    ///< f_x1 = x₁/b (dimensionless), 0 flooded, 1 no attached film
  kFilmLeft = 3,  ///< f_q = film_left·a/(N·h) (dimensionless)
};
inline constexpr int kFaceQuantities = 4;

/// One table axis: strictly increasing node values. `uniform` nodes allow O(1) lookup.
struct AxisView {
  std::span<const double> nodes;  ///< node values in the axis variable (unit: `unit`)
  bool uniform{false};            ///< nodes equally spaced (lookup by division)
  const char* name{""};           ///< e.g. "ln(h/sigma-1)"
  const char* unit{""};           ///< "1" for dimensionless
  /// Optional, the lookup's divisions done beforehand (AxisLookup): per cell
  /// 1/(nodes[i+1] − nodes[i]), or for a uniform axis the one value (n − 1)/(last − first).
  /// The same quotients locate() otherwise forms per lookup, so the cells, weights and their
  /// derivatives are bit-identical either way; empty: locate() divides.
  std::span<const double> inv_width;
  /// Optional, for a non-uniform axis, the lookup's search done beforehand (AxisLookup): the
  /// axis cut into equal bins, index_scale = bins/(last − first), index[b] the cell of bin b's
  /// lower edge. locate() then starts from its bin's cell and steps to x's (a node or two on a
  /// cubic axis) instead of comparing x with every node: the same cell, so bit-identical
  /// samples; empty: locate() compares.
  std::span<const int> index;
  double index_scale{0.0};
};

/// An axis's lookup work done once (setup time): its inverse cell widths (n − 1 values, or one
/// for a uniform axis) and, for a non-uniform axis, its bin index (16 bins per cell, at most
/// 1024); both empty for an axis of < 2 nodes. attach() points a view of the same nodes at
/// them (AxisView::inv_width, index, index_scale); the caller keeps this object as long as
/// that view.
struct AxisLookup {
  explicit AxisLookup(const AxisView& a);
  void attach(AxisView& a) const noexcept;
  std::vector<double> inv_width;
  std::vector<int> index;
  double index_scale{0.0};
};

/// One ring face (the face's leading edge: upstroke = top edge leads, downstroke = bottom).
struct FaceTableView {
  AxisView film;                  ///< X = ln(h/σ − 1)
  AxisView supply;                ///< η = (ψ − ψ_det)/(1 − ψ_det), ψ = U·h̄/q_fl
  AxisView gas;                   ///< G = g/N
  AxisView squeeze;               ///< Ŝ = (c/N)/(1 − G)
  std::span<const float> values;  ///< kFaceQuantities per node (layout: file comment); single
                                  ///< precision (6e-8 relative, far below the interpolation
                                  ///< error; halves the artefact and the cache footprint)
  std::span<const double> flooded_inlet;  ///< f_in = μq_fl/(N·h) on (X, G, Ŝ)
  std::span<const double> detach_psi;     ///< ψ_det = min q/q_fl on (X, G, Ŝ), 0 … 1
};

/// A 1-D table y(x) on a uniform grid x_i = x0 + i·dx, linear in y or, when `log_values`,
/// in ln y (values then hold ln y). Policy: held at the end values outside (flagged).
struct UniformTableView {
  double x0{0.0};
  double dx{1.0};
  std::span<const double> values;
  bool log_values{false};
  const char* x_unit{""};
  const char* y_unit{""};
};

/// Everything the reduced section needs, as views.
struct RingTablesView {
  FaceTableView upstroke;         ///< ring moving towards the head (v ≤ 0): top edge leads
  FaceTableView downstroke;       ///< ring moving towards the crankcase (v > 0): bottom edge leads
  UniformTableView asperity;      ///< ln F_a (N/m) against λ = h/σ
  UniformTableView viscosity;     ///< ln μ (Pa·s) against T (K)
  UniformTableView evaporation;   ///< ln(film evaporation rate, m/s) against T (K)
  double sigma_m{0.0};            ///< composite roughness σ the tables were made for (m)
  double width_m{0.0};            ///< ring axial width b (m)
  double curvature_per_m{0.0};    ///< α = 4δ_eff/b² of the load scales (1/m)
  double below_ring_factor{0.0};  ///< r = p_bottom/p_top baked into the face tables
  double boundary_friction{0.0};  ///< μ_b of the asperity friction (config value)
  double regime_share{0.01};      ///< share below which a load component is absent
};

/// Owning storage of a RingTablesView (setup time; vectors allowed).
struct RingTables {
  struct Face {
    std::vector<double> film, supply, gas, squeeze, inlet, detach;
    std::vector<float> values;
  };
  Face upstroke, downstroke;
  double asperity_lambda0{0.0}, asperity_dlambda{1.0};
  std::vector<double> asperity_ln_N_per_m;
  double viscosity_T0_K{0.0}, viscosity_dT_K{1.0};
  std::vector<double> viscosity_ln_Pa_s;
  double evaporation_T0_K{0.0}, evaporation_dT_K{1.0};
  std::vector<double> evaporation_ln_m_per_s;
  double sigma_m{0.0}, width_m{0.0}, curvature_per_m{0.0}, below_ring_factor{0.0},
      boundary_friction{0.0}, regime_share{0.01};

  /// Views over this object's storage (valid while it lives and is not resized).
  [[nodiscard]] RingTablesView view() const noexcept;
  /// Bytes of table data (values and axes).
  [[nodiscard]] std::size_t bytes() const noexcept;
};

/// Grid shapes: the node sets the generator uses and the estimator expects.
/// X uniform on [x0, x1] with n nodes; η uniform on [0, 1]; G_k = (k/K)³, k = 0 … K;
/// Ŝ_j = sign·(|j|/J)³, j = −J … J.
[[nodiscard]] std::vector<double> uniform_nodes(double lo, double hi, int n);
[[nodiscard]] std::vector<double> cubic_nodes(int k_max);         ///< K+1 nodes on [0, 1]
[[nodiscard]] std::vector<double> signed_cubic_nodes(int j_max);  ///< 2J+1 nodes on [−1, 1]

/// Interpolated face quantities at one point with their partial derivatives.
struct FaceSample {
  std::array<double, kFaceQuantities> q{};  ///< f_load, f_fric, f_x1, f_q
  /// ∂q/∂X, ∂q/∂η, ∂q/∂G, ∂q/∂Ŝ per quantity (0 along a clamped axis)
  std::array<double, kFaceQuantities> d_dX{}, d_deta{}, d_dG{}, d_dS{};
  bool out_of_range{false};  ///< X outside its axis (held, see the policy)
};

/// Multilinear interpolation of the face table at (X, η, G, Ŝ). Coordinates outside an axis
/// are clamped (the derivative along a clamped axis is 0). No allocation.
[[nodiscard]] FaceSample sample_face(const FaceTableView& t, double X, double eta, double G,
                                     double S_hat) noexcept;

/// A (X, G, Ŝ) table of the face (flooded_inlet or detach_psi), trilinear, with partials.
struct ColumnSample {
  double value{0.0}, d_dX{0.0}, d_dG{0.0}, d_dS{0.0};
};
[[nodiscard]] ColumnSample sample_column(const FaceTableView& t, std::span<const double> column,
                                         double X, double G, double S_hat) noexcept;

/// y and dy/dx of a uniform 1-D table (see UniformTableView for the policy).
struct TableValue {
  double value{0.0};
  double d_dx{0.0};
  bool out_of_range{false};
};
[[nodiscard]] TableValue sample_uniform(const UniformTableView& t, double x) noexcept;

/// Asperity load F_a (N/m) and dF_a/dh at film h (m): ln-linear table in λ = h/σ; 0 beyond
/// the table; for λ < 0 continued with the first interval's slope. σ = 0: {0, 0}.
[[nodiscard]] TableValue asperity_load(const RingTablesView& t, double h_m) noexcept;

/// The physical conditions of one node at one step (what the section would be given).
struct NodeConditions {
  double ring_velocity_m_per_s{0.0};  ///< v, positive towards the crankcase
  double viscosity_Pa_s{0.01};        ///< μ > 0
  double pressure_top_Pa{0.0};        ///< cylinder gauge at the top edge (Pa) ≥ 0; the bottom
                                      ///< edge sees below_ring_factor × this
  double supplied_film_m{0.0};        ///< h̄ on upstrokes (m); ≤ 0 or +inf: fully flooded
  /// Squeeze: ḣ = (h − previous_h_min_m)/time_step_s when time_step_s > 0 (implicit,
  /// backward Euler), else ḣ = squeeze_rate_m_per_s (explicit).
  double previous_h_min_m{0.0};
  double time_step_s{0.0};
  double squeeze_rate_m_per_s{0.0};
};

/// The reduced section at film h: what RingSectionSolver::solve_film would return, from the
/// tables. Derivatives are total derivatives along h (through ḣ when implicit).
struct ReducedSection {
  double load_hydro_N_per_m{0.0};
  double load_asperity_N_per_m{0.0};
  double d_load_d_h{0.0};      ///< d(F_h + F_a)/dh (N/m per m), typically < 0
  double d_asperity_d_h{0.0};  ///< dF_a/dh (N/m per m), ≤ 0 (the part of d_load_d_h due to F_a)
  double friction_viscous_N_per_m{0.0};
  double x1_over_b{0.0};
  double film_left_m{0.0};
  /// d/dh of friction_viscous_N_per_m (N/m per m), x1_over_b (1/m) and film_left_m (m/m):
  /// the outputs moved along them are first-order exact (ring_estimator.cpp extrapolated();
  /// 0 where the output is clamped or the section has no attached film).
  double d_friction_d_h{0.0}, d_x1_d_h{0.0}, d_film_left_d_h{0.0};
  bool out_of_range{false};
  bool detached{false};  ///< starved below ψ_det: no attached film (F_h = 0)
  /// Where the film sits among the supply regimes, for a load balance that must not step
  /// blindly across their boundaries (the load has a kink at ψ = 1 and jumps at ψ = ψ_det).
  /// Set only where a supply limits the section (upstroke, finite h̄ > 0, a source, h > σ):
  /// w = q_fl/(U·h̄) = 1/ψ, smooth in h through q_fl = 0 (flooded: w ≤ 1), and the
  /// detachment boundary pd·w = 1 (detached: pd·w > 1) with pd = ψ_det; dw/dh and dpd/dh
  /// along h. pd and its derivative are computed only where w > 1 (else 0).
  bool supply_limited{false};
  double supply_w{0.0}, d_supply_w_d_h{0.0};
  double detach_psi{0.0}, d_detach_psi_d_h{0.0};
};

/// Reduced section at film h (m) for node conditions c: loads, outputs and the supply-
/// boundary functions, each with its h-derivative. No allocation.
[[nodiscard]] ReducedSection reduced_section(const RingTablesView& t, const NodeConditions& c,
                                             double h_m) noexcept;

/// The reduced section of several nodes: out[i] = reduced_section(t, c[i], h_m[i]) for every i
/// in `nodes` (indices into c, h_m and out, each < their sizes), bit for bit (a NaN's sign
/// aside: h = 0 on smooth tables, σ = 0, outside the estimator's range). The evaluations
/// run phase by phase over batches of nodes (ring_tables.cpp), which overlaps them in the
/// pipeline where whole evaluations one after the other do not. No allocation.
void reduced_sections(const RingTablesView& t, std::span<const NodeConditions> c,
                      std::span<const double> h_m, std::span<ReducedSection> out,
                      std::span<const int> nodes) noexcept;

}  // namespace ringguard::models
