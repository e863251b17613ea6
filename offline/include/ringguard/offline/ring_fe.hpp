// In-plane conformability of the top ring: curved-beam finite elements (dissertation §3.4.4,
// §3.5.1 — the 91-node ring model, here in-plane only; eqs. (15)–(17) close the loads).
//
// Model. The ring is a circular beam of centroid (mean) radius R, rectangular section of
// axial width b and radial thickness a (A = a·b, in-plane I = b·a³/12), Young's modulus E,
// shear modulus G = E/(2(1+ν)). N nodes sit evenly on the centroid line, φ_j = 2πj/N, node 0
// at φ = 0 (the thrust side), φ counter-clockwise seen from the cylinder head. Each node has
// u_r (outward +), u_t (towards increasing φ) and the section rotation θ. The elements are
// circular arcs whose stiffness comes from the flexibility method (unit-load/Castigliano)
// with the exact statics of the arc and complementary energy ∫(M²/EI + N²/EA + V²/κGA) ds,
// κ = 5/6 (shear optional): the element is exact for this (thin curved Timoshenko) beam
// theory, so nodal displacements under nodal loads carry no discretisation error and the only
// approximation left is lumping the distributed load onto the nodes (below).
//
// Topology (RingFeOptions::topology):
//  - kSplitAtAntiThrust (default): the ring gap sits at φ = π with free ends. N must be odd;
//    the element between nodes (N−1)/2 and (N+1)/2 is left out, so the tips are the nodes at
//    φ = π ∓ π/N and the modelled gap is one element long (2πR/N ≈ 3 mm at N = 91, instead of
//    a real closed gap of ~0.3 mm: the ring is 1/N too short; every node still carries its
//    full tributary load, which is the midpoint rule for a load acting round the whole bore).
//    The gap gives the ring its soft breathing (n = 0) mode: the tension-closed ring
//    follows a uniform bore growth g with little change of contact pressure, as a real ring
//    does — thin theory: the load falls uniformly by EI·g/(R³·R_f) (2 % of F_R for 20 µm on
//    the optical engine's ring) while the free tips, which cannot carry the end moment
//    EI·g/R² that the new radius needs, lift over a few degrees. Likewise in an order-n bore
//    the tips lift locally (carrying a concentrated load beside the lifted nodes) well below
//    the back's conformability threshold; the continuum ring does so for any amplitude.
//  - kClosed: a closed ring (no gap), rotationally invariant (C_ij depends on |i − j| mod N).
//    A known simplification: its breathing mode is extensional, ~10³–10⁴ times stiffer than
//    the split ring's, so a closed ring cannot follow an n = 0 bore change, and its free
//    shape for uniform pressure is just a larger circle. Used for the Fourier-mode oracles.
//
// Loads and units. Loads are radial forces per unit circumference of the running face — the
// bore (N/m, outward positive) — the unit the ring-section solver and eq. (16) use
// (F_R = (p_back + p_e)·b, F_L = F_h + F_a per unit circumference). Node j's load w_j acts on
// its tributary arc of the face, 2πR_f/N with R_f = R + a/2 (= bore/2), and is lumped into a
// radial nodal force w_j·2πR_f/N on the centroid line. Per unit *centroid* length that is
// q = w·R_f/R: a pressure p on the face gives w = p·b and the closed ring's breathing is
// u_r = p·b·R_f·R/(E·A) = p·R·R_f/(E·a). Lumping is exact for the resultant and, for a
// smooth load sampled at the nodes, leaves only aliased harmonics kN ± n, k ≥ 1 (relative
// error at harmonic n = Σ_k (c_{kN−n} + c_{kN+n})/c_n, c_m the modal compliance: O(N⁻⁴) for
// Euler–Bernoulli, O(N⁻²) once shear dominates c_m at m ≈ N, where the k ≥ 2 terms add
// ~60 % to the first: 2.5e-3 at n = 8, N = 91 for a/R = 0.08). The same aliases make the
// nodal breathing under a uniform load exceed the continuum's by 2Σ_k c_{kN}/c_0
// ≈ π²E/(3κG·N²) (1.3e-3 at N = 91 with shear; 6e-5 without): the local indentation under
// each point load.
//
// Gauge. Radial loads have no moment about the ring centre, so they are self-equilibrated
// when Σ_j w_j cos φ_j = Σ_j w_j sin φ_j = 0. Their response is defined up to a rigid
// translation (and a rotation, which has no radial component). compliance() is the
// projected solution: C = s·P·G·P, s = 2πR_f/N, G the radial flexibility with node 0
// clamped, P = I − E(EᵀE)⁻¹Eᵀ, E = translation_basis() = [cos φ_j, sin φ_j]. So C is
// symmetric positive semi-definite, its null space is exactly span(E), C·w responds to the
// self-equilibrated part P·w of any w, and C·w has no n = 1 content (Eᵀ·C = 0).
//
// How the cycle solver uses it (the relation dry_fit() also solves). Let the ring's free
// shape be the uniform-pressure shape of free_shape_for_uniform_pressure(p_e): closed into
// the round bore R_b it touches everywhere with contact load p_e·b. In a bore of radius
// R_b + d_j, with loads per unit circumference F_R,j = (p_back + p_e)·b (eq. 16, the
// elastic pressure standing for the ring tension) and the film's reaction F_L,j(h_j)
// (eq. 17), the nodal clearance is, exactly within linear elasticity about the fitted ring,
//     h = d − C·(F_R − F_L) − E·T,            (N equations)
//     Eᵀ·(F_R − F_L) = 0,                      (2 equations: Σ net force vector = 0)
// with T = (T_x, T_y) (m) the ring's rigid translation — the ring floats radially in the
// groove, so T is whatever makes the net force vanish (eq. 15 per node, F_R = F_LUB, is the
// converged state). There is no separate "round-bore dry clearance": it is 0 by the choice of
// free shape; a ring with another free shape r_free adds (r_free,uniform − r_free) to d.
// Newton on (h, T) with D = diag(dF_L,j/dh_j) (N/m per m, ≤ 0):
//     [ I − C·D   E ] [δh]     [ h − d + C·(F_R − F_L) + E·T ]
//     [ −Eᵀ·D     0 ] [δT] = − [ Eᵀ·(F_R − F_L)              ].
// Everything is per node; a load given per unit centroid length must be scaled by R/R_f.
// All of this is small-deflection theory about the fitted (closed, round) ring; the free
// shape itself deviates by mm and is the linear (handbook) estimate.
//
// RingFe is built once (dense 3N-DOF solve, heap allocation, throws on bad input); the
// queries are const and thread-safe. Not for the RT path.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

