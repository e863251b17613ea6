// Mixed lubrication of one top-ring face section (dissertation chapter 3).
//
// Per unit circumference, a section of ring face of axial width b slides on the bore. The
// film is h(x) = h_min + g(x) (ring_face.hpp). The hydrodynamic pressure obeys the averaged
// Reynolds equation across the face, eq. (5),
//     d/ds(φx h³/μ dp/ds) = 6U d/ds(h − σφs) + 12 dh_min/dt,
// with the simplified flow factors of eqs. (6)–(7), φx = (1 − (σ/h)²)², φs = σ/h (φx = 0
// for h ≤ σ: pressure flow stops), solved by a conservative finite-volume scheme on N nodes
// (default 101) over the attached film [x₁, b] (the moving grid of §3.5.1). s is measured
// from the leading edge: the edge where the bore, moving at U = |v| relative to the ring,
// carries oil in (the top edge on an upstroke, the bottom edge on a downstroke).
// Boundary conditions, eqs. (9)–(10): p = p_lead at the attachment point and p = p_trail at
// the trailing edge; half-Sommerfeld clips negative gauge pressure to zero, Reynolds
// enforces p ≥ 0 with p = dp/ds = 0 at rupture (solved as a linear complementarity problem).
// Asperities carry p_a(h) of eq. (11) over the whole face (Greenwood–Tripp).
//
// Load balance, eq. (15): F_R = F_h + F_a, solved for h_min by a safeguarded Newton
// iteration in ln h_min with analytic derivatives (bracketed; bisection when a Newton step
// leaves the bracket).
//
// Starvation, §3.5.2–3.5.3: with a supplied film h̄ on the bore ahead of the leading edge,
// the oil flux the bore brings, q̄ = U h̄ (eq. 21), must equal the flux through the attached
// film. Where dp/dx = 0 that flux is U h₀/2 (eq. 20), which gives h̄ = h₀/2 (eq. 22); the
// solver imposes the flux balance at the attachment point x₁ itself, q(x₁) = U h̄, which is
// eq. (22) for a steady film with equal edge pressures and stays defined when gas pressure or
// squeeze moves the pressure peak. The section is fully flooded when the flooded solution
// needs no more oil than supplied (U h̄ ≥ q_flooded, i.e. h̄ ≥ h₀/2); otherwise x₁ moves
// downstream until both eq. (15) and the flux balance hold. x₁ is the first zero of
// q(x₁) − U h̄ downstream of the leading edge, q(x₁) being the same inlet flux the flooded
// test uses at x₁ = 0; q need not fall monotonically in x₁ (the Couette flux grows again in
// thicker film), so x₁ grows continuously from 0 past the threshold and the film detaches
// (x₁ = b) only when no x₁ brings q down to U h̄. F(h_min) is thus continuous across the
// flooded→starved threshold, with a kink there (x₁ = max(0, …)). When even h_b — the clearance
// at which the asperities alone carry F_R — leaves no attached film, the section is in full
// boundary lubrication at h_min = h_b (§3.5.1).
//
// Regimes (§3.4): fully/partially flooded by x₁ = 0 or x₁ > 0; hydrodynamic when the
// asperity share of the load is below `regime_share`, full boundary when the hydrodynamic
// share is, mixed otherwise.
//
// Film left behind: the rupture point s_c — the first zero of p after its peak (half-
// Sommerfeld), where p = dp/ds = 0 (Reynolds), or the trailing edge — is located between the
// nodes, and the oil the full film carries there, q_out = q(s_c) (Couette + Poiseuille,
// eq. 18; the flux of eq. 5, which only the squeeze changes along the film), stays on the
// bore: film_left = q_out/U. Steady, that is the flux at the pressure peak, U h0/2 (eq. 20),
// so a starved ring passes on the U h̄ it took in (eqs. 21–22). It moves continuously with the
// film, whatever the grid.
//
// Friction per unit circumference: viscous shear of the attached film, τ = μU/h − (h/2)dp/ds
// on the ring (smooth-film shear; the dissertation gives no shear flow factors), with the
// ruptured region beyond s_c carrying a partial film of q_out, plus boundary friction
// μ_b·F_a. Wear: Archard, eq. (1), on F_a.
//
// RingSectionSolver is a workspace sized for kMaxSectionNodes: construct once, then every
// call is noexcept and performs no heap allocation.
#pragma once

