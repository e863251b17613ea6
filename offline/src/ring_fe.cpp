// Curved-beam finite elements of the top ring (ring_fe.hpp for the model and conventions).
#include "ringguard/offline/ring_fe.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ringguard::offline {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Gauss–Legendre rule on [−1, 1] by Newton on P_n. The element integrands are trigonometric
// polynomials of degree ≤ 2 in the arc angle over at most 2π/kMinRingNodes, so 8 points are
// exact to rounding (of long double, in which the element is built; see arc_element).
constexpr int kGaussPoints = 8;
template <typename T>
struct GaussRule {
  std::array<T, kGaussPoints> x{}, w{};
};
template <typename T>
GaussRule<T> gauss_legendre() {
  GaussRule<T> r;
  constexpr int n = kGaussPoints;
  for (int i = 0; i < n; ++i) {
    T x = std::cos(std::numbers::pi_v<T> * (i + T(0.75)) / (n + T(0.5)));
    T dp = 0;
    for (int it = 0; it < 100; ++it) {
      T p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const T p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const T dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 8 * std::numeric_limits<T>::epsilon()) break;
    }
    r.x[i] = x;
    r.w[i] = 2 / ((1 - x * x) * dp * dp);
  }
  return r;
}

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("RingFe: " + what); }

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

void require_positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0.0)
    bad(std::string(name) + " = " + num(v) + ", must be finite and > 0");
}

void validate(const RingSection& s) {
  require_positive(s.mean_radius_m, "mean_radius_m");
  require_positive(s.axial_width_m, "axial_width_m");
  require_positive(s.radial_thickness_m, "radial_thickness_m");
  require_positive(s.youngs_modulus_Pa, "youngs_modulus_Pa");
  if (s.mean_radius_m <= 0.5 * s.radial_thickness_m) {
    bad("mean_radius_m = " + num(s.mean_radius_m) +
        " must exceed radial_thickness_m/2 = " + num(0.5 * s.radial_thickness_m));
  }
  if (!std::isfinite(s.poisson_ratio) || s.poisson_ratio <= -1.0 || s.poisson_ratio > 0.5) {
    bad("poisson_ratio = " + num(s.poisson_ratio) + ", accepted (-1, 0.5]");
  }
}

// 6×6 stiffness of one circular-arc element of opening beta, in the nodal polar frames
// (u_r, u_t, θ) at its ends. Flexibility method: end A clamped, forces P_B = (F_x, F_y, M_z)
// at end B; the section at arc angle t carries, to hold the B side, the moment
// M = M_z + (x_B − x)F_y − (y_B − y)F_x, the axial force F·τ and the shear force F·n, so
//   F_BB = ∫ (g_M g_Mᵀ/EI + g_N g_Nᵀ/EA + g_V g_Vᵀ/κGA) R dt,
// K_BB = F_BB⁻¹, and with the rigid transfer H (P_A = −H P_B) the element is
//   [H K Hᵀ, −H K; −K Hᵀ, K].
template <typename T>
Eigen::Matrix<T, 6, 6> arc_element(T radius, T beta, T ei, T ea, T kga) {
  using Mat3 = Eigen::Matrix<T, 3, 3>;
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  using Mat6 = Eigen::Matrix<T, 6, 6>;
  const GaussRule<T> g = gauss_legendre<T>();
  const T xb = radius * std::cos(beta), yb = radius * std::sin(beta);
  Mat3 flex = Mat3::Zero();
  for (int q = 0; q < kGaussPoints; ++q) {
    const T t = beta * (1 + g.x[q]) / 2;
    const T wq = beta * g.w[q] * radius / 2;  // ds = R dt
    const T c = std::cos(t), s = std::sin(t);
    const Vec3 gm(-(yb - radius * s), xb - radius * c, T(1));
    const Vec3 gn(-s, c, T(0));
    const Vec3 gv(c, s, T(0));
    flex += wq * (gm * gm.transpose() / ei + gn * gn.transpose() / ea);
    if (kga > 0) flex += wq * (gv * gv.transpose() / kga);
  }
  const Mat3 kbb = flex.inverse();
  Mat3 h = Mat3::Identity();
  h(2, 0) = -yb;
  h(2, 1) = xb - radius;
  Mat6 ke;
  ke.template block<3, 3>(0, 0) = h * kbb * h.transpose();
  ke.template block<3, 3>(0, 3) = -h * kbb;
  ke.template block<3, 3>(3, 0) = -kbb * h.transpose();
  ke.template block<3, 3>(3, 3) = kbb;
  // Cartesian (u_x, u_y) = rot(φ) (u_r, u_t) at A (φ = 0) and B (φ = beta).
  Mat6 tr = Mat6::Identity();
  tr(3, 3) = std::cos(beta);
  tr(3, 4) = -std::sin(beta);
  tr(4, 3) = std::sin(beta);
  tr(4, 4) = std::cos(beta);
  const Mat6 kp = tr.transpose() * ke * tr;
  return (kp + kp.transpose()) / 2;
}

}  // namespace