namespace ringguard::offline {

struct RingSection {
  double mean_radius_m{0.0};       ///< R, centroid radius (m) = bore/2 − a/2; > a/2
  double axial_width_m{0.0};       ///< b (m), > 0
  double radial_thickness_m{0.0};  ///< a (m), > 0 (in-plane bending uses I = b·a³/12)
  double youngs_modulus_Pa{0.0};   ///< E (Pa), > 0
  double poisson_ratio{0.3};       ///< ν, −1 < ν ≤ 0.5 (shear modulus G = E/(2(1 + ν)))

  /// The section of a ring whose running face fits a bore of diameter bore_m (m):
  /// R = bore/2 − a/2. No validation here (RingFe's constructor validates).
  [[nodiscard]] static RingSection for_bore(double bore_m, double axial_width_m,
                                            double radial_thickness_m, double youngs_modulus_Pa,
                                            double poisson_ratio) noexcept;
  /// Running-face radius R_f = R + a/2 (m): the bore radius the ring is fitted to.
  [[nodiscard]] double face_radius_m() const noexcept;
  [[nodiscard]] double area_m2() const noexcept;           ///< A = a·b (m²)
  [[nodiscard]] double second_moment_m4() const noexcept;  ///< I = b·a³/12 (m⁴)
  [[nodiscard]] double shear_modulus_Pa() const noexcept;  ///< G = E/(2(1 + ν)) (Pa)
};

enum class RingTopology : std::uint8_t {
  kSplitAtAntiThrust = 0,  ///< gap at φ = π, free ends at φ = π ∓ π/N (N odd)
  kClosed = 1,             ///< closed ring, rotationally invariant
};

/// Timoshenko shear coefficient of the rectangular section.
inline constexpr double kRectangleShearCoefficient = 5.0 / 6.0;
inline constexpr int kMinRingNodes = 8;
inline constexpr int kMaxRingNodes = 721;

struct RingFeOptions {
  RingTopology topology{RingTopology::kSplitAtAntiThrust};
  bool shear_deformation{true};  ///< add V²/(κGA) to the element energy (κ = 5/6); false:
                                 ///< Euler–Bernoulli (bending + extension), the classic
                                 ///< thin-ring theory. Shear adds n²·EI/(κGA·R²) to the
                                 ///< order-n compliance relative to bending: ~2.7 % at n = 4
                                 ///< for a/R = 0.08.
};

/// What a dry fit's outputs mean.
enum class DryFitStatus : std::uint8_t {
  kConverged = 0,      ///< complementarity met (clearance ≥ 0, load ≥ 0, one of them 0 at
                       ///< every node) and the net force balances; all outputs valid
  kMaxIterations = 1,  ///< active-set limit reached: loads are the last iterate (≥ 0, force
                       ///< balance met); clearances are computed from them as they stand and
                       ///< may be negative where a node still penetrates
  kNoEquilibrium = 2,  ///< fewer than two independent contacts remain (singular contact
                       ///< system) although the centred, unloaded ring would penetrate the
                       ///< bore — not reached in exact arithmetic (the QP always has a
                       ///< solution); outputs NaN
  kInvalidInput = 3,   ///< deviation of wrong size or non-finite, non-finite pressure, p_e < 0
                       ///< or (p_e + p_back)·b ≤ 0; nothing solved, outputs NaN
};

[[nodiscard]] const char* to_string(DryFitStatus s) noexcept;

class RingFe {
 public:
  /// Builds the element stiffness, assembles the ring and computes the compliance.
  /// Throws std::invalid_argument naming the bad value and the accepted range: non-finite
  /// or non-positive R, b, a, E; R ≤ a/2; ν outside (−1, 0.5]; nodes outside
  /// [kMinRingNodes, kMaxRingNodes]; even nodes with kSplitAtAntiThrust.
  /// Cost: a dense Cholesky of 3N − 3 DOF with N right-hand sides and one step of
  /// long-double iterative refinement, which makes C exact to ~1e-13 instead of ~1e-10
  /// (≈ 4 ms at N = 91, 30 ms at N = 181).
  explicit RingFe(const RingSection& s, int nodes = 91, const RingFeOptions& options = {});