#include <array>
#include <cstdint>

#include "ringguard/models/greenwood_tripp.hpp"
#include "ringguard/models/ring_face.hpp"
#include "ringguard/models/wear.hpp"

namespace ringguard::models {

inline constexpr int kMaxSectionNodes = 401;

enum class PressureBoundary : std::uint8_t {
  kHalfSommerfeld = 0,  ///< eq. (9): p = p_lead, p_trail at the ends; negative gauge p → 0
  kReynolds = 1,        ///< eq. (10): p ≥ 0 everywhere, p = dp/ds = 0 where the film ruptures
};

enum class SqueezeMode : std::uint8_t {
  kExplicit = 0,  ///< dh_min/dt = squeeze_rate_m_per_s, fixed during the solve
  kImplicit = 1,  ///< dh_min/dt = (h_min − previous_h_min_m) / time_step_s (backward Euler)
};

/// What a section result means. Every value is documented for the outputs' validity.
enum class SectionStatus : std::uint8_t {
  kConverged = 0,        ///< load balance met to `tolerance`; all outputs valid
  kMaxIterations = 1,    ///< iteration limit reached; outputs are the last iterate and
                         ///< residual_rel says how far from balance it is
  kOutOfTableRange = 2,  ///< converged, but an input is outside the validity range of a
                         ///< property law (viscosity_in_range == false); outputs valid, the
                         ///< viscosity they rest on is extrapolated
  kInvalidInput = 3,     ///< an input is non-finite or out of range; nothing was solved and
                         ///< every numeric output is NaN
  kNoEquilibrium = 4,    ///< no film carries F_R: the face pressure exceeds it even at
                         ///< kMaxFilm_m (ring lift-off; outputs there), or the asperities
                         ///< cannot carry it at any positive clearance (outputs at h = σ)
  kDetachmentLimit = 5,  ///< starved: the balance falls on the film-detachment limit — just
                         ///< thinner, the attached film carries more than needed; just
                         ///< thicker, no film can attach on the supplied oil. Outputs are at
                         ///< that limit (bracket < 1e-9 relative) with the attached film's
                         ///< pressure scaled to carry F_R − F_a; usable, but the film is
                         ///< marginal (typically strong squeeze on a thin supply)
};

/// The five lubrication conditions of §3.4 (numbering as in the dissertation).
enum class Regime : std::uint8_t {
  kFullyFloodedHydrodynamic = 1,
  kPartiallyFloodedHydrodynamic = 2,
  kFullyFloodedMixed = 3,
  kPartiallyFloodedMixed = 4,
  kFullBoundary = 5,
};

[[nodiscard]] const char* to_string(Regime r) noexcept;
[[nodiscard]] const char* to_string(SectionStatus s) noexcept;

/// Largest minimum film the load solve considers (m).
inline constexpr double kMaxFilm_m = 1e-3;

struct SectionInputs {
  FaceProfile profile;                ///< face shape and width b (valid() required)
  double ring_velocity_m_per_s{0.0};  ///< ring axial velocity relative to the bore (m/s),
                                      ///< positive towards the crankcase (as PistonMotion)
  double viscosity_Pa_s{0.01};        ///< dynamic viscosity μ (Pa·s), > 0
  bool viscosity_in_range{true};      ///< false → status kOutOfTableRange when converged
  AsperityContact contact{0.0, 0.04, 1e-3, 1e11};  ///< σ = 0: smooth, no asperity load
  double boundary_friction_coefficient{0.1};       ///< μ_b of asperity friction, 0–1
  double pressure_top_Pa{0.0};                     ///< gauge pressure at the top edge (Pa), ≥ 0
  double pressure_bottom_Pa{0.0};    ///< gauge pressure at the bottom edge (Pa), ≥ 0
  double applied_load_N_per_m{0.0};  ///< F_R per unit circumference (N/m), > 0 for solve_load
  double supplied_film_m{0.0};       ///< h̄ ahead of the leading edge (m); ≤ 0 or +inf:
                                     ///< fully flooded
  SqueezeMode squeeze{SqueezeMode::kExplicit};
  double squeeze_rate_m_per_s{0.0};  ///< dh_min/dt for kExplicit (m/s), > 0 separating
  double previous_h_min_m{0.0};      ///< h_min at the previous step for kImplicit (m)
  double time_step_s{0.0};           ///< step for kImplicit (s), > 0
  PressureBoundary boundary{PressureBoundary::kHalfSommerfeld};
  int nodes{101};             ///< N across the face, 5 … kMaxSectionNodes
  double tolerance{1e-6};     ///< relative load residual |F − F_R|/F_R
  int max_iterations{60};     ///< per Newton loop
  double regime_share{0.01};  ///< load share below which a component "is absent"
  bool warm_start{false};     ///< reuse this solver's previous call: the attachment search
                              ///< starts from its x₁ (moved by dx₁/dh to the new film), and
                              ///< solve_load first tries a ±5 % bracket around its last
                              ///< detachment limit (time stepping: faster; where several
                              ///< attachment points balance, the result may then depend on
                              ///< the call history)
  WearMaterial ring_wear{kNitridedSteelRing};  ///< Archard k and H of the ring (PHYSICS.md)
  WearMaterial bore_wear{kGreyIronLiner};      ///< Archard k and H of the bore
};

struct SectionResult {
  SectionStatus status{SectionStatus::kInvalidInput};
  Regime regime{Regime::kFullyFloodedHydrodynamic};
  int iterations{0};                        ///< evaluations of the film used (all loops)
  double h_min_m{0.0};                      ///< minimum clearance (m)
  double h0_m{0.0};                         ///< film where dp/dx = 0 (pressure peak); with no
                                            ///< interior peak 2·q(x₁)/U (eq. 20); 0 when U = 0
  double h_b_m{0.0};                        ///< clearance at which asperities alone carry F_R (m);
                                            ///< computed when starved, else NaN (critical_film_m)
  double x1_over_b{0.0};                    ///< attachment point from the leading edge / b
  bool starved{false};                      ///< supplied film limited the section (x₁ > 0)
  double load_hydro_N_per_m{0.0};           ///< F_h (N/m)
  double load_asperity_N_per_m{0.0};        ///< F_a (N/m)
  double residual_rel{0.0};                 ///< (F_h + F_a − F_R)/F_R at the result
  double stiffness_N_per_m2{0.0};           ///< −d(F_h + F_a)/dh_min (N/m per m), ≥ 0
  double detachment_capacity_N_per_m{0.0};  ///< kDetachmentLimit only (else NaN): the load
                                            ///< the attached film carries at the limit; every
                                            ///< F_R between F_a and it has the same film
  double friction_viscous_N_per_m{0.0};     ///< film shear on the ring (N/m), opposing sliding
  double friction_boundary_N_per_m{0.0};    ///< μ_b·F_a (N/m)
  double friction_N_per_m{0.0};             ///< total friction, opposing the ring's motion (N/m)
  double friction_power_W_per_m{0.0};       ///< friction·U (W/m)
  double inlet_flux_m2_per_s{0.0};          ///< oil flux entering the film at x₁ (m²/s)
  double film_left_m{0.0};                  ///< oil left on the bore behind the ring, q_out/U
                                            ///< (m): the full film's flux at the rupture
  double ring_wear_rate_m2_per_s{0.0};      ///< Archard worn volume per unit circumference (m²/s)
  double bore_wear_rate_m2_per_s{0.0};      ///< same for the bore
  int n{0};                                 ///< nodes of the attached-film arrays below
  std::array<double, kMaxSectionNodes> x_m{};          ///< face coordinate from the top edge
  std::array<double, kMaxSectionNodes> film_m{};       ///< clearance h at x (m)
  std::array<double, kMaxSectionNodes> pressure_Pa{};  ///< hydrodynamic gauge pressure (Pa)
};

/// One evaluation of the film at a given h_min and attachment point, with derivatives.
struct FilmEvaluation {
  double load_hydro_N_per_m{0.0};
  double load_asperity_N_per_m{0.0};
  double inlet_flux_m2_per_s{0.0};  ///< q(x₁)
  double d_hydro_d_h{0.0};          ///< ∂F_h/∂h_min (N/m per m)
  double d_hydro_d_x1{0.0};         ///< ∂F_h/∂x₁
  double d_asperity_d_h{0.0};       ///< dF_a/dh_min
  double d_flux_d_h{0.0};           ///< ∂q(x₁)/∂h_min
  double d_flux_d_x1{0.0};          ///< ∂q(x₁)/∂x₁
};

class RingSectionSolver {
 public:
  RingSectionSolver() noexcept = default;

