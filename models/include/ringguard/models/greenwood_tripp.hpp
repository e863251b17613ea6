// Greenwood–Tripp asperity contact of two nominally flat rough surfaces (dissertation
// §3.4.3, eqs. (11)–(14); PHYSICS.md "Greenwood–Tripp asperity contact").
//
// The asperity pressure at nominal clearance h (m) is, eq. (11),
//   p_a(h) = (16√2 π/15) (σβη)² E' √(σ/β) F_{5/2}(h/σ),
// with the composite modulus E' of eq. (12) (no factor 2) and the Gaussian-summit integrals
//   F_n(λ) = (2π)^(-1/2) ∫_λ^∞ (s − λ)^n e^(−s²/2) ds,   λ = h/σ   (eq. (13)),
// whose derivative is d/dλ F_n = −n F_{n−1} (F_0 is the standard normal upper tail Q).
//
// Two families of F_n:
//  - gt_f*_exact: relative error ≤ 2e-14 wherever F_n is a normal double (measured against
//    30-digit mpmath over λ ∈ [−100, 37]; the unit test checks ≤ 3e-13 against its own
//    quadrature on [−1, 8] and 2e-14 against mpmath values). Not constant time; meant for
//    setup, offline work and tests. Integer n: closed forms with erfc for λ < 2 and, for λ ≥ 2,
//    Laplace's continued fraction for the ratios J_k/J_{k−1}, J_k = F_k/φ (no cancellation).
//    Half-integer n: trapezoidal rule in u after t = s − λ = u², which makes the integrand
//    2u^{2n+1} e^{−(u²+λ)²/2} even and entire, so the rule converges exponentially; step and
//    window follow the integrand's peak (≈ 25–40 exponentials per call). For λ < −100 the
//    expansion F_n = L^n [1 + n(n−1)/(2L²) + 3·C(n,4)/L⁴ + 15·C(n,6)/L⁶], L = −λ, is used
//    (relative error < 1e-15 there).
//  - gt_f2, gt_f52: tabulated, constant cost, for the RT path and Newton iterations; they
//    return the value and the derivative of the same smooth (C¹) interpolant:
//      λ ∈ [0, 6]:  cubic Hermite in ln F_n on a uniform grid of step 1/16, node slopes the
//                   exact log-derivative −n F_{n−1}/F_n. Relative error ≤ 2e-9 in value
//                   (measured 1.5e-9 for F_2, 1.3e-9 for F_{5/2}) and ≤ 5e-8 in derivative
//                   against −n F_{n−1} (measured 3.5e-8, 2.7e-8).
//      λ > 6:       the asymptotic form F_n(λ) = φ(λ) Γ(n+1) λ^{−(n+1)} A_n(1/λ²), φ the
//                   standard normal density, where the correction factor A_n (A_n(0) = 1,
//                   A_n'(0) = −(n+1)(n+2)/2, the leading terms of the asymptotic series)
//                   is a cubic Hermite table in y = 1/λ² ∈ [0, 1/36] (32 intervals, node
//                   values from the exact J_n, J_{n+1}). Relative error ≤ 1e-9 in value and
//                   derivative for λ ∈ (6, 37] (measured 3e-10), exact as λ → ∞; continuous
//                   in value and slope at λ = 6 (both pieces match the exact node there).
//      λ > 37:      exactly {0, 0}: the true F_n is below 1e-300 there, and returning 0
//                   avoids slow subnormal arithmetic on the RT path.
//      λ < 0:       (clearance below zero, unphysical) the exact functions are evaluated —
//                   closed form for F_2 (cheap), quadrature for F_{5/2} (≈ 2× gt_f52_exact,
//                   not constant time).
//      NaN gives NaN; +∞ gives 0; −∞ gives +∞.
//
// All functions are pure and noexcept; none allocates. The tables are static storage built
// on first use (thread-safe function-local statics); call gt_tables_init() at setup so that
// the RT path never pays the one-off construction (≈ 0.3 ms).
#pragma once

