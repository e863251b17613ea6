// Greenwood–Tripp asperity contact, eqs. (11)–(13). Methods and error figures: see the header.
#include "ringguard/models/greenwood_tripp.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace ringguard::models {

namespace {

constexpr double kInvSqrt2Pi = 0.3989422804014327;  // 1/√(2π)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Standard normal density φ(λ) = e^{−λ²/2}/√(2π). λ² is split exactly (fma) so that the
// rounding of λ² does not cost λ²·2^-53 relative at large λ.
double normal_pdf_exact(double lambda) noexcept {
  const double sq = lambda * lambda;
  if (!(sq < 1500.0)) return 0.0;  // e^{-750} is below the smallest subnormal; also ±∞
  const double sq_lo = std::fma(lambda, lambda, -sq);
  return kInvSqrt2Pi * std::exp(-0.5 * sq) * (1.0 - 0.5 * sq_lo);
}

// ---------------------------------------------------------------------------------------
// Integer n. With t = s − λ, F_n(λ) = φ(λ) J_n(λ), J_n(λ) = ∫_0^∞ t^n e^{−λt − t²/2} dt.
// Integration by parts gives J_{k+1} = k J_{k−1} − λ J_k, hence the ratios r_k = J_k/J_{k−1}
// obey r_k = k/(λ + r_{k+1}) (Laplace's continued fraction; J_0 = 1/(λ + r_1) is the Mills
// ratio). Evaluated backwards it has only positive terms, so J_1, J_2, J_3 come out with
// full relative accuracy where the erfc closed forms would cancel (F_2 loses ~λ⁴/2).
// Depth: 130 levels reach 1e-16 at λ = 2, 80 at λ = 3 (the truncation error falls fast
// with λ). Below λ = 2 the closed forms lose at most a factor ~8 to cancellation.

constexpr double kContinuedFractionMinLambda = 2.0;

struct IntegerJ {
  double j1;  ///< J_1(λ)
  double j2;  ///< J_2(λ)
  double j3;  ///< J_3(λ)
};

IntegerJ integer_j_continued_fraction(double lambda) noexcept {
  const int depth = lambda >= 8.0 ? 30 : (lambda >= 5.0 ? 45 : (lambda >= 3.0 ? 80 : 130));
  double r = 0.0;
  for (int k = depth; k >= 3; --k) r = k / (lambda + r);
  const double r3 = r;
  const double r2 = 2.0 / (lambda + r3);
  const double r1 = 1.0 / (lambda + r2);
  const double j0 = 1.0 / (lambda + r1);
  const double j1 = j0 * r1;
  const double j2 = j1 * r2;
  return {j1, j2, j2 * r3};
}

// ---------------------------------------------------------------------------------------
// Half-integer n. With t = u², F_n(λ) = (2/√(2π)) ∫_0^∞ u^m e^{−(u²+λ)²/2} du, m = 2n + 1
// even: the integrand is an even entire function of u decaying like e^{−u⁴/2}, and the
// trapezoidal rule on the whole line (= twice the half line, the u = 0 node being 0)
// converges exponentially in 1/step. The step is a fixed fraction of the width of the
// integrand's peak, so the cost does not grow with |λ|.
//
// The log-integrand ℓ(v) = (m/2) ln v − (v + λ)²/2, v = u², is concave in v: the terms are
// unimodal in the node index, and the sum runs outwards from the peak until the terms fall
// below kTermCutoff of the sum.
//
// kStepOverWidth = 0.5 puts the discretisation error below rounding over λ ∈ [−100, 40]:
// halving the step changes no result by more than 9e-15 (the rounding of the sums), while
// 0.7 already costs 1e-10 (both checked against mpmath while writing this).

constexpr double kStepOverWidth = 0.5;
constexpr double kTermCutoff = 1e-19;
constexpr int kMaxTermsPerSide = 4000;  // never reached (≈ 20 per side); bounds the loops
constexpr double kNegativeSeriesLambda = -100.0;

double int_pow(double x, int p) noexcept {
  double r = 1.0;
  for (int i = 0; i < p; ++i) r *= x;
  return r;
}

// Σ_k (kh)^m e^{E(kh)} · 2h for k ≥ 1, with E(u) = −(u²+λ)²/2 (λ < 0) or, scaled by
// e^{λ²/2} (λ ≥ 0), E(u) = −u²(λ + u²/2). For λ ≥ 0 this is J_n(λ); for λ < 0 it is
// √(2π) F_n(λ).
double half_integer_sum(int m, double lambda) noexcept {
  const double two_m = 2.0 * m;
  // Peak of ℓ(v): 2v(v + λ) = m, the root taken without cancellation.
  const double root = std::sqrt(lambda * lambda + two_m);
  const double v_peak = lambda >= 0.0 ? m / (lambda + root) : 0.5 * (root - lambda);
  // −ℓ''(u) at the peak = 2m/v + 4v (using the peak condition).
  const double width_u = 1.0 / std::sqrt(two_m / v_peak + 4.0 * v_peak);
  const double step = kStepOverWidth * width_u;
  const int half_power = m / 2;
  const bool scaled = lambda >= 0.0;
  auto term = [&](int k) noexcept {
    const double u = k * step;
    const double v = u * u;
    const double e = scaled ? -v * (lambda + 0.5 * v) : -0.5 * (v + lambda) * (v + lambda);
    return int_pow(v, half_power) * std::exp(e);
  };
  const double k_peak = std::sqrt(v_peak) / step;
  const int k0 = k_peak < 1.0 ? 1 : static_cast<int>(std::lround(k_peak));
  double sum = 0.0;
  for (int i = 0; i < kMaxTermsPerSide; ++i) {
    const double t = term(k0 + i);
    sum += t;
    if (t <= kTermCutoff * sum) break;
  }
  for (int k = k0 - 1, i = 0; k >= 1 && i < kMaxTermsPerSide; --k, ++i) {
    const double t = term(k);
    sum += t;
    if (t <= kTermCutoff * sum) break;
  }
  return 2.0 * step * sum;
}

// F_n for λ ≪ 0: E[(L + X)^n], X standard normal, L = −λ, expanded in 1/L² (the Gaussian
// tail beyond X < −L is e^{−L²/2}, nothing at L ≥ 100). Next term 105 C(n,8)/L⁸ < 1e-17.
double negative_series(double n, double lambda) noexcept {
  const double l = -lambda;
  const double x = 1.0 / (l * l);
  const double c2 = n * (n - 1.0) / 2.0;                // C(n,2)
  const double c4 = c2 * (n - 2.0) * (n - 3.0) / 12.0;  // C(n,4)
  const double c6 = c4 * (n - 4.0) * (n - 5.0) / 30.0;  // C(n,6)
  return std::pow(l, n) * (1.0 + x * (c2 + x * (3.0 * c4 + x * 15.0 * c6)));
}

double half_integer_f(int m, double lambda) noexcept {
  if (std::isnan(lambda)) return kNaN;
  if (lambda < kNegativeSeriesLambda) return negative_series(0.5 * (m - 1), lambda);
  if (lambda > 40.0) return 0.0;  // F_n < e^{−800}: not representable (also +∞)
  const double s = half_integer_sum(m, lambda);
  return lambda >= 0.0 ? normal_pdf_exact(lambda) * s : kInvSqrt2Pi * s;
}

// J_n = F_n/φ for 0 ≤ λ ≤ 40 (used to build the large-λ table without underflow).
double half_integer_j(int m, double lambda) noexcept { return half_integer_sum(m, lambda); }

// ---------------------------------------------------------------------------------------
// Tables. Body: cubic Hermite in ln F_n on [0, kGtTableMaxLambda], node slopes the exact
// log-derivative. Tail: F_n = φ(λ) Γ(n+1) λ^{−(n+1)} A_n(y), y = 1/λ², cubic Hermite in A_n
// on [0, 1/λ_max²] with A_n(0) = 1, A_n'(0) = −(n+1)(n+2)/2 and, at y > 0, A_n and dA_n/dy
// from the exact J_n, J_{n+1} (dJ_n/dλ = −J_{n+1}).

constexpr int kBodyPerUnit = 16;
constexpr int kBodyIntervals = 6 * kBodyPerUnit;
static_assert(kBodyIntervals == static_cast<int>(kGtTableMaxLambda) * kBodyPerUnit);
constexpr double kBodyStep = 1.0 / kBodyPerUnit;
constexpr int kTailIntervals = 32;
constexpr double kTailMaxY = 1.0 / (kGtTableMaxLambda * kGtTableMaxLambda);
constexpr double kTailStepY = kTailMaxY / kTailIntervals;
// Above this λ the true F_{5/2}, F_2 are below 1e-300: return 0 rather than compute in
// subnormal arithmetic (slow on x86).
constexpr double kZeroLambda = 37.0;

using Cubic = std::array<double, 4>;  // c0 + c1 t + c2 t² + c3 t³, t ∈ [0, 1]

struct Table {
  double n;          ///< order n
  double gamma_np1;  ///< Γ(n + 1)
  std::array<Cubic, kBodyIntervals> body;
  std::array<Cubic, kTailIntervals> tail;
};

// Hermite cubic through (0, f0, slope d0·Δ) and (1, f1, d1·Δ), slopes already times Δ.
Cubic hermite(double f0, double d0, double f1, double d1) noexcept {
  return {f0, d0, 3.0 * (f1 - f0) - 2.0 * d0 - d1, 2.0 * (f0 - f1) + d0 + d1};
}

struct Sources {
  double n;
  double (*f_n)(double) noexcept;    // exact F_n
  double (*f_nm1)(double) noexcept;  // exact F_{n−1}
  double (*j_n)(double) noexcept;    // exact J_n = F_n/φ, λ ≥ λ_max
  double (*j_np1)(double) noexcept;  // exact J_{n+1}
};

Table build_table(const Sources& src) noexcept {
  Table t{};
  t.n = src.n;
  t.gamma_np1 = std::tgamma(src.n + 1.0);
  double f0 = std::log(src.f_n(0.0));
  double d0 = -src.n * src.f_nm1(0.0) / src.f_n(0.0);
  for (int i = 0; i < kBodyIntervals; ++i) {
    const double lambda1 = (i + 1) * kBodyStep;
    const double fn = src.f_n(lambda1);
    const double f1 = std::log(fn);
    const double d1 = -src.n * src.f_nm1(lambda1) / fn;
    t.body[i] = hermite(f0, d0 * kBodyStep, f1, d1 * kBodyStep);
    f0 = f1;
    d0 = d1;
  }
  const double np1 = src.n + 1.0;
  double a0 = 1.0;
  double da0 = -0.5 * np1 * (src.n + 2.0);
  for (int j = 0; j < kTailIntervals; ++j) {
    const double y1 = (j + 1) * kTailStepY;
    const double lambda = 1.0 / std::sqrt(y1);
    const double lam_np1 = std::pow(lambda, np1);
    const double jn = src.j_n(lambda);
    const double a1 = jn * lam_np1 / t.gamma_np1;
    // dA/dλ = [(n+1) λ^n J_n − λ^{n+1} J_{n+1}]/Γ(n+1); dλ/dy = −λ³/2.
    const double da_dlambda = (np1 * jn / lambda - src.j_np1(lambda)) * lam_np1 / t.gamma_np1;
    const double da1 = da_dlambda * (-0.5 * lambda * lambda * lambda);
    t.tail[j] = hermite(a0, da0 * kTailStepY, a1, da1 * kTailStepY);
    a0 = a1;
    da0 = da1;
  }
  return t;
}

double f2_j(double lambda) noexcept { return integer_j_continued_fraction(lambda).j2; }
double f2_j3(double lambda) noexcept { return integer_j_continued_fraction(lambda).j3; }
double f52_j(double lambda) noexcept { return half_integer_j(6, lambda); }
double f52_j72(double lambda) noexcept { return half_integer_j(8, lambda); }

const Table& table_f2() noexcept {
  static const Table t = build_table({2.0, gt_f2_exact, gt_f1_exact, f2_j, f2_j3});
  return t;
}

const Table& table_f52() noexcept {
  static const Table t = build_table({2.5, gt_f52_exact, gt_f32_exact, f52_j, f52_j72});
  return t;
}

// λ^{−(n+1)} for n = 2 or 5/2 without pow().
double inverse_power_np1(double lambda, double n) noexcept {
  const double inv = 1.0 / lambda;
  const double inv3 = inv * inv * inv;
  return n == 2.0 ? inv3 : inv3 / std::sqrt(lambda);
}

// Tabulated F_n for λ ≥ 0.
GtValue evaluate(const Table& t, double lambda) noexcept {
  if (lambda <= kGtTableMaxLambda) {
    const double x = lambda * kBodyPerUnit;
    const int i = x >= kBodyIntervals - 1 ? kBodyIntervals - 1 : static_cast<int>(x);
    const double s = x - i;
    const Cubic& c = t.body[i];
    const double ln_f = c[0] + s * (c[1] + s * (c[2] + s * c[3]));
    const double dln_ds = c[1] + s * (2.0 * c[2] + s * 3.0 * c[3]);
    const double f = std::exp(ln_f);
    return {f, f * dln_ds * kBodyPerUnit};
  }
  if (!(lambda <= kZeroLambda)) return {0.0, 0.0};  // also +∞
  const double y = 1.0 / (lambda * lambda);
  const double x = y / kTailStepY;
  const int j = x >= kTailIntervals - 1 ? kTailIntervals - 1 : static_cast<int>(x);
  const double s = x - j;
  const Cubic& c = t.tail[j];
  const double a = c[0] + s * (c[1] + s * (c[2] + s * c[3]));
  const double da_dy = (c[1] + s * (2.0 * c[2] + s * 3.0 * c[3])) / kTailStepY;
  const double lead =
      kInvSqrt2Pi * std::exp(-0.5 * lambda * lambda) * t.gamma_np1 * inverse_power_np1(lambda, t.n);
  const double value = lead * a;
  // d/dλ [φ λ^{−(n+1)}] = φ λ^{−(n+1)} (−λ − (n+1)/λ); dy/dλ = −2/λ³ = −2 y/λ.
  const double d = lead * (a * (-lambda - (t.n + 1.0) / lambda) - da_dy * 2.0 * y / lambda);
  return {value, d};
}

}  // namespace