  [[nodiscard]] int nodes() const noexcept { return n_; }
  [[nodiscard]] const RingSection& section() const noexcept { return section_; }
  [[nodiscard]] const RingFeOptions& options() const noexcept { return options_; }
  /// φ_j = 2πj/N (rad).
  [[nodiscard]] double node_angle_rad(int j) const noexcept;
  /// Face length each nodal load acts over, 2πR_f/N (m): nodal force = w_j times this.
  [[nodiscard]] double node_load_length_m() const noexcept;

  /// Radial compliance (m per N/m): u_r = C·w, w_j the radial load per unit face
  /// circumference at node j (N/m, outward +), u_r the nodal radial displacements (m).
  /// N×N, symmetric, positive semi-definite, null space span(translation_basis()); the
  /// projected (gauge-fixed) solution described in the file comment.
  [[nodiscard]] const Eigen::MatrixXd& compliance() const noexcept { return compliance_; }
  /// E = [cos φ_j, sin φ_j] (N×2): radial displacement of a unit rigid translation along x
  /// and y, and the direction cosines whose load sums give the net force.
  [[nodiscard]] const Eigen::MatrixXd& translation_basis() const noexcept { return basis_; }

  /// Free (unstressed) shape of the ring that, closed into a round bore of radius
  /// R_b = R_f, presses on it with the uniform elastic pressure p_e (Pa): r_free(φ_j) − R_b
  /// (m) at the nodes, = p_e·b·C·1 (no n = 1 content; the ring may sit anywhere). For the
  /// split ring this is the classic uniform-pressure free shape,
  /// ≈ p_e·b·R_f·R³/(EI)·(1 + ½φ sin φ) less its n = 1 part (thin theory, φ ∈ (−π, π)); for
  /// the closed ring a circle larger by p_e·R·R_f/(E·a) (times 1 + the point-load alias term
  /// of the file comment, 1 + 1.3e-3 at N = 91). Throws std::invalid_argument on a
  /// non-finite or negative p_e.
  [[nodiscard]] Eigen::VectorXd free_shape_for_uniform_pressure(double elastic_pressure_Pa) const;

  /// Split ring: how much the tip separation (along the tip chord, on the centroid line)
  /// grows from the fitted to the free state under p_e (m) — the FE's free gap minus the
  /// closed gap. Thin theory: 3π·p_e·b·R_f·R³/(EI), which is the handbook relation of
  /// elastic_pressure_from_free_gap(). NaN for the closed ring. Throws like
  /// free_shape_for_uniform_pressure.
  [[nodiscard]] double free_gap_change_m(double elastic_pressure_Pa) const;

