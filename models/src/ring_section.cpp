#include "ringguard/models/ring_section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ringguard::models {

const char* to_string(Regime r) noexcept {
  switch (r) {
    case Regime::kFullyFloodedHydrodynamic:
      return "fully_flooded_hydrodynamic";
    case Regime::kPartiallyFloodedHydrodynamic:
      return "partially_flooded_hydrodynamic";
    case Regime::kFullyFloodedMixed:
      return "fully_flooded_mixed";
    case Regime::kPartiallyFloodedMixed:
      return "partially_flooded_mixed";
    case Regime::kFullBoundary:
      return "full_boundary";
  }
  return "unknown";
}

const char* to_string(SectionStatus s) noexcept {
  switch (s) {
    case SectionStatus::kConverged:
      return "converged";
    case SectionStatus::kMaxIterations:
      return "max_iterations";
    case SectionStatus::kOutOfTableRange:
      return "out_of_table_range";
    case SectionStatus::kInvalidInput:
      return "invalid_input";
    case SectionStatus::kNoEquilibrium:
      return "no_equilibrium";
    case SectionStatus::kDetachmentLimit:
      return "detachment_limit";
  }
  return "unknown";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool finite_nonneg(double v) noexcept { return std::isfinite(v) && v >= 0.0; }

}  // namespace

namespace {
// Resets the scalar outputs; the arrays are written up to `n` by finish().
void reset(SectionResult& out) noexcept {
  out.status = SectionStatus::kInvalidInput;
  out.regime = Regime::kFullyFloodedHydrodynamic;
  out.iterations = 0;
  out.starved = false;
  out.h_b_m = std::numeric_limits<double>::quiet_NaN();
  out.detachment_capacity_N_per_m = std::numeric_limits<double>::quiet_NaN();
  out.n = 0;
}
}  // namespace

bool RingSectionSolver::prepare(const SectionInputs& in) noexcept {
  in_ = &in;
  active_valid_ = false;
  last_valid_ = false;
  evaluations_ = 0;
  if (!in.warm_start) {
    x1_warm_ = -1.0;
    limit_h_ = 0.0;
  }
  want_x1_ = true;
  const bool ok =
      in.profile.valid() && std::isfinite(in.ring_velocity_m_per_s) &&
      std::isfinite(in.viscosity_Pa_s) && in.viscosity_Pa_s > 0.0 &&
      finite_nonneg(in.contact.sigma_m) && (in.contact.sigma_m == 0.0 || is_valid(in.contact)) &&
      finite_nonneg(in.boundary_friction_coefficient) && in.boundary_friction_coefficient <= 1.0 &&
      finite_nonneg(in.pressure_top_Pa) && finite_nonneg(in.pressure_bottom_Pa) &&
      !std::isnan(in.supplied_film_m) && in.nodes >= 5 && in.nodes <= kMaxSectionNodes &&
      std::isfinite(in.tolerance) && in.tolerance > 0.0 && in.tolerance < 0.1 &&
      in.max_iterations >= 1 && std::isfinite(in.regime_share) && in.regime_share >= 0.0 &&
      in.regime_share < 0.5 &&
      (in.squeeze == SqueezeMode::kExplicit
           ? std::isfinite(in.squeeze_rate_m_per_s)
           : (std::isfinite(in.previous_h_min_m) && in.previous_h_min_m > 0.0 &&
              std::isfinite(in.time_step_s) && in.time_step_s > 0.0));
  if (!ok) return false;
  b_ = in.profile.width_m();
  // Ring moving down (v > 0): the bore moves up relative to the ring, oil enters at the
  // bottom edge, which leads. Upstroke or at rest: the top edge leads.
  downstroke_ = in.ring_velocity_m_per_s > 0.0;
  u_ = std::abs(in.ring_velocity_m_per_s);
  p_lead_ = downstroke_ ? in.pressure_bottom_Pa : in.pressure_top_Pa;
  p_trail_ = downstroke_ ? in.pressure_top_Pa : in.pressure_bottom_Pa;
  mu_ = in.viscosity_Pa_s;
  inv_mu_ = 1.0 / mu_;
  sigma_ = in.contact.sigma_m;
  n_ = in.nodes;
  {
    const double x_min = in.profile.min_position_m();
    s_min_ = downstroke_ ? b_ - x_min : x_min;
    // The barrel drop as a quadratic in the leading-edge coordinate s (x = s or b − s).
    double a2 = 0.0, a1 = 0.0, a0 = 0.0;
    in.profile.barrel_coefficients(a2, a1, a0);
    if (downstroke_) {
      q2_ = a2;
      q1_ = -(2.0 * a2 * b_ + a1);
      q0_ = (a2 * b_ + a1) * b_ + a0;
    } else {
      q2_ = a2;
      q1_ = a1;
      q0_ = a0;
    }
    // Asperity quadrature nodes in face coordinate (see asperity()); rebuilt only when the
    // face, σ or N changed since the last call (a cycle solve calls this per node and step).
    const bool same_grid =
        asp_cached_ && asp_profile_ == in.profile && asp_sigma_ == sigma_ && asp_n_ == n_;
    asp_cached_ = true;
    asp_profile_ = in.profile;
    asp_sigma_ = sigma_;
    asp_n_ = n_;
    // Contact happens where g(x) is within a few σ of its minimum: for a crown that is a
    // width b·sqrt(σ/δ), for a wedge (tilted face) 2σ/|g'| — cluster to the narrower one.
    const double delta = same_grid ? 0.0 : in.profile.crown_height_m();
    double ell = (delta > 0.0 && sigma_ > 0.0) ? b_ * std::sqrt(sigma_ / delta) : kInf;
    if (!same_grid && sigma_ > 0.0) {
      const double xa = std::clamp(x_min + 0.01 * b_, 0.0, b_);
      const double xb = std::clamp(x_min - 0.01 * b_, 0.0, b_);
      const double slope = std::max(std::abs(in.profile.slope(xa)), std::abs(in.profile.slope(xb)));
      if (slope > 0.0) ell = std::min(ell, 2.0 * sigma_ / slope);
    }
    const bool simpson = (n_ % 2) == 1;
    const double inv = 1.0 / (n_ - 1);
    const double ea = ell < 4.0 * b_ ? std::asinh((0.0 - x_min) / ell) : 0.0;
    const double eb = ell < 4.0 * b_ ? std::asinh((b_ - x_min) / ell) : 1.0;
    for (int j = 0; j < n_ && !same_grid; ++j) {
      double w = (simpson ? ((j == 0 || j == n_ - 1) ? 1.0 : ((j % 2) == 1 ? 4.0 : 2.0)) / 3.0
                          : ((j == 0 || j == n_ - 1) ? 0.5 : 1.0)) *
                 inv;
      double x = 0.0;
      if (ell < 4.0 * b_) {
        const double eta = ea + (eb - ea) * j * inv;
        x = x_min + ell * std::sinh(eta);
        w *= (eb - ea) * ell * std::cosh(eta);
      } else {
        x = b_ * j * inv;
        w *= b_;
      }
      asp_g_[j] = in.profile.drop_m(std::clamp(x, 0.0, b_));
      asp_w_[j] = w;
    }
    asp_coef_ = sigma_ > 0.0 ? asperity_pressure_coefficient_Pa(in.contact) : 0.0;
  }
  const bool starving = in.supplied_film_m > 0.0 && std::isfinite(in.supplied_film_m) && u_ > 0.0;
  supply_flux_ = starving ? u_ * in.supplied_film_m : kInf;
  return true;
}