RingSection RingSection::for_bore(double bore_m, double axial_width_m, double radial_thickness_m,
                                  double youngs_modulus_Pa, double poisson_ratio) noexcept {
  return RingSection{0.5 * bore_m - 0.5 * radial_thickness_m, axial_width_m, radial_thickness_m,
                     youngs_modulus_Pa, poisson_ratio};
}
double RingSection::face_radius_m() const noexcept {
  return mean_radius_m + 0.5 * radial_thickness_m;
}
double RingSection::area_m2() const noexcept { return axial_width_m * radial_thickness_m; }
double RingSection::second_moment_m4() const noexcept {
  return axial_width_m * radial_thickness_m * radial_thickness_m * radial_thickness_m / 12.0;
}
double RingSection::shear_modulus_Pa() const noexcept {
  return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio));
}

const char* to_string(DryFitStatus s) noexcept {
  switch (s) {
    case DryFitStatus::kConverged:
      return "converged";
    case DryFitStatus::kMaxIterations:
      return "max_iterations";
    case DryFitStatus::kNoEquilibrium:
      return "no_equilibrium";
    case DryFitStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

RingFe::RingFe(const RingSection& s, int nodes, const RingFeOptions& options)
    : section_(s), options_(options), n_(nodes) {
  validate(s);
  if (nodes < kMinRingNodes || nodes > kMaxRingNodes) {
    bad("nodes = " + std::to_string(nodes) + ", accepted " + std::to_string(kMinRingNodes) + " … " +
        std::to_string(kMaxRingNodes));
  }
  const bool split = options.topology == RingTopology::kSplitAtAntiThrust;
  if (split && nodes % 2 == 0) {
    bad("nodes = " + std::to_string(nodes) +
        " must be odd for RingTopology::kSplitAtAntiThrust (the gap at φ = π falls midway "
        "between nodes (N−1)/2 and (N+1)/2)");
  }
  if (options.topology != RingTopology::kSplitAtAntiThrust &&
      options.topology != RingTopology::kClosed) {
    bad("unknown topology " + std::to_string(static_cast<int>(options.topology)));
  }

  const int n = nodes;
  const double ei = s.youngs_modulus_Pa * s.second_moment_m4();
  const double ea = s.youngs_modulus_Pa * s.area_m2();
  const double kga = options.shear_deformation
                         ? kRectangleShearCoefficient * s.shear_modulus_Pa() * s.area_m2()
                         : 0.0;
  // Rotational symmetry: every element is the same in its nodal polar frames.
  using Ld = long double;
  const Eigen::Matrix<Ld, 6, 6> ke_ld =
      arc_element<Ld>(s.mean_radius_m, 2 * std::numbers::pi_v<Ld> / n, ei, ea, kga);
  const Eigen::Matrix<double, 6, 6> ke = ke_ld.cast<double>();

  const int dof = 3 * n;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(dof, dof);
  const int gap_element = (n - 1) / 2;  // joins the tips (N−1)/2 and (N+1)/2 when closed
  for (int e = 0; e < n; ++e) {
    if (split && e == gap_element) continue;
    const int a = e, b = (e + 1) % n;
    const std::array<int, 6> map{3 * a, 3 * a + 1, 3 * a + 2, 3 * b, 3 * b + 1, 3 * b + 2};
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) k(map[i], map[j]) += ke(i, j);
    }
  }

  // Node 0 clamped (a statically determinate support: for self-equilibrated loads its
  // reaction is zero, so the clamped response is a response of the free ring).
  const int red = dof - 3;
  const Eigen::LLT<Eigen::MatrixXd> llt(k.bottomRightCorner(red, red));
  if (llt.info() != Eigen::Success) {
    throw std::logic_error("RingFe: the clamped ring stiffness is not positive definite");
  }
  // Unit radial forces at nodes 1 … N−1 (node 0's load goes straight into the support), and
  // the uniform unit load for the tip separation.
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(red, n);
  for (int j = 1; j < n; ++j) {
    rhs(3 * j - 3, j - 1) = 1.0;
    rhs(3 * j - 3, n - 1) = 1.0;
  }
  // One step of mixed-precision iterative refinement: the residual of the double solve is
  // summed element by element (O(N²)) with the long-double element. The double solve alone
  // loses ε·cond(K) ≈ 1e-10 of C (in a thin ring the membrane stiffness EA/ℓ exceeds that of
  // the bending modes that govern C by ~1e5), enough to break the closed ring's rotational
  // invariance at 1e-10 and, amplified by a contact system's conditioning (~1e4), the
  // symmetry of a dry fit's loads at ~2e-9 of F_R. After the step C is exact to ~1e-13 (a
  // second step changes it by ~1e-15). Where long double is double (MSVC) it gains nothing.
  Eigen::MatrixXd x = llt.solve(rhs);
  {
    Eigen::Matrix<Ld, Eigen::Dynamic, Eigen::Dynamic> residual = rhs.cast<Ld>();
    for (int e = 0; e < n; ++e) {
      if (split && e == gap_element) continue;
      const int a = e, b = (e + 1) % n;
      // Reduced indices (node 0's DOFs, clamped, are −1).
      const std::array<int, 6> map{3 * a - 3, 3 * a - 2, 3 * a - 1,
                                   3 * b - 3, 3 * b - 2, 3 * b - 1};
      for (int col = 0; col < n; ++col) {
        std::array<Ld, 6> xe{};
        for (int j = 0; j < 6; ++j) xe[j] = map[j] >= 0 ? Ld(x(map[j], col)) : Ld(0);
        for (int i = 0; i < 6; ++i) {
          if (map[i] < 0) continue;
          Ld kx = 0;
          for (int j = 0; j < 6; ++j) kx += ke_ld(i, j) * xe[j];
          residual(map[i], col) -= kx;
        }
      }
    }
    x += llt.solve(residual.cast<double>());
  }

  const double load_length = node_load_length_m();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, n);  // radial flexibility, clamped (m/N)
  for (int j = 1; j < n; ++j) {
    for (int i = 1; i < n; ++i) g(i, j) = x(3 * i - 3, j - 1);
  }
  basis_.resize(n, 2);
  for (int j = 0; j < n; ++j) {
    basis_(j, 0) = std::cos(node_angle_rad(j));
    basis_(j, 1) = std::sin(node_angle_rad(j));
  }
  const Eigen::MatrixXd p = Eigen::MatrixXd::Identity(n, n) -
                            basis_ * (basis_.transpose() * basis_).inverse() * basis_.transpose();
  compliance_ = load_length * (p * g * p);
  compliance_ = 0.5 * (compliance_ + compliance_.transpose()).eval();
  compliance_times_one_ = compliance_ * Eigen::VectorXd::Ones(n);

  if (split) {
    // Tip separation growth under a uniform outward unit load (w = 1 N/m, last column of x).
    // The uniform load is self-equilibrated, so the clamp supplies exactly node 0's share
    // and the clamped response is the free ring's; the separation ignores rigid motion.
    const int ta = (n - 1) / 2, tb = (n + 1) / 2;
    auto cart = [&](int j, double ur, double ut) {
      const double c = std::cos(node_angle_rad(j)), sn = std::sin(node_angle_rad(j));
      return Eigen::Vector2d(ur * c - ut * sn, ur * sn + ut * c);
    };
    const Eigen::Vector2d ua = cart(ta, x(3 * ta - 3, n - 1), x(3 * ta - 2, n - 1));
    const Eigen::Vector2d ub = cart(tb, x(3 * tb - 3, n - 1), x(3 * tb - 2, n - 1));
    const Eigen::Vector2d chord = cart(ta, s.mean_radius_m, 0.0) - cart(tb, s.mean_radius_m, 0.0);
    gap_change_per_load_m_ = load_length * (ua - ub).dot(chord.normalized());
  } else {
    gap_change_per_load_m_ = kNaN;
  }
}