namespace ringguard::models {

/// eq. (12): E' = [(1 − ν1²)/E1 + (1 − ν2²)/E2]⁻¹ (Pa) — no factor 2 (PHYSICS.md pins this;
/// identical materials give E/(2(1 − ν²))). Requires E > 0 and |ν| < 1 for both.
[[nodiscard]] double composite_modulus_Pa(double e1_Pa, double nu1, double e2_Pa,
                                          double nu2) noexcept;

/// Exact F_n(λ) = (2π)^(-1/2) ∫_λ^∞ (s − λ)^n e^(−s²/2) ds for n = 1, 3/2, 2, 5/2 (see the
/// file comment for the method and accuracy). Any λ; λ is the clearance over the composite
/// roughness h/σ (dimensionless).
[[nodiscard]] double gt_f1_exact(double lambda) noexcept;
[[nodiscard]] double gt_f32_exact(double lambda) noexcept;
[[nodiscard]] double gt_f2_exact(double lambda) noexcept;
[[nodiscard]] double gt_f52_exact(double lambda) noexcept;

/// A tabulated F_n and its derivative d/dλ (≈ −n F_{n−1}), both dimensionless.
struct GtValue {
  double value;      ///< F_n(λ) (dimensionless)
  double d_dlambda;  ///< dF_n/dλ (dimensionless), the exact derivative of `value`'s interpolant
};

/// Upper end of the ln F table (dimensionless λ); beyond it the asymptotic form is used.
inline constexpr double kGtTableMaxLambda = 6.0;

/// Fast F_2 and F_{5/2} (see the file comment: relative error ≤ 2e-9 for λ ∈ [0, 37], 0
/// beyond, exact evaluation for λ < 0). Constant time for λ ≥ 0; no allocation after
/// gt_tables_init().
[[nodiscard]] GtValue gt_f2(double lambda) noexcept;
[[nodiscard]] GtValue gt_f52(double lambda) noexcept;

/// Builds the static tables now (idempotent, thread-safe). Call once at setup.
void gt_tables_init() noexcept;

struct AsperityContact {
  double sigma_m;               ///< composite RMS roughness σ (m), ≥ 0 (0 = smooth: no load)
  double sigma_beta_eta;        ///< σβη (dimensionless), > 0, typically 0.03–0.06
  double sigma_over_beta;       ///< σ/β (dimensionless), > 0, typically 1e-4–1e-2
  double composite_modulus_Pa;  ///< E' of eq. (12) (Pa), > 0
};

/// Validity check of the parameters (all finite, σ ≥ 0, σβη > 0, σ/β > 0, E' > 0).
[[nodiscard]] bool is_valid(const AsperityContact& c) noexcept;

/// The constant of eq. (11), K = (16√2 π/15)(σβη)² E' √(σ/β) (Pa), so p_a = K F_{5/2}(h/σ)
/// and, eq. (14), the asperity load per unit length is K ∫ F_{5/2}(h/σ) dx. Requires
/// is_valid(c).
[[nodiscard]] double asperity_pressure_coefficient_Pa(const AsperityContact& c) noexcept;

/// eq. (11): nominal asperity pressure and its derivative with respect to the clearance.
struct AsperityPressure {
  double pressure_Pa;    ///< p_a (Pa), ≥ 0
  double d_dh_Pa_per_m;  ///< dp_a/dh (Pa/m), ≤ 0
};

/// p_a(h) and dp_a/dh at clearance h_m (m, any sign) using the fast table gt_f52 (relative
/// error ≤ 2e-9 for 0 ≤ h ≤ 37σ, 0 beyond). σ = 0 (smooth) gives {0, 0} for every h. Requires
/// is_valid(c). Constant time for h ≥ 0; performs no heap allocation after gt_tables_init().
[[nodiscard]] AsperityPressure asperity_pressure(const AsperityContact& c, double h_m) noexcept;

/// Same pressure (Pa) with the exact F_{5/2} (for tests and offline work).
[[nodiscard]] double asperity_pressure_exact_Pa(const AsperityContact& c, double h_m) noexcept;

}  // namespace ringguard::models