// Nodes over the attached film [x1, b] (the moving grid of §3.5.1), clustered around the
// minimum clearance so that a narrow contact (large crown δ/h) is resolved:
//   s_i = s_min + ℓ sinh(η_a + (η_b − η_a) i/(N − 1)),  η_e = asinh((e − s_min)/ℓ),
// with ℓ = (b/2)·sqrt(h/δ), the distance over which a barrel face doubles the film. Node
// spacing grows like sqrt(ℓ² + (s − s_min)²); for δ → 0 the grid becomes uniform. The node
// positions depend on h and x1; their derivatives feed the tangent solves.
void RingSectionSolver::build_grid(double h, double x1) noexcept {
  const double inv = 1.0 / (n_ - 1);
  const double delta = in_->profile.crown_height_m();
  const double ell = delta > 0.0 ? 0.5 * b_ * std::sqrt(h / delta) : kInf;
  if (!std::isfinite(ell)) {
    const double len = b_ - x1;
    for (int i = 0; i < n_; ++i) {
      const double xi = i * inv;
      s_[i] = x1 + len * xi;
      ds_dx1_[i] = 1.0 - xi;
      ds_dh_[i] = 0.0;
    }
  } else {
    const double ta = (x1 - s_min_) / ell;
    const double tb = (b_ - s_min_) / ell;
    const double eta_a = std::asinh(ta);
    const double eta_b = std::asinh(tb);
    const double ra = std::sqrt(1.0 + ta * ta);
    const double rb = std::sqrt(1.0 + tb * tb);
    const double deta_a_dx1 = 1.0 / (ell * ra);
    const double deta_a_dell = -ta / (ell * ra);
    const double deta_b_dell = -tb / (ell * rb);
    const double dell_dh = 0.5 * ell / h;
    // e^{η_i} by recurrence: two exponentials per grid instead of two per node.
    double ep = std::exp(eta_a);
    double em = 1.0 / ep;
    const double step_p = std::exp((eta_b - eta_a) * inv);
    const double step_m = 1.0 / step_p;
    for (int i = 0; i < n_; ++i, ep *= step_p, em *= step_m) {
      const double xi = i * inv;
      const double sh = 0.5 * (ep - em);
      const double ch = 0.5 * (ep + em);
      s_[i] = s_min_ + ell * sh;
      ds_dx1_[i] = ell * ch * (1.0 - xi) * deta_a_dx1;
      ds_dh_[i] = (sh + ell * ch * ((1.0 - xi) * deta_a_dell + xi * deta_b_dell)) * dell_dh;
    }
    s_[0] = x1;
    ds_dh_[0] = 0.0;
    ds_dx1_[0] = 1.0;
  }
  s_[n_ - 1] = b_;
  ds_dx1_[n_ - 1] = 0.0;
  ds_dh_[n_ - 1] = 0.0;
  const FaceProfile& prof = in_->profile;
  const int faces = n_ - 1;
  if (prof.kind() ==
      ProfileKind::kBarrel) {  // g(s) = q2 s² + q1 s + q0 in the leading-edge coordinate
    for (int j = 0; j < faces; ++j) {
      const double sm = 0.5 * (s_[j] + s_[j + 1]);
      g_mid_[j] = std::max((q2_ * sm + q1_) * sm + q0_, 0.0);
      gs_mid_[j] = 2.0 * q2_ * sm + q1_;
    }
  } else {
    for (int j = 0; j < faces; ++j) {
      const double sm = 0.5 * (s_[j] + s_[j + 1]);
      const double x = downstroke_ ? b_ - sm : sm;
      g_mid_[j] = prof.drop_m(x);
      gs_mid_[j] = downstroke_ ? -prof.slope(x) : prof.slope(x);
    }
  }
  // Flow coefficients of eq. (5) at the face midpoints' film h: conductance k = φx h³/μ
  // (eq. 6) and the Couette film h_e = h − σ φs = h − σ²/h (eq. 7), with their derivatives
  // in h; φx = 0 for h ≤ σ. Written without branches so that the loop vectorises (two
  // divisions per face); σ = 0 gives the smooth-film k = h³/μ, h_e = h.
  const double s2 = sigma_ * sigma_;
  for (int j = 0; j < faces; ++j) {
    const double hl = h + g_mid_[j];
    const double h2 = hl * hl;
    const double inv_h = 1.0 / hl;
    const double r2 = s2 * inv_h * inv_h;
    const double a = 1.0 - r2;
    const double flowing = hl > sigma_ ? 1.0 : 0.0;
    const double phi = flowing * a * a;
    const double dphi = flowing * 4.0 * a * r2 * inv_h;
    kmid_[j] = phi * h2 * hl * inv_mu_;
    dkmid_[j] = (dphi * hl + 3.0 * phi) * h2 * inv_mu_;
    hemid_[j] = hl - s2 * inv_h;
    dhemid_[j] = 1.0 + r2;
    inv_d_[j] = 1.0 / (s_[j + 1] - s_[j]);
    cond_[j] = kmid_[j] * inv_d_[j];
  }
}

// Tridiagonal solves by twisted ("burn at both ends") factorisation: Gaussian elimination
// runs down from the first row and up from the last at the same time and meets in the middle
// row m, then the back substitution runs outwards both ways. The pivots are those of
// elimination without pivoting (stable here: the rows are weakly diagonally dominant M-matrix
// rows or identity rows), but the two halves form independent dependency chains, so they
// overlap in the processor — half the latency of the one-way Thomas algorithm, which
// dominated the film evaluation. Top half i < m: cp[i] = up[i]/d[i]; bottom half i > m:
// cq[i] = lo[i]/d'[i]; inv_den holds the reciprocal pivots of both halves and of row m.
namespace {
struct Tridiagonal {
  const double* lo;
  const double* di;
  const double* up;
  double* cp;
  double* cq;
  double* inv_den;
  int n;
  int m;  // the meeting row, n/2; rows 0 … m−1 on top, m+1 … n−1 below (n ≥ 3)

  // Factorises and, when x is given, runs the forward eliminations of that right-hand side.
  void factor(double* x = nullptr) const noexcept {
    inv_den[0] = 1.0 / di[0];
    cp[0] = up[0] * inv_den[0];
    inv_den[n - 1] = 1.0 / di[n - 1];
    cq[n - 1] = lo[n - 1] * inv_den[n - 1];
    if (x != nullptr) {
      x[0] *= inv_den[0];
      x[n - 1] *= inv_den[n - 1];
    }
    const int below = n - 1 - m;  // rows below m; m − below ∈ {0, 1}
    for (int k = 1; k < below; ++k) {
      const int i = k;
      const int j = n - 1 - k;
      inv_den[i] = 1.0 / (di[i] - lo[i] * cp[i - 1]);
      cp[i] = up[i] * inv_den[i];
      inv_den[j] = 1.0 / (di[j] - up[j] * cq[j + 1]);
      cq[j] = lo[j] * inv_den[j];
      if (x != nullptr) {
        x[i] = (x[i] - lo[i] * x[i - 1]) * inv_den[i];
        x[j] = (x[j] - up[j] * x[j + 1]) * inv_den[j];
      }
    }
    if (m > below) {  // one top row left
      const int i = m - 1;
      inv_den[i] = 1.0 / (di[i] - lo[i] * cp[i - 1]);
      cp[i] = up[i] * inv_den[i];
      if (x != nullptr) x[i] = (x[i] - lo[i] * x[i - 1]) * inv_den[i];
    }
    inv_den[m] = 1.0 / (di[m] - lo[m] * cp[m - 1] - up[m] * cq[m + 1]);
  }
  // Solves for right-hand sides given as K pointers (solution out in place). The K systems'
  // dependency chains (2K, with the two halves) are interleaved, so they overlap.
  template <int K>
  void solve(const std::array<double*, K>& xs) const noexcept {
    const int below = n - 1 - m;  // rows below m; m − below ∈ {0, 1}
    for (double* x : xs) {
      x[0] *= inv_den[0];
      x[n - 1] *= inv_den[n - 1];
    }
    for (int k = 1; k < below; ++k) {
      const int i = k;
      const int j = n - 1 - k;
      for (double* x : xs) {
        x[i] = (x[i] - lo[i] * x[i - 1]) * inv_den[i];
        x[j] = (x[j] - up[j] * x[j + 1]) * inv_den[j];
      }
    }
    if (m > below) {
      for (double* x : xs) x[m - 1] = (x[m - 1] - lo[m - 1] * x[m - 2]) * inv_den[m - 1];
    }
    backward<K>(xs);
  }
  // Middle row and outward back substitution of forward-eliminated right-hand sides.
  template <int K>
  void backward(const std::array<double*, K>& xs) const noexcept {
    const int below = n - 1 - m;
    for (double* x : xs) x[m] = (x[m] - lo[m] * x[m - 1] - up[m] * x[m + 1]) * inv_den[m];
    for (int k = 1; k <= below; ++k) {
      for (double* x : xs) {
        x[m - k] -= cp[m - k] * x[m - k + 1];
        x[m + k] -= cq[m + k] * x[m + k - 1];
      }
    }
    if (m > below) {
      for (double* x : xs) x[0] -= cp[0] * x[1];
    }
  }
};
}  // namespace