double RingFe::node_angle_rad(int j) const noexcept { return 2.0 * kPi * j / n_; }

double RingFe::node_load_length_m() const noexcept {
  return 2.0 * kPi * section_.face_radius_m() / n_;
}

Eigen::VectorXd RingFe::free_shape_for_uniform_pressure(double elastic_pressure_Pa) const {
  if (!std::isfinite(elastic_pressure_Pa) || elastic_pressure_Pa < 0.0) {
    bad("elastic_pressure_Pa = " + num(elastic_pressure_Pa) + ", must be finite and ≥ 0");
  }
  // Closed into the round bore the ring carries c = p_e·b at every node and sits at h = 0:
  // 0 = r_free − R_b − C·(p_e·b·1) in the relation of the file comment.
  return elastic_pressure_Pa * section_.axial_width_m * compliance_times_one_;
}

double RingFe::free_gap_change_m(double elastic_pressure_Pa) const {
  if (!std::isfinite(elastic_pressure_Pa) || elastic_pressure_Pa < 0.0) {
    bad("elastic_pressure_Pa = " + num(elastic_pressure_Pa) + ", must be finite and ≥ 0");
  }
  return elastic_pressure_Pa * section_.axial_width_m * gap_change_per_load_m_;
}

double RingFe::elastic_pressure_from_tension(double tension_N, double axial_width_m,
                                             double bore_m) {
  if (!std::isfinite(tension_N) || tension_N < 0.0) {
    bad("tension_N = " + num(tension_N) + ", must be finite and ≥ 0");
  }
  require_positive(axial_width_m, "axial_width_m");
  require_positive(bore_m, "bore_m");
  return 2.0 * tension_N / (axial_width_m * bore_m);
}