  /// Elastic pressure from the tangential tension F_t (N), the force that holds the ring
  /// closed at the bore diameter D: the free body of half a ring gives 2·F_t = p_e·b·D, so
  /// p_e = 2·F_t/(b·D) (Pa) (the handbook relation, e.g. the Federal-Mogul/Goetze Piston Ring
  /// Manual). Throws std::invalid_argument on non-finite or negative F_t, or
  /// non-positive b, D.
  [[nodiscard]] static double elastic_pressure_from_tension(double tension_N, double axial_width_m,
                                                            double bore_m);

  /// Elastic pressure from the free gap m (m) — the gap of the free ring minus that of the
  /// closed ring — by the engineering (piston-ring handbook) formula, the one Tomanik-style
  /// conformability analyses start from
  ///     p_e = E·m / (7.07·D·(D/a − 1)³),
  /// which is thin curved-beam theory: the uniform pressure p_e on the face (force p_e·b·D/2
  /// per radian) bends the split ring with M(α) = p_e·b·R_f·R·(1 − cos α) (α from the gap)
  /// and opens it by m = 3π·p_e·b·R_f·R³/(EI), R = (D − a)/2, R_f = D/2 — so 7.07 is
  /// 9π/4 = 7.0686, used here exactly. Uses E and a from s (R from D, not from s). Throws
  /// std::invalid_argument on non-finite or negative gap, D ≤ a, or invalid E or a.
  [[nodiscard]] static double elastic_pressure_from_free_gap(double gap_m, const RingSection& s,
                                                             double bore_m);

  struct DryFit {
    Eigen::VectorXd clearance_m;           ///< h_j ≥ 0 (m): face to bore; 0 where touching
    Eigen::VectorXd contact_load_N_per_m;  ///< c_j ≥ 0 (N/m of circumference); 0 where off
    int iterations{0};      ///< active-set iterations (contact-system solves; 0: centred float)
    bool converged{false};  ///< status == kConverged
    DryFitStatus status{DryFitStatus::kInvalidInput};
    Eigen::Vector2d translation_m{Eigen::Vector2d::Zero()};  ///< T, rigid translation (m)
    double max_force_imbalance_N{0.0};  ///< |Σ (F_R − c_j)·e_r,j|·2πR_f/N (N), ≈ 0
  };

  /// Dry fit in a distorted bore (§3.5.1: "first under dry lubrication, meaning that each
  /// piston ring node is only loaded with ring tension … and groove pressure forces"): the
  /// bore radius at node j is R_b + d_j (d_j outward deviation, m); the ring of free shape
  /// free_shape_for_uniform_pressure(p_e) is loaded by the back pressure p_back (Pa) on the
  /// width b and by the contact loads, no oil. Solves the unilateral contact problem
  ///     h = d − C·(F_R − c) − E·T ≥ 0,  c ≥ 0,  h_j·c_j = 0,  Eᵀ·(F_R − c) = 0,
  /// F_R = (p_back + p_e)·b, as the strictly convex QP min ½cᵀCc + (d − C·F_R)ᵀc subject to
  /// c ≥ 0 and Eᵀc = Eᵀ·F_R (h is the multiplier of c ≥ 0, T that of the force balance) by a
  /// primal active-set method started from the uniform load c = F_R (all touching): each
  /// iteration solves the contact system of the touching set; a node whose load would turn
  /// negative leaves the set (step to the blocking node), the most penetrating off node
  /// rejoins it. The objective falls monotonically and the method ends in finitely many
  /// steps (a round bore: 1 iteration); the limit is 4N + 10 iterations. T has the sign of
  /// the relation above (a translation along e_r,j closes h_j). When the ring carries no
  /// contact load at all (a closed ring in a bore that grew by more than its breathing under
  /// F_R) it floats: c = 0, h ≥ 0, and T is not unique. If the centring translation (h
  /// without n = 1 content) keeps h ≥ 0, that is returned without any solve (iterations 0);
  /// otherwise the active set ends at some T that keeps h ≥ 0 with zero loads at the touching
  /// nodes. Tolerances: loads 1e-12·F_R, clearances 1e-10 of the problem's length scale
  /// (max |d|, F_R·max |C·1|); converged clearances within that tolerance below 0 are
  /// reported as 0. Never throws.
  [[nodiscard]] DryFit dry_fit(const Eigen::VectorXd& bore_deviation_m, double elastic_pressure_Pa,
                               double back_pressure_Pa) const;

 private:
  RingSection section_;
  RingFeOptions options_;
  int n_{0};
  Eigen::MatrixXd compliance_;
  Eigen::MatrixXd basis_;
  Eigen::VectorXd compliance_times_one_;  // C·1 (m per N/m)
  double gap_change_per_load_m_{0.0};     // tip separation growth per unit outward w (m per N/m)
};

}  // namespace ringguard::offline