void RingSectionSolver::solve_pressure(double /*h*/, bool tangents) noexcept {
  const int n = n_;
  const double six_u = 6.0 * u_;
  const double six_hdot = 6.0 * hdot_;
  // Rows of the finite-volume form of eq. (5) over control volume i:
  //   k_{i+½}(p_{i+1} − p_i)/Δ_{i+½} − k_{i−½}(p_i − p_{i−1})/Δ_{i−½}
  //     = 6U (h_e,i+½ − h_e,i−½) + 12 ḣ (s_{i+½} − s_{i−½}),   s_{i+½} − s_{i−½} = (s_{i+1} −
  //     s_{i−1})/2.
  auto rhs_row = [&](int i) noexcept {
    return six_u * (hemid_[i] - hemid_[i - 1]) + six_hdot * (s_[i + 1] - s_[i - 1]);
  };
  auto assemble = [&]() noexcept {
    lo_[0] = 0.0;
    di_[0] = 1.0;
    up_[0] = 0.0;
    rhs_[0] = p_lead_;
    lo_[n - 1] = 0.0;
    di_[n - 1] = 1.0;
    up_[n - 1] = 0.0;
    rhs_[n - 1] = p_trail_;
    for (int i = 1; i + 1 < n; ++i) {
      if (active_[i] != 0) {
        lo_[i] = 0.0;
        di_[i] = 1.0;
        up_[i] = 0.0;
        rhs_[i] = 0.0;
        continue;
      }
      lo_[i] = cond_[i - 1];
      up_[i] = cond_[i];
      di_[i] = -(cond_[i - 1] + cond_[i]);
      rhs_[i] = rhs_row(i);
    }
  };
  Tridiagonal tri{lo_.data(), di_.data(),  up_.data(), cp_.data(),
                  cq_.data(), den_.data(), n,          n / 2};
  // The Reynolds active set starts from the previous evaluation's cavitated interval,
  // mapped by position onto this grid (the LCP solution is unique, so only the number of
  // sweeps depends on the start).
  if (in_->boundary != PressureBoundary::kReynolds || !active_valid_ || !(cav_hi_ >= cav_lo_)) {
    std::fill(active_.begin(), active_.begin() + n, std::uint8_t{0});
  } else {
    for (int i = 0; i < n; ++i) {
      active_[i] = (s_[i] >= cav_lo_ && s_[i] <= cav_hi_) ? 1 : 0;
    }
  }
  active_[0] = 0;
  active_[n - 1] = 0;
  assemble();
  std::copy(rhs_.begin(), rhs_.begin() + n, p_.begin());
  tri.factor(p_.data());
  tri.backward<1>({p_.data()});

  active_valid_ = true;
  if (in_->boundary == PressureBoundary::kReynolds) {
    // Primal–dual active set for the LCP  p ≥ 0, λ = −(L p − r) ≥ 0, p·λ = 0 (eq. 10 as
    // a complementarity condition). L is an M-matrix, so it terminates in a few sweeps.
    for (int sweep = 0; sweep < n; ++sweep) {
      bool changed = false;
      for (int i = 1; i + 1 < n; ++i) {
        if (active_[i] == 0) {
          if (p_[i] < 0.0) {
            active_[i] = 1;
            changed = true;
          }
        } else {
          const double res =
              cond_[i - 1] * (p_[i - 1] - p_[i]) + cond_[i] * (p_[i + 1] - p_[i]) - rhs_row(i);
          if (res > 0.0) {  // multiplier −res negative: the node wants positive pressure
            active_[i] = 0;
            changed = true;
          }
        }
      }
      if (!changed) break;
      assemble();
      std::copy(rhs_.begin(), rhs_.begin() + n, p_.begin());
      tri.factor(p_.data());
      tri.backward<1>({p_.data()});
    }
    // Remember the cavitated interval (as positions) for the next evaluation's start.
    cav_lo_ = kInf;
    cav_hi_ = -kInf;
    for (int i = 1; i + 1 < n; ++i) {
      if (active_[i] != 0) {
        cav_lo_ = std::min(cav_lo_, s_[i]);
        cav_hi_ = std::max(cav_hi_, s_[i]);
      }
    }
  }
  if (!tangents) return;

  // Sensitivities dp/dθ for θ = h_min and θ = x1 (active set frozen):
  //   L dp = −(∂L/∂θ p − ∂r/∂θ).
  // Face j: conductance c_j = k_j/Δ_j with k_j = k(h + g(s_{j+½})); nodes move by ds/dθ.
  auto tangent_rhs = [&](bool wrt_h, double* dp) noexcept {
    const double dh = wrt_h ? 1.0 : 0.0;
    const double six_dhdot = wrt_h ? 6.0 * dhdot_dh_ : 0.0;
    const double* ds = wrt_h ? ds_dh_.data() : ds_dx1_.data();
    for (int j = 0; j + 1 < n; ++j) {
      const double dsm = 0.5 * (ds[j] + ds[j + 1]);
      const double dhm = dh + gs_mid_[j] * dsm;
      const double dd = ds[j + 1] - ds[j];
      dcond_[j] = (dkmid_[j] * dhm - cond_[j] * dd) * inv_d_[j];
      dhe_[j] = dhemid_[j] * dhm;
    }
    dp[0] = 0.0;
    dp[n - 1] = 0.0;
    for (int i = 1; i + 1 < n; ++i) {
      if (active_[i] != 0) {
        dp[i] = 0.0;
        continue;
      }
      const double dr = six_u * (dhe_[i] - dhe_[i - 1]) + six_dhdot * (s_[i + 1] - s_[i - 1]) +
                        six_hdot * (ds[i + 1] - ds[i - 1]);
      dp[i] = -(dcond_[i - 1] * (p_[i - 1] - p_[i]) + dcond_[i] * (p_[i + 1] - p_[i]) - dr);
    }
  };
  tangent_rhs(true, dp_h_.data());
  if (want_x1_) {
    tangent_rhs(false, dp_x1_.data());
    tri.solve<2>({dp_h_.data(), dp_x1_.data()});
  } else {
    tri.solve<1>({dp_h_.data()});
    std::fill(dp_x1_.begin(), dp_x1_.begin() + n, 0.0);
  }
}

double RingSectionSolver::asperity(double h, double& d_dh) const noexcept {
  d_dh = 0.0;
  if (sigma_ <= 0.0) return 0.0;
  // Eq. (14): ∫ p_a(h(x)) dx over the whole face (contact ignores film attachment, §3.5.3).
  // The nodes are fixed for the call (set in prepare): clustered like the film grid with
  // ℓ_a = b·sqrt(σ/δ), since contact happens where g(x) is within a few σ of the minimum
  // whatever h is; composite Simpson (trapezoid when N is even) in the stretched coordinate.
  // Nodes beyond λ = kAsperityCutoff contribute F_{5/2} < 1e-17 and are skipped.
  constexpr double kAsperityCutoff = 8.0;
  const int n = n_;
  const double inv_sigma = 1.0 / sigma_;
  double f = 0.0, df = 0.0;
  for (int j = 0; j < n; ++j) {
    const double lambda = (h + asp_g_[j]) * inv_sigma;
    if (lambda > kAsperityCutoff) continue;
    const GtValue v = gt_f52(lambda);
    f += asp_w_[j] * v.value;
    df += asp_w_[j] * v.d_dlambda;
  }
  d_dh = asp_coef_ * df * inv_sigma;
  return asp_coef_ * f;
}

// The film at (h, x1): hydrodynamic load, inlet flux, asperity load, all with derivatives.
double RingSectionSolver::eval(double h, double x1, FilmEvaluation& e) noexcept {
  ++evaluations_;
  const double total = eval_film(h, x1, e);
  last_h_ = h;
  last_x1_ = x1;
  last_e_ = e;
  last_valid_ = true;
  return total;
}

double RingSectionSolver::eval_film(double h, double x1, FilmEvaluation& e) noexcept {
  e = FilmEvaluation{};
  e.load_asperity_N_per_m = asperity(h, e.d_asperity_d_h);
  if (in_->squeeze == SqueezeMode::kImplicit) {
    hdot_ = (h - in_->previous_h_min_m) / in_->time_step_s;
    dhdot_dh_ = 1.0 / in_->time_step_s;
  } else {
    hdot_ = in_->squeeze_rate_m_per_s;
    dhdot_dh_ = 0.0;
  }
  // h ≤ σ: the pressure flow factor vanishes and the section carries load by asperities
  // only (PHYSICS.md); no attached film either once x1 reaches the trailing edge.
  if ((sigma_ > 0.0 && h <= sigma_) || x1 >= b_ * (1.0 - 1e-9)) {
    std::fill(p_.begin(), p_.begin() + n_, 0.0);
    build_grid(h, 0.0);  // the whole face, for the output arrays
    return e.load_asperity_N_per_m;
  }
  build_grid(h, x1);
  solve_pressure(h, true);
  const int n = n_;
  double load = 0.0, dl_h = 0.0, dl_x1 = 0.0;
  for (int i = 0; i < n; ++i) {
    if (p_[i] <= 0.0) continue;
    const int l = std::max(i - 1, 0);
    const int r = std::min(i + 1, n - 1);
    const double w = 0.5 * (s_[r] - s_[l]);
    const double dw = 0.5 * (ds_dx1_[r] - ds_dx1_[l]);
    const double dwh = 0.5 * (ds_dh_[r] - ds_dh_[l]);
    load += w * p_[i];
    dl_h += w * dp_h_[i] + dwh * p_[i];
    dl_x1 += w * dp_x1_[i] + dw * p_[i];
  }
  e.load_hydro_N_per_m = load;
  e.d_hydro_d_h = dl_h;
  e.d_hydro_d_x1 = dl_x1;
  // Inlet flux q(x1) = q_{½} + ḣ (s_{½} − s_0), q = −k p'/12 + U h_e/2 (from eq. 5).
  // The pressure gradient is taken from the cavitated field (p ≥ 0): where the film would
  // go sub-ambient it cavitates and sucks in no oil (for Reynolds conditions p ≥ 0 anyway).
  const double d0 = s_[1] - s_[0];
  const bool p1_positive = p_[1] > 0.0;
  const double dp01 = (p1_positive ? p_[1] : 0.0) - p_[0];
  e.inlet_flux_m2_per_s = -kmid_[0] * dp01 / (12.0 * d0) + 0.5 * u_ * hemid_[0] + hdot_ * 0.5 * d0;
  // Its derivatives, wrt h (film +1 everywhere, nodes move with ℓ(h)) and wrt x1.
  auto dflux = [&](const double* ds, const double* dp, double dh, double dhdot) noexcept {
    const double dd = ds[1] - ds[0];
    const double dsm = 0.5 * (ds[0] + ds[1]);
    const double dhm = dh + gs_mid_[0] * dsm;
    const double dp1 = p1_positive ? dp[1] : 0.0;
    return -(dkmid_[0] * dhm * dp01 + kmid_[0] * dp1) / (12.0 * d0) +
           kmid_[0] * dp01 * dd / (12.0 * d0 * d0) + 0.5 * u_ * dhemid_[0] * dhm +
           dhdot * 0.5 * d0 + hdot_ * 0.5 * dd;
  };
  e.d_flux_d_h = dflux(ds_dh_.data(), dp_h_.data(), 1.0, dhdot_dh_);
  e.d_flux_d_x1 = dflux(ds_dx1_.data(), dp_x1_.data(), 0.0, 0.0);
  return e.load_hydro_N_per_m + e.load_asperity_N_per_m;
}