  /// Solves eq. (15) for h_min at inputs.applied_load_N_per_m (with starvation when
  /// supplied_film_m > 0). No heap allocation.
  [[nodiscard]] SectionStatus solve_load(const SectionInputs& in, SectionResult& out) noexcept;

  /// The load a prescribed h_min carries (with the attachment point from the flux balance
  /// when starved). applied_load_N_per_m is ignored; residual_rel is 0.
  [[nodiscard]] SectionStatus solve_film(const SectionInputs& in, double h_min_m,
                                         SectionResult& out) noexcept;

  /// h_b: the clearance at which the asperities alone carry applied_load_N_per_m (m); 0
  /// for smooth surfaces, NaN on invalid input. (solve_load reports it only when starved.)
  [[nodiscard]] double critical_film_m(const SectionInputs& in) noexcept;

  /// Low-level: the film at (h_min, x₁) — x₁ measured from the leading edge (m) — with
  /// derivatives. Returns false on invalid input. For tests and table generation.
  [[nodiscard]] bool evaluate(const SectionInputs& in, double h_min_m, double x1_m,
                              FilmEvaluation& out) noexcept;

 private:
  bool prepare(const SectionInputs& in) noexcept;
  void build_grid(double h, double x1) noexcept;
  void solve_pressure(double h, bool tangents) noexcept;
  double eval(double h, double x1, FilmEvaluation& e) noexcept;
  double eval_film(double h, double x1, FilmEvaluation& e) noexcept;
  double asperity(double h, double& d_dh) const noexcept;
  double solve_h_b(double f_r) const noexcept;
  double starved_attachment(double h, FilmEvaluation& e, double& dx1_dh) noexcept;
  double flooded_threshold(double lo, double hi, FilmEvaluation& e) noexcept;
  void finish(double h, double x1, SectionResult& out, double hydro_scale = 1.0) noexcept;