double composite_modulus_Pa(double e1_Pa, double nu1, double e2_Pa, double nu2) noexcept {
  return 1.0 / ((1.0 - nu1 * nu1) / e1_Pa + (1.0 - nu2 * nu2) / e2_Pa);
}

double gt_f1_exact(double lambda) noexcept {
  if (std::isnan(lambda)) return kNaN;
  if (std::isinf(lambda)) return lambda > 0.0 ? 0.0 : -lambda;
  if (lambda >= kContinuedFractionMinLambda) {
    return normal_pdf_exact(lambda) * integer_j_continued_fraction(lambda).j1;
  }
  // F_1 = φ(λ) − λ Q(λ): below λ = 2 the cancellation costs at most a factor ~4.
  return normal_pdf_exact(lambda) - 0.5 * lambda * std::erfc(lambda * std::numbers::sqrt2 * 0.5);
}

double gt_f2_exact(double lambda) noexcept {
  if (std::isnan(lambda)) return kNaN;
  if (std::isinf(lambda)) return lambda > 0.0 ? 0.0 : lambda * lambda;
  if (lambda >= kContinuedFractionMinLambda) {
    return normal_pdf_exact(lambda) * integer_j_continued_fraction(lambda).j2;
  }
  // PHYSICS.md: F_2 = ½(1 + λ²) erfc(λ/√2) − λ e^{−λ²/2}/√(2π) (cancels at most ~8× here).
  return 0.5 * (1.0 + lambda * lambda) * std::erfc(lambda * std::numbers::sqrt2 * 0.5) -
         lambda * normal_pdf_exact(lambda);
}