bool RingSectionSolver::evaluate(const SectionInputs& in, double h_min_m, double x1_m,
                                 FilmEvaluation& out) noexcept {
  if (!prepare(in) || !std::isfinite(h_min_m) || h_min_m <= 0.0 || !std::isfinite(x1_m) ||
      x1_m < 0.0 || x1_m >= in.profile.width_m()) {
    return false;
  }
  eval(h_min_m, x1_m, out);
  return true;
}

// For a starved section at film h: the attachment point x1 where q(x1) = U h̄, with dx1/dh.
// Returns 0 when the flooded film needs no more than the supply, b_ when no attached film
// can carry the supplied flux.
//
// x1 is the first zero of r(x) = q(x) − U h̄ downstream of the leading edge, q(x) being the
// inlet flux of eval_film — the very flux the flooded test r(0) ≤ 0 uses — so x1 → 0
// continuously as r(0) → 0⁺ (the flooded→starved threshold). r need not fall monotonically
// up to the minimum clearance: a shorter film has less pressure flow, but the Couette flux
// U h_e(x1)/2 grows again as x1 moves into thicker film, so r typically falls to a minimum
// and rises again — well before the minimum clearance when h̄ is close to h_min/2, or when
// squeeze or the edge pressures add flow. A zero then exists exactly when min r ≤ 0: the
// search samples r from the leading edge, brackets the first sign change, and when no sample
// reaches the supply it locates the minimum of r before declaring that no film attaches.
// The film h ∈ (lo, hi) at which the flooded inlet flux equals the supply U·h̄ (m), by
// Illinois regula falsi on flooded evaluations to 1e-10 relative; NaN when the flux does not
// change sign over the bracket or the search does not settle in 40 evaluations.
double RingSectionSolver::flooded_threshold(double lo, double hi, FilmEvaluation& e) noexcept {
  eval(lo, 0.0, e);
  double ga = e.inlet_flux_m2_per_s - supply_flux_;
  eval(hi, 0.0, e);
  double gb = e.inlet_flux_m2_per_s - supply_flux_;
  if (!(ga <= 0.0 && gb > 0.0)) return kNaN;
  double a = lo, b = hi;
  int side = 0;
  for (int it = 0; it < 40; ++it) {
    const double c = (a * gb - b * ga) / (gb - ga);
    if (!(c > a && c < b) || b - a <= 1e-10 * b) return 0.5 * (a + b);
    eval(c, 0.0, e);
    const double gc = e.inlet_flux_m2_per_s - supply_flux_;
    if (gc <= 0.0) {
      a = c;
      ga = gc;
      if (side == -1) gb *= 0.5;
      side = -1;
    } else {
      b = c;
      gb = gc;
      if (side == 1) ga *= 0.5;
      side = 1;
    }
    if (b - a <= 1e-10 * b) return 0.5 * (a + b);
  }
  return kNaN;
}

double RingSectionSolver::starved_attachment(double h, FilmEvaluation& e, double& dx1_dh) noexcept {
  dx1_dh = 0.0;
  const double q_bar = supply_flux_;
  const double s_end = b_ * (1.0 - 1e-9);
  auto no_film = [&]() noexcept {
    eval(h, b_, e);
    return b_;
  };
  auto remember = [&](double x) noexcept {
    x1_warm_ = x;
    h_warm_ = h;
    dx1_dh_warm_ = dx1_dh;
  };
  // The flooded test needs no x₁ tangent (one tridiagonal solve fewer); the bracket search
  // below asks for ∂q/∂x₁ at x₁ = 0 only when the minimum of r lies there.
  want_x1_ = false;
  eval(h, 0.0, e);
  want_x1_ = true;
  const double r0 = e.inlet_flux_m2_per_s - q_bar;
  if (r0 <= 0.0) return 0.0;
  // Warm start from the previous call's attachment point (a time-stepping caller sees it
  // move little), moved by its dx₁/dh to this film: a few Newton steps on the falling branch
  // of r (the first zero has dr/dx1 < 0); on any doubt, the full search. (The flooded test
  // comes first even so: r need not be unimodal, and a root on a falling branch does not
  // prove r(0) > 0 — tried, it changed 73 steps of the optical engine's cycle.) Near the
  // detachment limit the Newton step
  // from a point a on the falling branch (r > 0) overshoots the minimum of r to a point c on
  // the rising branch with r still > 0; if the end tangents there meet above zero, r > 0 on
  // [a, c] for the convex r the search below assumes too, and no film attaches — decided
  // without the full search's sampling (a time-stepping or bisecting caller crosses this
  // limit often).
  if (x1_warm_ > 0.0 && x1_warm_ < s_end) {
    double x = x1_warm_;
    const double x_pred = x1_warm_ + dx1_dh_warm_ * (h - h_warm_);
    if (x_pred > 0.0 && x_pred < s_end) x = x_pred;
    double a = -1.0, ra = 0.0, da = 0.0;
    for (int it = 0; it < 4; ++it) {
      eval(h, x, e);
      const double r = e.inlet_flux_m2_per_s - q_bar;
      const double d = e.d_flux_d_x1;
      if (!(d < 0.0)) {
        if (a >= 0.0 && x > a && r > 0.0 && d > 0.0) {
          const double xt = (r - ra + da * a - d * x) / (da - d);
          if (ra + da * (xt - a) > 0.0) return no_film();
        }
        break;
      }
      if (r > 0.0) {
        a = x;
        ra = r;
        da = d;
      }
      if (std::abs(r) <= 1e-11 * q_bar) {
        dx1_dh = -e.d_flux_d_h / e.d_flux_d_x1;
        remember(x);
        return x;
      }
      const double xn = x - r / e.d_flux_d_x1;
      if (!(xn > 0.0 && xn < s_end) || !std::isfinite(xn)) break;
      x = xn;
    }
  }
  // Bracket [lo, hi] of the first sign change, r(lo) > 0 ≥ r(hi). Common case first: r falls
  // once across the converging side, r(s_min) ≤ 0. Otherwise samples in order from the
  // leading edge over (0, s_min] and on downstream (squeeze or gas pressure can let a film
  // that starts on the diverging side carry the supply).
  constexpr int kSamples = 6;
  std::array<double, 2 * kSamples + 2> xs{}, rs{}, ds{};
  int m = 0;
  xs[0] = 0.0;
  rs[0] = r0;
  ds[0] = kNaN;  // ∂q/∂x₁ at the leading edge: evaluated below only if needed
  m = 1;
  const bool converging = s_min_ > 1e-9 * b_ && s_min_ < s_end;
  double lo = 0.0;
  double hi = -1.0;
  double r_smin = 0.0, d_smin = 0.0;
  if (converging) {
    eval(h, s_min_, e);
    r_smin = e.inlet_flux_m2_per_s - q_bar;
    d_smin = e.d_flux_d_x1;
    if (r_smin <= 0.0) hi = s_min_;
  }
  const double s_down = converging ? s_min_ : 0.0;
  for (int k = 1; k <= 2 * kSamples + 1 && hi < 0.0; ++k) {
    double x = 0.0;
    if (k <= kSamples) {
      if (!converging) continue;
      x = s_min_ * k / (kSamples + 1.0);
    } else if (k == kSamples + 1) {
      if (!converging) continue;
      x = s_min_;
    } else {
      x = s_down + (b_ - s_down) * (k - kSamples - 1) / (kSamples + 1.0);
      if (x >= s_end) break;
    }
    double r = r_smin, d = d_smin;
    if (!(converging && k == kSamples + 1)) {
      eval(h, x, e);
      r = e.inlet_flux_m2_per_s - q_bar;
      d = e.d_flux_d_x1;
    }
    xs[m] = x;
    rs[m] = r;
    ds[m] = d;
    ++m;
    if (r <= 0.0) {
      lo = xs[m - 2];
      hi = x;
    }
  }
  if (hi < 0.0) {
    // No sample reaches the supply: refine around the smallest sample to the minimum of r,
    // stopping at the first point with r ≤ 0 (then the zero lies between it and the last
    // point left of it, where r > 0).
    int k = 0;
    for (int j = 1; j < m; ++j) {
      if (rs[j] < rs[k]) k = j;
    }
    if (k == 0 || (k == 1 && !(ds[1] < 0.0))) {  // the refinement starts from x₁ = 0
      eval(h, 0.0, e);
      ds[0] = e.d_flux_d_x1;
    }
    double a = 0.0, ra = 0.0, da = 0.0, c = 0.0, rc = 0.0, dc = 0.0;
    bool c_known = true;
    if (ds[k] < 0.0) {  // the minimum lies downstream of sample k
      a = xs[k];
      ra = rs[k];
      da = ds[k];
      if (k + 1 < m) {
        c = xs[k + 1];
        rc = rs[k + 1];
        dc = ds[k + 1];
      } else {
        c = s_end;
        c_known = false;
      }
    } else if (k > 0) {
      a = xs[k - 1];
      ra = rs[k - 1];
      da = ds[k - 1];
      c = xs[k];
      rc = rs[k];
      dc = ds[k];
    } else {
      return no_film();  // r rises from the leading edge: the flooded film is the thinnest
    }
    bool found = false;
    for (int it = 0; it < 60 && !found; ++it) {
      const double w = c - a;
      if (w <= 1e-12 * b_) break;
      double x = 0.5 * (a + c);
      if (c_known && da < 0.0 && dc > 0.0) {
        // Intersection of the end tangents: below the minimum for a convex r, so r > 0 there
        // means r > 0 on the whole interval.
        const double xt = (rc - ra + da * a - dc * c) / (da - dc);
        if (ra + da * (xt - a) > 0.0) break;
        x = std::clamp(xt, a + 0.05 * w, c - 0.05 * w);
      }
      eval(h, x, e);
      const double r = e.inlet_flux_m2_per_s - q_bar;
      const double d = e.d_flux_d_x1;
      if (r <= 0.0) {
        lo = a;
        hi = x;
        found = true;
      } else if (d < 0.0) {
        a = x;
        ra = r;
        da = d;
      } else {
        c = x;
        rc = r;
        dc = d;
        c_known = true;
      }
    }
    if (!found) return no_film();
  }
  // First guess: the Couette estimate h(x1) = 2h̄ on the converging side (eq. 22).
  const double target = 2.0 * in_->supplied_film_m - h;
  double x = 0.5 * (lo + hi);
  if (lo == 0.0) {
    double a = lo, c = hi;
    auto drop = [&](double s) noexcept { return in_->profile.drop_m(downstroke_ ? b_ - s : s); };
    if (target <= 0.0) {
      x = hi * (1.0 - 1e-6);
    } else if (drop(lo) > target) {
      for (int k = 0; k < 40; ++k) {
        const double mid = 0.5 * (a + c);
        (drop(mid) > target ? a : c) = mid;
      }
      x = 0.5 * (a + c);
    } else {
      x = 0.5 * hi * 1e-3;
    }
  }
  x = std::clamp(x, lo + 1e-9 * b_, hi - 1e-9 * b_);
  for (int it = 0; it < in_->max_iterations; ++it) {
    eval(h, x, e);
    const double r = e.inlet_flux_m2_per_s - q_bar;
    if (std::abs(r) <= 1e-11 * q_bar) break;
    (r > 0.0 ? lo : hi) = x;
    if (lo >= s_end) return no_film();  // the root runs onto the trailing edge
    double xn = x - r / e.d_flux_d_x1;
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
    if (hi - lo < 1e-13 * b_) break;
    x = xn;
  }
  if (e.d_flux_d_x1 != 0.0) dx1_dh = -e.d_flux_d_h / e.d_flux_d_x1;
  remember(x);
  return x;
}