  // Problem constants for the current call.
  const SectionInputs* in_{nullptr};
  double b_{0}, u_{0}, p_lead_{0}, p_trail_{0}, mu_{0}, inv_mu_{0}, sigma_{0}, hdot_{0},
      dhdot_dh_{0};
  double supply_flux_{0}, s_min_{0}, asp_coef_{0}, q0_{0}, q1_{0}, q2_{0};
  bool downstroke_{false}, active_valid_{false}, want_x1_{true}, last_valid_{false};
  double last_h_{0}, last_x1_{0}, cav_lo_{1}, cav_hi_{0}, x1_warm_{-1.0};
  double h_warm_{0}, dx1_dh_warm_{0};  // film at which x1_warm_ was found, and its dx₁/dh
  double limit_h_{0};                  // the last solve_load's detachment limit (0: none)
  int evaluations_{0};
  FilmEvaluation last_e_{};
  // Asperity quadrature cache (prepare()).
  bool asp_cached_{false};
  FaceProfile asp_profile_{};
  double asp_sigma_{-1.0};
  int asp_n_{0};
  int n_{0};
  // Grid and fields in leading-edge coordinate s.
  std::array<double, kMaxSectionNodes> s_{}, ds_dx1_{}, ds_dh_{}, asp_g_{}, asp_w_{}, g_mid_{},
      gs_mid_{}, p_{}, dp_h_{}, dp_x1_{}, lo_{}, di_{}, up_{}, rhs_{}, cp_{}, cq_{}, den_{},
      cond_{}, inv_d_{}, dcond_{}, dhe_{}, kmid_{}, dkmid_{}, hemid_{}, dhemid_{};
  std::array<std::uint8_t, kMaxSectionNodes> active_{};
};

}  // namespace ringguard::models