double RingFe::elastic_pressure_from_free_gap(double gap_m, const RingSection& s, double bore_m) {
  if (!std::isfinite(gap_m) || gap_m < 0.0) {
    bad("gap_m = " + num(gap_m) + ", must be finite and ≥ 0");
  }
  require_positive(s.youngs_modulus_Pa, "youngs_modulus_Pa");
  require_positive(s.radial_thickness_m, "radial_thickness_m");
  require_positive(bore_m, "bore_m");
  if (bore_m <= s.radial_thickness_m) {
    bad("bore_m = " + num(bore_m) +
        " must exceed radial_thickness_m = " + num(s.radial_thickness_m));
  }
  const double k = bore_m / s.radial_thickness_m - 1.0;  // 2R/a
  return s.youngs_modulus_Pa * gap_m / (9.0 * kPi / 4.0 * bore_m * k * k * k);
}

RingFe::DryFit RingFe::dry_fit(const Eigen::VectorXd& bore_deviation_m, double elastic_pressure_Pa,
                               double back_pressure_Pa) const {
  const int n = n_;
  DryFit out;
  out.clearance_m = Eigen::VectorXd::Constant(n, kNaN);
  out.contact_load_N_per_m = Eigen::VectorXd::Constant(n, kNaN);
  out.translation_m.setConstant(kNaN);
  out.max_force_imbalance_N = kNaN;
  const double f_r = (elastic_pressure_Pa + back_pressure_Pa) * section_.axial_width_m;
  if (bore_deviation_m.size() != n || !bore_deviation_m.allFinite() ||
      !std::isfinite(elastic_pressure_Pa) || !std::isfinite(back_pressure_Pa) ||
      elastic_pressure_Pa < 0.0 || !(f_r > 0.0)) {
    out.status = DryFitStatus::kInvalidInput;
    return out;
  }

  // h = q + C·c − E·T with q = d − C·F_R, the clearance of the unloaded ring at T = 0; the
  // sign of T is the header's (a translation along e_r,j closes the clearance at node j).
  const Eigen::MatrixXd& cm = compliance_;
  const Eigen::VectorXd q = bore_deviation_m - f_r * compliance_times_one_;
  const Eigen::VectorXd f_applied = Eigen::VectorXd::Constant(n, f_r);
  const Eigen::Vector2d e_rhs = basis_.transpose() * f_applied;  // ≈ 0 for a uniform load
  const double tol_load = 1e-12 * f_r;
  const double length_scale = std::max(bore_deviation_m.cwiseAbs().maxCoeff(),
                                       f_r * compliance_times_one_.cwiseAbs().maxCoeff());
  const double tol_h = 1e-10 * std::max(length_scale, 1e-15);
  const Eigen::Matrix2d ete = basis_.transpose() * basis_;
  auto finish = [&](const Eigen::VectorXd& c, const Eigen::Vector2d& t,
                    const std::vector<bool>& touching, int iterations, DryFitStatus status) {
    Eigen::VectorXd h = q + cm * c - basis_ * t;
    const bool ok = status == DryFitStatus::kConverged;
    for (int j = 0; j < n; ++j) {
      if (touching[static_cast<std::size_t>(j)]) {
        h(j) = 0.0;  // |h_j| ≤ rounding there: the contact system made it 0
      } else if (ok && h(j) < 0.0) {
        h(j) = 0.0;  // within tol_h (the optimality test admitted it)
      }
    }
    out.clearance_m = h;
    out.contact_load_N_per_m = c;
    out.translation_m = t;
    out.iterations = iterations;
    out.status = status;
    out.converged = ok;
    out.max_force_imbalance_N =
        (basis_.transpose() * (f_applied - c)).norm() * node_load_length_m();
    return out;
  };
  // The centring translation (no n = 1 content in h): the ring's T when it carries no load.
  const Eigen::Vector2d t_centre = ete.ldlt().solve(basis_.transpose() * q);
  const bool balance_without_load = e_rhs.norm() <= tol_load * n;

  // Floating ring (a closed ring in a bore grown by more than its breathing under F_R): c = 0
  // is feasible (F_R has no net force) and the centred ring penetrates nowhere, so c = 0 is
  // the QP's unique solution; T is not unique and the centring one is reported.
  if (balance_without_load && (q - basis_ * t_centre).minCoeff() >= -tol_h) {
    return finish(Eigen::VectorXd::Zero(n), t_centre, std::vector<bool>(n, false), 0,
                  DryFitStatus::kConverged);
  }

  // Primal active-set method (Nocedal & Wright, Algorithm 16.3) on the touching set F,
  // started from the feasible round-bore state c = F_R, all touching. The translation
  // unknowns are scaled by σ (the mean compliance) so the contact system is balanced:
  //   [C_FF    −σE_F] [c_F ]   [−q_F ]
  //   [−σE_Fᵀ  0    ] [T/σ ] = [−σ·e ]
  const double sigma = cm.diagonal().mean();
  Eigen::VectorXd c = f_applied;
  std::vector<bool> touching(static_cast<std::size_t>(n), true);
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  const int max_iterations = 4 * n + 10;
  std::vector<int> free_set;
  free_set.reserve(static_cast<std::size_t>(n));
  for (int it = 1; it <= max_iterations; ++it) {
    free_set.clear();
    for (int j = 0; j < n; ++j) {
      if (touching[static_cast<std::size_t>(j)]) free_set.push_back(j);
    }
    const int m = static_cast<int>(free_set.size());
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(m + 2, m + 2);
    Eigen::VectorXd rhs(m + 2);
    for (int a = 0; a < m; ++a) {
      const int ja = free_set[static_cast<std::size_t>(a)];
      for (int b = 0; b < m; ++b) kkt(a, b) = cm(ja, free_set[static_cast<std::size_t>(b)]);
      kkt(a, m) = kkt(m, a) = -sigma * basis_(ja, 0);
      kkt(a, m + 1) = kkt(m + 1, a) = -sigma * basis_(ja, 1);
      rhs(a) = -q(ja);
    }
    rhs(m) = -sigma * e_rhs(0);
    rhs(m + 1) = -sigma * e_rhs(1);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (m < 2 || !lu.isInvertible()) {
      // Fewer than two independent contacts cannot fix T; the only load such a set carries
      // in force balance is none, i.e. the ring floats — and the centred float was ruled
      // out above, so no equilibrium is left to report.
      out.iterations = it;
      out.status = DryFitStatus::kNoEquilibrium;
      return out;
    }
    Eigen::VectorXd sol = lu.solve(rhs);
    // One step of iterative refinement (working precision): the contact system is
    // ill-conditioned (cond ≈ 1e4: C_FF's spectrum spans the modal compliances c_2 … c_{N/2}),
    // and the step removes the pivoting's excess backward error — a symmetric bore's loads
    // come out symmetric to ~1e-10 of F_R instead of ~4e-10.
    sol += lu.solve(rhs - kkt * sol);
    // Step towards the touching set's solution, stopping at the first load that reaches 0.
    double alpha = 1.0;
    int blocking = -1;
    for (int a = 0; a < m; ++a) {
      const int ja = free_set[static_cast<std::size_t>(a)];
      const double step = sol(a) - c(ja);
      if (sol(a) < -tol_load && step < 0.0) {
        const double ratio = c(ja) / -step;
        if (ratio < alpha) {
          alpha = ratio;
          blocking = ja;
        }
      }
    }
    for (int a = 0; a < m; ++a) {
      const int ja = free_set[static_cast<std::size_t>(a)];
      c(ja) = blocking >= 0 ? c(ja) + alpha * (sol(a) - c(ja)) : std::max(sol(a), 0.0);
    }
    t = sigma * Eigen::Vector2d(sol(m), sol(m + 1));
    if (blocking >= 0) {
      c(blocking) = 0.0;
      touching[static_cast<std::size_t>(blocking)] = false;
      continue;
    }
    // At the touching set's optimum: the off nodes' clearances are the multipliers of c ≥ 0;
    // the most penetrating node rejoins, or all are ≥ 0 and the KKT conditions hold.
    const Eigen::VectorXd h = q + cm * c - basis_ * t;
    int worst = -1;
    double worst_h = -tol_h;
    for (int j = 0; j < n; ++j) {
      if (!touching[static_cast<std::size_t>(j)] && h(j) < worst_h) {
        worst_h = h(j);
        worst = j;
      }
    }
    if (worst < 0) return finish(c, t, touching, it, DryFitStatus::kConverged);
    touching[static_cast<std::size_t>(worst)] = true;
  }
  return finish(c, t, touching, max_iterations, DryFitStatus::kMaxIterations);
}

}  // namespace ringguard::offline