// h_b (§3.5.1): the clearance at which the asperities alone carry f_r, F_a(h_b) = f_r.
// Safeguarded Newton on ln F_a(ln h), bracketed; 0 for smooth surfaces.
double RingSectionSolver::solve_h_b(double f_r) const noexcept {
  if (sigma_ <= 0.0) return 0.0;
  {
    double d = 0.0;
    if (asperity(1e-6 * sigma_, d) < f_r) return kNaN;  // would need λ < 0: no such clearance
  }
  double lo = 0.0, hi = kInf;  // F_a(lo) > f_r > F_a(hi)
  double h = sigma_;
  for (int it = 0; it < 100; ++it) {
    double d = 0.0;
    const double f = asperity(h, d);
    if (std::abs(f - f_r) <= 1e-12 * f_r) return h;
    (f > f_r ? lo : hi) = h;
    if (lo > 0.0 && std::isfinite(hi) && hi - lo <= 1e-14 * hi) return h;
    double hn = kNaN;
    if (f > 0.0 && d < 0.0) hn = h * std::exp(-std::log(f / f_r) * f / (h * d));
    if (!(hn > lo && hn < hi)) {
      if (lo > 0.0 && std::isfinite(hi)) {
        hn = std::sqrt(lo * hi);
      } else {
        hn = lo > 0.0 ? 2.0 * h : 0.5 * h;
      }
    }
    h = hn;
  }
  return h;
}

double RingSectionSolver::critical_film_m(const SectionInputs& in) noexcept {
  if (!prepare(in) || !std::isfinite(in.applied_load_N_per_m) || in.applied_load_N_per_m <= 0.0) {
    return kNaN;
  }
  return solve_h_b(in.applied_load_N_per_m);
}

SectionStatus RingSectionSolver::solve_film(const SectionInputs& in, double h_min_m,
                                            SectionResult& out) noexcept {
  reset(out);
  if (!prepare(in) || !std::isfinite(h_min_m) || h_min_m <= 0.0) {
    finish(kNaN, 0.0, out);
    return out.status = SectionStatus::kInvalidInput;
  }
  FilmEvaluation e;
  double dx1 = 0.0;
  // Flooded: x₁ = 0 is fixed, so the x₁ tangents (one more tridiagonal solve) are not needed.
  want_x1_ = std::isfinite(supply_flux_);
  const double x1 = std::isfinite(supply_flux_) ? starved_attachment(h_min_m, e, dx1) : 0.0;
  finish(h_min_m, x1, out);
  // With a moving attachment point the film's stiffness includes ∂F_h/∂x₁ · dx₁/dh.
  if (x1 > 0.0 && x1 < b_ && last_valid_) {
    out.stiffness_N_per_m2 =
        -(last_e_.d_hydro_d_h + last_e_.d_hydro_d_x1 * dx1 + last_e_.d_asperity_d_h);
  }
  out.residual_rel = 0.0;
  out.iterations = evaluations_;
  out.status = in.viscosity_in_range ? SectionStatus::kConverged : SectionStatus::kOutOfTableRange;
  return out.status;
}