double gt_f32_exact(double lambda) noexcept { return half_integer_f(4, lambda); }

double gt_f52_exact(double lambda) noexcept { return half_integer_f(6, lambda); }

GtValue gt_f2(double lambda) noexcept {
  if (lambda < 0.0) return {gt_f2_exact(lambda), -2.0 * gt_f1_exact(lambda)};
  if (std::isnan(lambda)) return {kNaN, kNaN};
  return evaluate(table_f2(), lambda);
}

GtValue gt_f52(double lambda) noexcept {
  if (lambda < 0.0) return {gt_f52_exact(lambda), -2.5 * gt_f32_exact(lambda)};
  if (std::isnan(lambda)) return {kNaN, kNaN};
  return evaluate(table_f52(), lambda);
}

void gt_tables_init() noexcept {
  (void)table_f2();
  (void)table_f52();
}

bool is_valid(const AsperityContact& c) noexcept {
  return std::isfinite(c.sigma_m) && std::isfinite(c.sigma_beta_eta) &&
         std::isfinite(c.sigma_over_beta) && std::isfinite(c.composite_modulus_Pa) &&
         c.sigma_m >= 0.0 && c.sigma_beta_eta > 0.0 && c.sigma_over_beta > 0.0 &&
         c.composite_modulus_Pa > 0.0;
}

double asperity_pressure_coefficient_Pa(const AsperityContact& c) noexcept {
  // eq. (11): 16√2 π/15.
  constexpr double kGt = 16.0 * std::numbers::sqrt2 * std::numbers::pi / 15.0;
  return kGt * c.sigma_beta_eta * c.sigma_beta_eta * c.composite_modulus_Pa *
         std::sqrt(c.sigma_over_beta);
}

AsperityPressure asperity_pressure(const AsperityContact& c, double h_m) noexcept {
  if (c.sigma_m == 0.0) return {0.0, 0.0};  // smooth surfaces carry no asperity load
  const double k = asperity_pressure_coefficient_Pa(c);
  const GtValue f = gt_f52(h_m / c.sigma_m);
  return {k * f.value, k * f.d_dlambda / c.sigma_m};
}

double asperity_pressure_exact_Pa(const AsperityContact& c, double h_m) noexcept {
  if (c.sigma_m == 0.0) return 0.0;
  return asperity_pressure_coefficient_Pa(c) * gt_f52_exact(h_m / c.sigma_m);
}

}  // namespace ringguard::models