SectionStatus RingSectionSolver::solve_load(const SectionInputs& in, SectionResult& out) noexcept {
  reset(out);
  if (!prepare(in) || !std::isfinite(in.applied_load_N_per_m) || in.applied_load_N_per_m <= 0.0) {
    finish(kNaN, 0.0, out);
    return out.status = SectionStatus::kInvalidInput;
  }
  const double f_r = in.applied_load_N_per_m;
  const double tol = in.tolerance * f_r;
  FilmEvaluation e;
  bool starved_mode = false;

  // Total load and its total derivative at film h; x1 from the flux balance when starved.
  auto value = [&](double h, double& df, double& x1) noexcept -> double {
    if (!starved_mode) {
      x1 = 0.0;
      const double f = eval(h, 0.0, e);
      df = e.d_hydro_d_h + e.d_asperity_d_h;
      return f;  // below σ: asperities only (PHYSICS.md), eval_film gives F_h = 0
    }
    double dx1 = 0.0;
    x1 = starved_attachment(h, e, dx1);
    df = e.d_hydro_d_h + e.d_hydro_d_x1 * dx1 + e.d_asperity_d_h;
    return e.load_hydro_N_per_m + e.load_asperity_N_per_m;
  };

  // Safeguarded Newton in u = ln h on F(h) = F_R; lo: F > F_R (film too thin), hi: F < F_R.
  struct Outcome {
    double h, x1;
    bool converged, no_equilibrium;
    bool detachment{false};
    double hydro_scale{1.0};
    double capacity{kNaN};  // at a detachment limit: the load of the attached film there
  };
  auto newton = [&](double h, double lo, double hi) noexcept -> Outcome {
    double x1 = 0.0;
    double best_h = h, best_r = kInf, best_x1 = 0.0;
    double lo_x1 = 0.0, lo_hydro = 0.0, lo_asp = 0.0, lo_r = kInf, hi_r = -kInf;
    double hi_x1 = 0.0;
    bool tried_threshold = false;
    for (int it = 0; it < in.max_iterations; ++it) {
      double df = 0.0;
      const double f = value(h, df, x1);
      const double r = f - f_r;
      if (std::abs(r) < best_r) {
        best_r = std::abs(r);
        best_h = h;
        best_x1 = x1;
      }
      if (std::abs(r) <= tol) return {h, x1, true, false};
      if (r > 0.0) {
        if (h >= lo) {
          lo = h;
          lo_x1 = x1;
          lo_hydro = e.load_hydro_N_per_m;
          lo_asp = e.load_asperity_N_per_m;
          lo_r = r;
        }
      } else if (h <= hi) {
        hi = h;
        hi_r = r;
        hi_x1 = x1;
      }
      // A flooded film just thinner, a detached one just thicker: the detachment limit of
      // approach squeeze usually sits exactly at the flooded→starved threshold, where the
      // flooded inlet flux reaches the supply. That threshold is a smooth root (regula falsi
      // on flooded evaluations, ~6 instead of ~30 starved bisections); it is taken only if
      // the film is attached just below it and detached just above it.
      if (starved_mode && !tried_threshold && lo > 0.0 && std::isfinite(hi) && lo_x1 == 0.0 &&
          hi_x1 >= b_ * (1.0 - 1e-9) && lo_r > tol && hi_r < -tol) {
        tried_threshold = true;
        const double h_t = flooded_threshold(lo, hi, e);
        if (std::isfinite(h_t)) {
          double dxa = 0.0;
          const double x_above = starved_attachment(h_t * (1.0 + 2e-9), e, dxa);
          if (x_above >= b_ * (1.0 - 1e-9)) {
            const double h_below = h_t * (1.0 - 2e-9);
            eval(h_below, 0.0, e);
            if (e.load_hydro_N_per_m > 0.0 &&
                e.load_hydro_N_per_m + e.load_asperity_N_per_m > f_r + tol) {
              return {h_below,
                      0.0,
                      false,
                      false,
                      true,
                      (f_r - e.load_asperity_N_per_m) / e.load_hydro_N_per_m,
                      e.load_hydro_N_per_m + e.load_asperity_N_per_m};
            }
          }
        }
      }
      if (hi <= lo * (1.0 + 1e-9)) {
        // A jump, not a root: the load falls across the bracket by much more than the
        // tolerance. In the starved case that is the film-detachment limit.
        if (starved_mode && lo_hydro > 0.0 && lo_r > tol && hi_r < -tol) {
          return {lo, lo_x1, false, false, true, (f_r - lo_asp) / lo_hydro, lo_hydro + lo_asp};
        }
        return {h, x1, false, false};
      }
      // Newton on ln F(ln h) = ln F_R: exact in one step for a power law F ∝ h^−m, which the
      // hydrodynamic load nearly is, so it converges from far guesses in few steps.
      double un = kNaN;
      if (std::isfinite(f) && f > 0.0 && df < 0.0 && std::isfinite(df)) {
        un = std::log(h) - std::log(f / f_r) * f / (h * df);
      }
      const double ul = lo > 0.0 ? std::log(lo) : -kInf;
      const double uh = std::isfinite(hi) ? std::log(hi) : kInf;
      const double uc = std::log(h);
      if (!(un > ul && un < uh) || std::abs(un - uc) > std::log(16.0)) {
        if (lo > 0.0 && std::isfinite(hi)) {
          un = 0.5 * (ul + uh);
        } else if (lo > 0.0) {
          un = uc + std::log(4.0);  // need a thicker film
        } else {
          un = uc - std::log(4.0);  // need a thinner film
        }
      }
      h = std::exp(un);
      if (h > kMaxFilm_m) {
        double d = 0.0;
        double xm = 0.0;
        if (value(kMaxFilm_m, d, xm) > f_r) return {kMaxFilm_m, xm, false, true};
        h = std::sqrt(std::max(lo, 1e-12) * kMaxFilm_m);
      }
      if (h < 1e-12) return {best_h, best_x1, false, false};
    }
    return {best_h, best_x1, false, false};
  };

  // 0) Near the last call's detachment limit (warm start; a time-stepping caller meets the
  //    same limit step after step): a bracket of ±1 % around it — attached and carrying
  //    more than F_R just below, detached and carrying less just above — decides at once
  //    that the balance lies there, and the bracketed Newton closes on the limit (or a
  //    root) from it. The load is monotone in h, so the full search below, which starts
  //    from the flooded film, would end in the same bracket; only its way there is cut.
  Outcome result{};
  double h_b = 0.0;
  bool hinted = false;
  if (in.warm_start && limit_h_ > 0.0 && std::isfinite(supply_flux_) && u_ > 0.0) {
    starved_mode = true;
    double d = 0.0, xa = 0.0, xb = 0.0;
    const double h_lo = limit_h_ * (1.0 - 5e-2);
    const double h_hi = limit_h_ * (1.0 + 5e-2);
    if (!(sigma_ > 0.0 && h_lo <= sigma_) && value(h_lo, d, xa) > f_r + tol &&
        value(h_hi, d, xb) < f_r - tol && xb >= b_ * (1.0 - 1e-9)) {
      const Outcome o = newton(std::sqrt(h_lo * h_hi), h_lo, h_hi);
      if (o.converged || o.detachment) {
        result = o;
        hinted = true;
        h_b = solve_h_b(f_r);
      }
    }
    starved_mode = hinted;
  }
  if (!hinted) {
    // 1) Fully flooded. First guess: the infinite-width barrel, W = 2μUR/h (R = b²/8δ).
    const double lo0 = sigma_ > 0.0 ? sigma_ : 0.0;
    double guess = sigma_ > 0.0 ? 3.0 * sigma_ : 1e-6;
    const double crown = in.profile.crown_height_m();
    if (u_ > 0.0 && crown > 0.0) {
      guess = 2.0 * mu_ * u_ * b_ * b_ / (8.0 * crown * f_r);
      guess = std::clamp(guess, sigma_ > 0.0 ? 1.5 * sigma_ : 1e-8, std::max(1e-4, 1.5 * sigma_));
    }
    want_x1_ = false;
    Outcome ff{};
    {
      // Just above σ the film carries its most; if even that plus the asperities cannot take
      // F_R, the balance lies below σ, where asperities alone carry the load: h = h_b.
      // A sliding flooded film's load grows without bound as h → σ⁺ (φx → 0), so with U > 0
      // the check is needed only when the Newton above σ finds no root.
      double d = 0.0, x = 0.0;
      const double lo_film = lo0 > 0.0 ? lo0 * (1.0 + 1e-6) : 0.0;
      bool checked = false;
      if (u_ > 0.0) {
        ff = newton(guess, lo_film, kInf);
        checked = ff.converged || ff.no_equilibrium;
      }
      if (!checked) {
        const double f_sigma = sigma_ > 0.0 ? value(sigma_ * (1.0 + 1e-6), d, x) : kInf;
        if (f_sigma < f_r) {
          const double hb = solve_h_b(f_r);
          ff =
              std::isfinite(hb) ? Outcome{hb, 0.0, true, false} : Outcome{sigma_, 0.0, false, true};
        } else if (!(u_ > 0.0)) {
          ff = newton(guess, lo_film, kInf);
        }
      }
    }
    want_x1_ = true;
    result = ff;
    if (ff.converged && std::isfinite(supply_flux_)) {
      eval(ff.h, 0.0, e);
      if (e.inlet_flux_m2_per_s > supply_flux_) {
        // 2) Starved (§3.5.3). h_b: asperities alone carry F_R.
        starved_mode = true;
        h_b = solve_h_b(f_r);
        double lo = sigma_ > 0.0 ? (std::isfinite(h_b) ? std::max(h_b, sigma_ * (1.0 + 1e-6))
                                                       : sigma_ * (1.0 + 1e-6))
                                 : 0.0;
        if (lo >= ff.h) lo = 0.0;
        // Fast path: Newton on the coupled pair (h_min, x1) — load balance and flux balance —
        // with the analytic Jacobian. Accepted only inside the bracket (lo, h_ff) with the
        // attachment ahead of the trailing edge; otherwise the nested, bracketed method
        // below decides (it also finds the full-boundary and detachment cases).
        Outcome joint{};
        bool joint_ok = false;
        {
          const double q_bar = supply_flux_;
          const double hbar = in.supplied_film_m;
          // Start: the film at attachment carries q̄ by Couette flow, h_e(h_att) = 2h̄ (eq. 22
          // with the shear flow factor, h_e = h − σ²/h), and h_min lies a little below it.
          const double h_att = hbar + std::sqrt(hbar * hbar + sigma_ * sigma_);
          const double h_floor = lo > 0.0 ? 1.05 * lo : 0.01 * ff.h;
          double h = std::clamp(0.8 * h_att, std::min(h_floor, 0.95 * ff.h), 0.95 * ff.h);
          const double s_end = b_ * (1.0 - 1e-9);
          double x = 0.9 * s_min_;
          {
            const double target = h_att - h;
            if (target > 0.0 && in.profile.drop_m(downstroke_ ? b_ : 0.0) > target) {
              double a = 0.0, c = s_min_;
              for (int k = 0; k < 30; ++k) {
                const double m = 0.5 * (a + c);
                (in.profile.drop_m(downstroke_ ? b_ - m : m) > target ? a : c) = m;
              }
              x = 0.5 * (a + c);
            }
          }
          // Newton with a backtracking line search on the merit (r1/F_R)² + (r2/q̄)²; gives
          // up after kJointBudget evaluations (the bracketed method then takes over).
          constexpr int kJointBudget = 16;
          auto merit_of = [&](const FilmEvaluation& ev, double& r1, double& r2) noexcept {
            r1 = ev.load_hydro_N_per_m + ev.load_asperity_N_per_m - f_r;
            r2 = ev.inlet_flux_m2_per_s - q_bar;
            return (r1 / f_r) * (r1 / f_r) + (r2 / q_bar) * (r2 / q_bar);
          };
          int budget = kJointBudget;
          double r1 = 0.0, r2 = 0.0;
          --budget;
          eval(h, x, e);
          double merit = merit_of(e, r1, r2);
          while (budget > 0) {
            if (std::abs(r1) <= tol && std::abs(r2) <= 1e-9 * q_bar) {
              joint = {h, x, true, false};
              joint_ok = h > lo && h < ff.h && x > 0.0 && e.load_hydro_N_per_m > 0.0 &&
                         e.d_flux_d_x1 < 0.0;
              if (joint_ok) {
                // The model's own rule must agree: starved at this h, and its attachment search
                // (warm-started here) lands on the same x₁.
                const FilmEvaluation at_root = e;
                x1_warm_ = x;
                h_warm_ = h;
                dx1_dh_warm_ = 0.0;
                double dx1 = 0.0;
                const double x_check = starved_attachment(h, e, dx1);
                joint_ok = std::abs(x_check - x) <= 1e-6 * b_;
                e = at_root;
                if (joint_ok) eval(h, x, e);  // leave the root's fields in the workspace
              }
              break;
            }
            const double j11 = e.d_hydro_d_h + e.d_asperity_d_h;
            const double j12 = e.d_hydro_d_x1;
            const double j21 = e.d_flux_d_h;
            const double j22 = e.d_flux_d_x1;
            const double det = j11 * j22 - j12 * j21;
            if (!(std::abs(det) > 0.0) || !std::isfinite(det)) break;
            const double dh = (-r1 * j22 + r2 * j12) / det;
            const double dx = (-r2 * j11 + r1 * j21) / det;
            double alpha = 1.0;
            if (std::abs(dh) > 0.5 * h) alpha = 0.5 * h / std::abs(dh);
            if (x + alpha * dx <= 0.0) alpha = 0.9 * x / std::abs(dx);
            if (x + alpha * dx >= s_end) alpha = 0.9 * (s_end - x) / std::abs(dx);
            if (h + alpha * dh <= lo) alpha = 0.9 * (h - lo) / std::abs(dh);
            bool accepted = false;
            FilmEvaluation trial;
            for (int back = 0; back < 6 && budget > 0; ++back, alpha *= 0.5) {
              const double ht = h + alpha * dh;
              const double xt = x + alpha * dx;
              --budget;
              eval(ht, xt, trial);
              double t1 = 0.0, t2 = 0.0;
              const double m = merit_of(trial, t1, t2);
              if (m < (1.0 - 1e-4 * alpha) * merit) {
                h = ht;
                x = xt;
                e = trial;
                merit = m;
                r1 = t1;
                r2 = t2;
                accepted = true;
                break;
              }
            }
            if (!accepted) break;
          }
        }
        bool full_boundary = false;
        if (joint_ok) {
          result = joint;
        } else if (lo > 0.0) {
          double d = 0.0, x1 = 0.0;
          const double f = value(lo, d, x1);
          if (f <= f_r) full_boundary = true;  // no attached film can help: h = h_b
        } else if (sigma_ > 0.0) {
          full_boundary = h_b >= ff.h;
        }
        if (joint_ok) {
        } else if (full_boundary) {
          // No film, and h_b NaN means not even the asperities can carry F_R.
          result =
              std::isfinite(h_b) ? Outcome{h_b, b_, true, false} : Outcome{lo, b_, false, true};
        } else {
          result = newton(std::sqrt(std::max(lo, 0.25 * ff.h) * ff.h), lo, ff.h);
        }
      }
    }
  }
  finish(result.h, result.x1, out, result.hydro_scale);
  // With a moving attachment point the stiffness includes ∂F_h/∂x₁ · dx₁/dh, dx₁/dh from
  // the flux balance q(h, x₁) = q̄.
  if (out.starved && result.x1 < b_ * (1.0 - 1e-9) && last_valid_ && last_e_.d_flux_d_x1 != 0.0) {
    const double dx1 = -last_e_.d_flux_d_h / last_e_.d_flux_d_x1;
    out.stiffness_N_per_m2 =
        -(last_e_.d_hydro_d_h + last_e_.d_hydro_d_x1 * dx1 + last_e_.d_asperity_d_h);
  }
  if (result.detachment) {
    // The limit lies between an attached film and none: a starved section by definition.
    out.starved = true;
    if (out.regime == Regime::kFullyFloodedHydrodynamic) {
      out.regime = Regime::kPartiallyFloodedHydrodynamic;
    } else if (out.regime == Regime::kFullyFloodedMixed) {
      out.regime = Regime::kPartiallyFloodedMixed;
    }
  }
  out.h_b_m = starved_mode ? h_b : kNaN;
  limit_h_ = result.detachment ? result.h : 0.0;
  out.detachment_capacity_N_per_m = result.detachment ? result.capacity : kNaN;
  out.iterations = evaluations_;
  const double total = out.load_hydro_N_per_m + out.load_asperity_N_per_m;
  out.residual_rel = (total - f_r) / f_r;
  if (result.no_equilibrium) {
    out.status = SectionStatus::kNoEquilibrium;
  } else if (result.detachment) {
    out.status = SectionStatus::kDetachmentLimit;
  } else if (!result.converged) {
    out.status = SectionStatus::kMaxIterations;
  } else {
    out.status =
        in.viscosity_in_range ? SectionStatus::kConverged : SectionStatus::kOutOfTableRange;
  }
  return out.status;
}

// Fills every output at (h, x1): pressure field, friction, flux, wear, regime.
void RingSectionSolver::finish(double h, double x1, SectionResult& out,
                               double hydro_scale) noexcept {
  out.h_min_m = h;
  if (!std::isfinite(h)) {
    out.h0_m = out.h_b_m = out.x1_over_b = kNaN;
    out.load_hydro_N_per_m = out.load_asperity_N_per_m = out.residual_rel = kNaN;
    out.stiffness_N_per_m2 = out.friction_viscous_N_per_m = out.friction_boundary_N_per_m = kNaN;
    out.friction_N_per_m = out.friction_power_W_per_m = out.inlet_flux_m2_per_s = kNaN;
    out.film_left_m = out.ring_wear_rate_m2_per_s = out.bore_wear_rate_m2_per_s = kNaN;
    out.n = 0;
    return;
  }
  FilmEvaluation e;
  if (last_valid_ && h == last_h_ && x1 == last_x1_) {
    e = last_e_;  // the fields of the last evaluation are still in the workspace
  } else {
    eval(h, x1, e);
  }
  const int n = n_;
  if (hydro_scale != 1.0) {
    for (int i = 0; i < n; ++i) p_[i] *= hydro_scale;
    e.load_hydro_N_per_m *= hydro_scale;
    e.d_hydro_d_h *= hydro_scale;
  }
  const bool film = !(x1 >= b_ * (1.0 - 1e-9)) && !(sigma_ > 0.0 && h <= sigma_);
  out.x1_over_b = std::min(x1, b_) / b_;
  out.starved = x1 > 0.0;
  out.load_hydro_N_per_m = e.load_hydro_N_per_m;
  out.load_asperity_N_per_m = e.load_asperity_N_per_m;
  out.stiffness_N_per_m2 = -(e.d_hydro_d_h + e.d_asperity_d_h);
  out.inlet_flux_m2_per_s = film ? e.inlet_flux_m2_per_s : 0.0;

  // Pressure peak (dp/ds = 0) → h0; rupture → outlet flux.
  int peak = -1;
  for (int i = 1; i + 1 < n && film; ++i) {
    if (p_[i] > 0.0 && p_[i] >= p_[i - 1] && p_[i] >= p_[i + 1] && (peak < 0 || p_[i] > p_[peak])) {
      peak = i;
    }
  }
  if (peak > 0) {
    // Vertex of the parabola through the three nodes around the peak (non-uniform spacing).
    const double x0 = s_[peak - 1] - s_[peak], x2 = s_[peak + 1] - s_[peak];
    const double y0 = p_[peak - 1] - p_[peak], y2 = p_[peak + 1] - p_[peak];
    const double a2 = (y0 * x2 - y2 * x0) / (x0 * x2 * (x0 - x2));
    const double a1 = (y0 - a2 * x0 * x0) / x0;
    const double off = a2 < 0.0 ? std::clamp(-a1 / (2.0 * a2), x0, x2) : 0.0;
    const double sp = s_[peak] + off;
    out.h0_m = h + in_->profile.drop_m(downstroke_ ? b_ - sp : sp);
  } else {
    out.h0_m = u_ > 0.0 ? 2.0 * out.inlet_flux_m2_per_s / u_ : 0.0;
  }
  // Rupture s_c and the outlet flux q_out, located between nodes so that both move
  // continuously with the film (a node-wise rupture made film_left jump by up to 45 % between
  // neighbouring films under half-Sommerfeld, whatever N: the face straddling the zero
  // crossing mixed the full-film flux with the clipped field's Couette flux).
  //
  // The finite-volume fluxes of eq. (5), Couette plus Poiseuille as in eq. (18),
  //     q_{j+½} = −k_{j+½}(p_{j+1} − p_j)/(12 Δ_j) + U h_e,j+½/2,
  // obey q_{j+½} = q_{j−½} − ḣ (s_{j+1} − s_{j−1})/2 at every node where eq. (5) holds, i.e. the
  // flux of the full film is q(s) = q_{j+½} − ḣ (s − s_{j+½}) on face j, continuous from node
  // to node; without squeeze it is the flux at the pressure peak, U h0/2 (eq. 20). The oil the
  // full film carries up to its rupture is what it leaves behind (the continuity of eqs.
  // 21–22 applied at the outlet): q_c = q(s_c), evaluated on the face that contains s_c, and
  // q_out = q_c unless the film reforms behind the rupture (below).
  // Rupture, first zero of p downstream of the peak, between the last positive node j and
  // node j + 1 (p_{j+1} ≤ 0):
  //  - half-Sommerfeld, eq. (9): the zero of the unclipped field, linear between j and j + 1;
  //    its flux there still includes the Poiseuille part −k p'/12 > 0 of the falling pressure;
  //  - Reynolds, eq. (10): p = dp/ds = 0 at s_c, so there the flux is the Couette flux alone,
  //    q(s_c) = U h_e(s_c)/2 (eq. 20 at the rupture point): s_c is the first zero of
  //    U h_e(s)/2 − q(s) downstream of node j. The complementarity solve ends the film at a
  //    node (first order in the cell: the zero may lie a cell beyond it), but the full film's
  //    flux is second order and h_e(s) is exact, so this s_c is too; with squeeze it sets
  //    q_out;
  //  - no zero before the trailing edge (p_trail > 0, or p falling to p_trail = 0 there):
  //    s_c = b, the flux leaving at the trailing edge;
  //  - where the zero sits within a cell of an edge held at zero pressure (p_lead = 0 with
  //    p_1 ≤ 0, or p_trail = 0 with a dip below zero in the last cell), a parabola through three
  //    nodes places it, so that s_c does not jump by a cell when the zone appears or vanishes.
  // On the first face (j = 0) no node upstream conserves the flux; there it is the inlet flux
  // q(x₁) of eval_film, of the cavitated field (sub-ambient film sucks in no oil), so that a
  // film that ruptures within its first cell leaves what it took in.
  double q_out = 0.0, q_c = 0.0;              // flux leaving the trailing edge, flux at the rupture
  double s_c = s_[n - 1], s_ref = s_[n - 1];  // rupture, reformation
  if (film) {
    int r = n - 1;  // first node at or below zero pressure downstream of the peak
    for (int i = std::max(peak, 1); i < n - 1; ++i) {
      if (p_[i] <= 0.0) {
        r = i;
        break;
      }
    }
    const int j = r - 1;  // face j = (j, r) contains s_c; p_j > 0 unless j = 0
    const double pa = p_[j];
    const double pb = p_[r];
    const double d = s_[r] - s_[j];
    if (pa <= 0.0) {
      // p_lead = 0 and p_1 ≤ 0: any pressure zone is shorter than the first cell. Its end from
      // the parabola p = t (A + B t), t = s − s_0, through nodes 0, 1, 2; s_c = x₁ when that
      // starts falling (A ≤ 0). At p_1 = 0 it is s_1, where the zone of p_1 > 0 ends.
      s_c = s_[0];
      if (n > 2) {
        const double d1 = s_[2] - s_[1];
        const double bq = (p_[2] / (d + d1) - p_[1] / d) / d1;
        const double aq = p_[1] / d - bq * d;
        if (aq > 0.0 && bq < 0.0) s_c += std::min(-aq / bq, d);
      }
    } else if (pb > 0.0) {
      s_c = s_[r];  // r = n − 1 with p_trail > 0: the film runs to the trailing edge
    } else if (in_->boundary == PressureBoundary::kReynolds) {
      // eq. (10): the first zero of U h_e(s)/2 − q(s) at or after node j, by bisection in the
      // cell where it changes sign; none up to the trailing edge: s_c = b.
      const double q_face = -kmid_[j] * (pb - pa) / (12.0 * d) + 0.5 * u_ * hemid_[j];
      const double s_face = 0.5 * (s_[j] + s_[r]);
      const double s2 = sigma_ * sigma_;
      auto excess = [&](double x) noexcept {
        const double hx = h + in_->profile.drop_m(downstroke_ ? b_ - x : x);
        return 0.5 * u_ * (hx - s2 / hx) - (q_face - hdot_ * (x - s_face));
      };
      double lo = s_[j];
      if (excess(lo) >= 0.0) {
        s_c = lo;
      } else {
        for (int i = r; i < n; ++i) {
          if (excess(s_[i]) < 0.0) {
            lo = s_[i];
            continue;
          }
          double hi = s_[i];
          for (int it = 0; it < 50; ++it) {
            const double mid = 0.5 * (lo + hi);
            (excess(mid) < 0.0 ? lo : hi) = mid;
          }
          s_c = 0.5 * (lo + hi);
          break;
        }
      }
    } else if (r == n - 1 && j >= 1 && in_->boundary == PressureBoundary::kHalfSommerfeld) {
      // p_trail = 0: the field reaches the trailing edge either falling (s_c = b) or rising
      // out of a dip below zero just before it, which the last cell alone does not show —
      // from the parabola p = t (A + B t), t = s − b, through nodes n − 3, n − 2, n − 1, a dip
      // (A > 0) ends the film at its first zero −A/B; at p_{n−2} = 0 that is s_{n−2}, where
      // the zone of p_{n−2} ≤ 0 begins.
      const double d2 = s_[j] - s_[j - 1];
      const double g1 = -pa / d;
      const double bq = (g1 + p_[j - 1] / (d + d2)) / d2;
      const double aq = g1 + bq * d;
      s_c = aq > 0.0 && bq > 0.0 ? std::max(s_[r] - aq / bq, s_[j]) : s_[r];
    } else {
      s_c = s_[j] + d * pa / (pa - pb);  // half-Sommerfeld: the zero of the unclipped field
    }
    const double grad = ((j == 0 ? std::max(pb, 0.0) : pb) - pa) / d;  // dp/ds on face j
    q_c = -kmid_[j] * grad / 12.0 + 0.5 * u_ * hemid_[j] - hdot_ * (s_c - 0.5 * (s_[j] + s_[r]));
    q_c = std::max(q_c, 0.0);
    // Reformation: with p_trail > 0 the film fills again where p rises back above zero (the
    // last zero, linear between nodes) and runs full to the trailing edge. The ruptured zone
    // carries q_c unchanged (its squeeze moves no oil, only the void); the full film behind it
    // changes the flux by its own squeeze, so that q_out → q(b) as the zone closes.
    if (pb <= 0.0) {
      int k = n - 2;
      while (k >= r && p_[k] > 0.0) --k;  // the last node at or below zero pressure
      if (k >= r && p_[k + 1] > 0.0) {
        s_ref = s_[k] + (s_[k + 1] - s_[k]) * (-p_[k]) / (p_[k + 1] - p_[k]);
      }
    }
    q_out = std::max(q_c - hdot_ * (s_[n - 1] - s_ref), 0.0);
  }
  out.film_left_m = u_ > 0.0 ? q_out / u_ : 0.0;

  // Viscous friction over the attached film: the shear on the (flat) bore, τ = μU/h + (h/2)
  // dp/ds, which by the fluid's momentum balance equals the ring's axial load — its surface
  // shear μU/h − (h/2)p' plus the pressure on its crowned face p·dh/ds — and whose integral
  // times U is the viscous dissipation. Between the rupture s_c and the reformation s_ref a
  // partial film of the flux q_c, fill fraction 2 q_c/(U h) ≤ 1 (the Couette film of eq. 20
  // spread over the clearance). Nodal quadrature over the control volumes [s_{i−½}, s_{i+½}],
  // those holding s_c or s_ref split there, so that the friction too moves continuously with
  // the rupture and the reformation.
  double f_visc = 0.0;
  if (film && u_ > 0.0) {
    for (int i = 0; i < n; ++i) {
      const int l = std::max(i - 1, 0);
      const int r = std::min(i + 1, n - 1);
      const double cv_lo = 0.5 * (s_[l] + s_[i]);
      const double cv_hi = 0.5 * (s_[i] + s_[r]);
      const double w = cv_hi - cv_lo;
      const double w_partial = std::max(std::min(cv_hi, s_ref) - std::max(cv_lo, s_c), 0.0);
      const double hi = h + in_->profile.drop_m(downstroke_ ? b_ - s_[i] : s_[i]);
      const double couette = mu_ * u_ / hi;
      const double pl = std::max(p_[l], 0.0);
      const double pr = std::max(p_[r], 0.0);
      const double tau_full = couette + 0.5 * hi * (pr - pl) / (s_[r] - s_[l]);
      const double tau_partial = couette * std::min(1.0, 2.0 * q_c / (u_ * hi));
      f_visc += (w - w_partial) * tau_full + w_partial * tau_partial;
    }
  }
  out.friction_viscous_N_per_m = f_visc;
  out.friction_boundary_N_per_m = in_->boundary_friction_coefficient * e.load_asperity_N_per_m;
  out.friction_N_per_m = out.friction_viscous_N_per_m + out.friction_boundary_N_per_m;
  out.friction_power_W_per_m = out.friction_N_per_m * u_;
  out.ring_wear_rate_m2_per_s =
      archard_volume_rate_m2_per_s(in_->ring_wear, e.load_asperity_N_per_m, u_);
  out.bore_wear_rate_m2_per_s =
      archard_volume_rate_m2_per_s(in_->bore_wear, e.load_asperity_N_per_m, u_);

  // Regime (§3.4).
  const double total = e.load_hydro_N_per_m + e.load_asperity_N_per_m;
  const double share_a = total > 0.0 ? e.load_asperity_N_per_m / total : 0.0;
  const double share_h = total > 0.0 ? e.load_hydro_N_per_m / total : 0.0;
  const double thr = in_->regime_share;
  // A film that carries nothing (e.g. a parallel face) is still a hydrodynamic film.
  if (!film || (total > 0.0 && share_h < thr)) {
    out.regime = Regime::kFullBoundary;
  } else if (share_a < thr) {
    out.regime =
        out.starved ? Regime::kPartiallyFloodedHydrodynamic : Regime::kFullyFloodedHydrodynamic;
  } else {
    out.regime = out.starved ? Regime::kPartiallyFloodedMixed : Regime::kFullyFloodedMixed;
  }

  // Arrays in face coordinate, ascending x.
  out.n = n;
  for (int i = 0; i < n; ++i) {
    const int k = downstroke_ ? n - 1 - i : i;
    const double s = s_[k];
    const double x = downstroke_ ? b_ - s : s;
    out.x_m[i] = x;
    out.film_m[i] = h + in_->profile.drop_m(x);
    out.pressure_Pa[i] = film ? std::max(p_[k], 0.0) : 0.0;
  }
}

}  // namespace ringguard::models
