// Model reduction of the cylinder heat conduction: see thermal_rom.hpp for the method.
#include "ringguard/offline/thermal_rom.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

namespace ringguard::offline {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kAngleSlack_rad = 1e-9;  // nodes this close below a zone edge count above it
constexpr double kAmbientScale_K = 10.0;  // typical film-temperature offset, for balancing
constexpr int kAmbientInputs = 4;

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Position of angle θ in [θ0, θ0 + span) split into n columns: the column, or −1 outside.
int angle_column(double theta_rad, double theta0_rad, double span_rad, int n) {
  double rel = std::fmod(theta_rad - theta0_rad + kAngleSlack_rad, kTwoPi);
  if (rel < 0.0) rel += kTwoPi;
  rel -= kAngleSlack_rad;
  if (rel >= span_rad - kAngleSlack_rad) return -1;
  const int c = static_cast<int>(std::floor((rel + kAngleSlack_rad) / (span_rad / n)));
  return std::clamp(c, 0, n - 1);
}

// Row of z in [z_lo, z_hi] split into n rows (last closed), or −1 outside.
int axial_row(double z_m, double z_lo, double z_hi, int n) {
  const double slack = 1e-12 * std::max(1.0, std::abs(z_hi - z_lo));
  if (z_m < z_lo - slack || z_m > z_hi + slack) return -1;
  const int j = static_cast<int>(std::floor((z_m - z_lo) / ((z_hi - z_lo) / n) + 1e-9));
  return std::clamp(j, 0, n - 1);
}

// Tributary area of surface node row j_z on the layer of radius r (m²): exact ∫N dA.
double tributary_area_m2(const CylinderThermalFe& fe, int j_z, double radius_m) {
  const auto& g = fe.geometry();
  const double dz = g.length_m / g.n_z;
  const double dz_trib = (j_z == 0 || j_z == g.n_z) ? 0.5 * dz : dz;
  return radius_m * (kTwoPi / g.n_theta) * dz_trib;
}

void validate_options(const ThermalRomOptions& o) {
  const auto finite_pos = [](double v, const char* name, const char* unit) {
    if (!std::isfinite(v) || v <= 0.0) {
      fail(std::string("thermal_rom: ") + name + " = " + num(v) + " must be finite and > 0" + unit);
    }
  };
  finite_pos(o.reference_temp_K, "reference_temp_K", " (K)");
  finite_pos(o.step_s, "step_s", " (s)");
  finite_pos(o.error_target, "error_target", "");
  finite_pos(o.error_window_s, "error_window_s", " (s)");
  finite_pos(o.krylov_tolerance, "krylov_tolerance", "");
  finite_pos(o.flux_scale_W_per_m2, "flux_scale_W_per_m2", " (W/m^2)");
  finite_pos(o.transform_spacing_K, "transform_spacing_K", " (K)");
  finite_pos(o.stress_drop_tolerance, "stress_drop_tolerance", "");
  finite_pos(o.camera_sigma_K, "camera_sigma_K", " (K)");
  finite_pos(o.flux_sigma_W_per_m2, "flux_sigma_W_per_m2", " (W/m^2)");
  finite_pos(o.flux_correlation_s, "flux_correlation_s", " (s)");
  if (!std::isfinite(o.level_sigma_K_per_sqrt_s) || o.level_sigma_K_per_sqrt_s < 0.0) {
    fail("thermal_rom: level_sigma_K_per_sqrt_s = " + num(o.level_sigma_K_per_sqrt_s) +
         " must be finite and >= 0 (K/sqrt(s))");
  }
  if (!std::isfinite(o.transform_exponent) || o.transform_exponent < 0.0 ||
      o.transform_exponent > 1.0) {
    fail("thermal_rom: transform_exponent = " + num(o.transform_exponent) + "; accepted: 0 .. 1");
  }
  if (!std::isfinite(o.transform_min_K) || !std::isfinite(o.transform_max_K) ||
      o.transform_min_K <= 0.0 || !(o.transform_min_K < o.reference_temp_K) ||
      !(o.reference_temp_K < o.transform_max_K)) {
    fail("thermal_rom: transform range [" + num(o.transform_min_K) + ", " + num(o.transform_max_K) +
         "] K must be finite, > 0 and contain reference_temp_K = " + num(o.reference_temp_K));
  }
  if (o.camera_period_steps < 1) {
    fail("thermal_rom: camera_period_steps = " + std::to_string(o.camera_period_steps) +
         " must be >= 1");
  }
  for (std::size_t i = 0; i < o.candidate_orders.size(); ++i) {
    if (o.candidate_orders[i] < 1 ||
        (i > 0 && o.candidate_orders[i] <= o.candidate_orders[i - 1])) {
      fail("thermal_rom: candidate_orders[" + std::to_string(i) +
           "] = " + std::to_string(o.candidate_orders[i]) + " must be >= 1 and ascending");
    }
  }
  for (std::size_t i = 0; i < o.krylov_shifts_per_s.size(); ++i) {
    const double sh = o.krylov_shifts_per_s[i];
    if (!std::isfinite(sh) || sh < 0.0) {
      fail("thermal_rom: krylov_shifts_per_s[" + std::to_string(i) + "] = " + num(sh) +
           " must be finite and >= 0 (1/s)");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The FE system at T_ref: C (lumped, diagonal), K + H, inputs B = [zone loads, ambient loads].
struct Prepared {
  ThermalLinearSystem sys;
  SparseMatrix k_total;
  Eigen::VectorXd capacity;
  Eigen::MatrixXd load;  // N × (zones + 4)
  std::vector<int> zone_of_node;
};

Prepared prepare(const CylinderThermalFe& fe, const BoreZoneLayout& zones,
                 const ThermalRomOptions& o) {
  validate_options(o);
  Prepared p;
  p.zone_of_node = bore_zone_map(fe, zones);
  const int n_grid = zones.n_theta * zones.n_z;
  const int n_zones = zone_input_count(zones);
  p.sys = fe.linearise(o.reference_temp_K, p.zone_of_node, n_grid);
  const int n = fe.node_count();
  if (n_zones > n_grid) {
    // The pattern's load ∫ q N dA, normalised, by the FE's own face quadrature: the
    // linearisation of a copy whose bore flux is the pattern.
    const double scale = pattern_scale_W_per_m2(zones);
    ThermalBcs b = fe.bcs();
    b.inner.flux_node_W_per_m2 = zones.pattern_W_per_m2;
    for (double& q : b.inner.flux_node_W_per_m2) q /= scale;
    CylinderThermalFe copy = fe;
    copy.set_bcs(std::move(b));
    const std::vector<int> no_zones(p.zone_of_node.size(), -1);
    const ThermalLinearSystem ps = copy.linearise(o.reference_temp_K, no_zones, 0);
    Eigen::MatrixXd loads(n, n_zones);
    loads << p.sys.zone_flux_load_m2, ps.flux_load_W;
    p.sys.zone_flux_load_m2 = loads;
    p.sys.zone_area_m2 = loads.colwise().sum().transpose();
  }
  const SparseMatrix& c = p.sys.capacity_J_per_K;
  if (c.nonZeros() != n) {
    fail(
        "thermal_rom: the capacity matrix must be lumped (ThermalSolverOptions::capacity = "
        "kLumped); the consistent matrix has " +
        std::to_string(c.nonZeros()) + " non-zeros");
  }
  if (p.sys.convection_W_per_K.nonZeros() == 0) {
    fail("thermal_rom: every surface is adiabatic (h = 0): the model has no steady state");
  }
  p.capacity = c.diagonal();
  p.k_total = p.sys.conduction_W_per_K + p.sys.convection_W_per_K;
  p.load.resize(n, n_zones + kAmbientInputs);
  p.load.leftCols(n_zones) = p.sys.zone_flux_load_m2;
  p.load.rightCols(kAmbientInputs) = p.sys.ambient_load_W_per_K;
  return p;
}

// A diagonal model z' = −μ ∘ z + Ψᵀ B u with field V − T_ref = Ψ z, Ψ C-orthonormal.
struct DiagonalModel {
  Eigen::VectorXd mu;   // rates (1/s), ascending, > 0
  Eigen::MatrixXd psi;  // N × n
};

DiagonalModel diagonalise(const Eigen::MatrixXd& v_weighted, const Prepared& p) {
  // v_weighted: C^½ V with orthonormal columns; Galerkin on C^-½ (K + H) C^-½.
  const Eigen::VectorXd c_inv_sqrt = p.capacity.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd v = c_inv_sqrt.asDiagonal() * v_weighted;
  const Eigen::MatrixXd kr = v.transpose() * (p.k_total * v);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (kr + kr.transpose()));
  if (es.info() != Eigen::Success) throw std::runtime_error("thermal_rom: eigensolver failed");
  if (!(es.eigenvalues()[0] > 0.0)) {
    throw std::runtime_error("thermal_rom: non-positive rate " + num(es.eigenvalues()[0]) +
                             " 1/s in the intermediate model");
  }
  return DiagonalModel{es.eigenvalues(), v * es.eigenvectors()};
}

// The intermediate model: the full system (small meshes) or the multi-shift Krylov space.
DiagonalModel intermediate_model(const Prepared& p, const ThermalRomOptions& o) {
  const Eigen::Index n = p.capacity.size();
  if (n <= o.full_node_limit) {
    return diagonalise(Eigen::MatrixXd::Identity(n, n), p);
  }
  std::vector<double> shifts{0.0};
  for (double s : o.krylov_shifts_per_s) {
    if (s > 0.0 && std::find(shifts.begin(), shifts.end(), s) == shifts.end()) shifts.push_back(s);
  }
  const Eigen::VectorXd c_sqrt = p.capacity.cwiseSqrt();
  Eigen::MatrixXd q(n, 0);
  for (double s : shifts) {
    SparseMatrix a = p.k_total;
    for (Eigen::Index i = 0; i < n; ++i) a.coeffRef(i, i) += s * p.capacity[i];
    Eigen::SimplicialLDLT<SparseMatrix> ldlt(a);
    if (ldlt.info() != Eigen::Success) {
      throw std::runtime_error("thermal_rom: K + sC not SPD at s = " + num(s));
    }
    Eigen::MatrixXd w = c_sqrt.asDiagonal() * Eigen::MatrixXd(ldlt.solve(p.load));
    for (Eigen::Index j = 0; j < w.cols(); ++j) {
      const double nj = w.col(j).norm();
      if (nj > 0.0) w.col(j) /= nj;
    }
    for (int pass = 0; pass < 2; ++pass) w -= q * (q.transpose() * w);  // Gram–Schmidt ×2
    Eigen::BDCSVD<Eigen::MatrixXd> svd(w, Eigen::ComputeThinU);
    int keep = 0;
    while (keep < svd.singularValues().size() && svd.singularValues()[keep] > o.krylov_tolerance) {
      ++keep;
    }
    if (keep == 0) continue;
    Eigen::MatrixXd grown(n, q.cols() + keep);
    grown << q, svd.matrixU().leftCols(keep);
    q.swap(grown);
  }
  // One more orthogonalisation pass of the whole basis (round-off of the block appends).
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(q);
  const Eigen::MatrixXd qo = qr.householderQ() * Eigen::MatrixXd::Identity(n, q.cols());
  return diagonalise(qo, p);
}

// Square-root factor of a PSD matrix, dropping directions below 1e-15 of the largest.
Eigen::MatrixXd psd_factor(const Eigen::MatrixXd& w) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (w + w.transpose()));
  const Eigen::VectorXd& e = es.eigenvalues();
  const double top = e.maxCoeff();
  int first = 0;
  while (first < e.size() && !(e[first] > 1e-15 * top)) ++first;
  const int k = static_cast<int>(e.size()) - first;
  return es.eigenvectors().rightCols(k) * e.tail(k).cwiseSqrt().asDiagonal();
}

// Square-root balanced truncation of a diagonal model, all orders at once.
struct Balancing {
  Eigen::MatrixXd right;  // L_c V Σ^-½ (n × k): columns of T
  Eigen::MatrixXd left;   // Σ^-½ Uᵀ L_oᵀ (k × n): rows of T⁻¹
  Eigen::VectorXd hsv;    // Hankel singular values, descending
};

Balancing balance(const Eigen::VectorXd& mu, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c) {
  const Eigen::Index n = mu.size();
  const Eigen::MatrixXd bb = b * b.transpose(), cc = c.transpose() * c;
  Eigen::MatrixXd wc(n, n), wo(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const double d = mu[i] + mu[j];
      wc(i, j) = bb(i, j) / d;
      wo(i, j) = cc(i, j) / d;
    }
  }
  const Eigen::MatrixXd lc = psd_factor(wc), lo = psd_factor(wo);
  Eigen::BDCSVD<Eigen::MatrixXd> svd(lo.transpose() * lc,
                                     Eigen::ComputeThinU | Eigen::ComputeThinV);
  Balancing bal;
  bal.hsv = svd.singularValues();
  int k = 0;
  while (k < bal.hsv.size() && bal.hsv[k] > 1e-14 * bal.hsv[0]) ++k;
  bal.hsv.conservativeResize(k);
  const Eigen::VectorXd s = bal.hsv.cwiseSqrt().cwiseInverse();
  bal.right = lc * svd.matrixV().leftCols(k) * s.asDiagonal();
  bal.left = s.asDiagonal() * svd.matrixU().leftCols(k).transpose() * lo.transpose();
  return bal;
}

// A reduced continuous model in coordinates z with the field V − T_ref = Ψ·field·z.
struct Reduced {
  Eigen::MatrixXd a;       // r × r
  Eigen::MatrixXd b;       // r × n_in
  Eigen::MatrixXd field;   // n_int × r: intermediate coordinates of each z direction
  double steady_error{0};  // max |Ψ field X_r − X₀| / max |X₀| over the node outputs
};

Reduced reduce(const DiagonalModel& im, const Eigen::MatrixXd& im_input, const Balancing& bal,
               int r, const Eigen::MatrixXd& out_rows) {
  Reduced red;
  const Eigen::MatrixXd x0 = im.mu.cwiseInverse().asDiagonal() * im_input;  // exact steady
  if (r == 0) {
    red.a = Eigen::MatrixXd((-im.mu).asDiagonal());
    red.b = im_input;
    red.field = Eigen::MatrixXd::Identity(im.mu.size(), im.mu.size());
    return red;
  }
  const Eigen::MatrixXd t = bal.right.leftCols(r), ti = bal.left.topRows(r);
  red.a = -ti * im.mu.asDiagonal() * t;
  red.b = ti * im_input;
  const Eigen::MatrixXd xr = -red.a.partialPivLu().solve(red.b);
  // Steady-state fix of the field basis, Ψ' = Ψ + E with E X_r = X₀ − T X_r (exact when
  // X_r has full column rank, else least squares). Of all such E the one with the least
  // transient energy: z(t) of a white input has covariance ∝ the reduced Gramian Σ_r
  // (diagonal in balanced coordinates), so minimise ‖E Σ_r^½‖_F:
  // E = Δ (X_rᵀ Σ_r⁻¹ X_r)⁺ X_rᵀ Σ_r⁻¹. (The plain minimum-norm E = Δ X_r⁺ puts the
  // correction into strongly excited directions and spoiled mid-range orders ten-fold.)
  const Eigen::VectorXd sigma_inv = bal.hsv.head(r).cwiseInverse();
  const Eigen::MatrixXd xs = sigma_inv.asDiagonal() * xr;  // Σ⁻¹ X_r
  const Eigen::MatrixXd gram = xr.transpose() * xs;        // X_rᵀ Σ⁻¹ X_r
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(gram);
  cod.setThreshold(1e-13);
  red.field = t + (x0 - t * xr) * cod.solve(xs.transpose());
  const Eigen::MatrixXd y0 = out_rows * x0;
  const double peak = y0.cwiseAbs().maxCoeff();
  red.steady_error =
      peak > 0.0 ? (out_rows * red.field * xr - y0).cwiseAbs().maxCoeff() / peak : 0.0;
  return red;
}

// Step responses ∫₀ᵗ e^(As) ds B at the given times, mapped by `rows` (stacked by time).
Eigen::MatrixXd step_responses(const Eigen::MatrixXd& rows, const Eigen::MatrixXd& a,
                               const Eigen::MatrixXd& b, const std::vector<double>& times) {
  const Eigen::Index n_out = rows.rows();
  Eigen::MatrixXd y(static_cast<Eigen::Index>(times.size()) * n_out, b.cols());
  Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  if (es.info() != Eigen::Success) throw std::runtime_error("thermal_rom: eigensolver failed");
  const Eigen::MatrixXcd v = es.eigenvectors();
  const Eigen::VectorXcd d = es.eigenvalues();
  const Eigen::MatrixXcd left = rows.cast<std::complex<double>>() * v;
  const Eigen::MatrixXcd right = v.partialPivLu().solve(b.cast<std::complex<double>>());
  for (std::size_t k = 0; k < times.size(); ++k) {
    Eigen::VectorXcd g(d.size());
    for (Eigen::Index j = 0; j < d.size(); ++j) g[j] = (std::exp(d[j] * times[k]) - 1.0) / d[j];
    y.middleRows(static_cast<Eigen::Index>(k) * n_out, n_out) =
        (left * g.asDiagonal() * right).real();
  }
  return y;
}

// The same for the diagonal model z' = −μ ∘ z + B u.
Eigen::MatrixXd diagonal_step_responses(const Eigen::MatrixXd& rows, const Eigen::VectorXd& mu,
                                        const Eigen::MatrixXd& b,
                                        const std::vector<double>& times) {
  const Eigen::Index n_out = rows.rows();
  Eigen::MatrixXd y(static_cast<Eigen::Index>(times.size()) * n_out, b.cols());
  for (std::size_t k = 0; k < times.size(); ++k) {
    Eigen::VectorXd g(mu.size());
    for (Eigen::Index j = 0; j < mu.size(); ++j) g[j] = -std::expm1(-mu[j] * times[k]) / mu[j];
    y.middleRows(static_cast<Eigen::Index>(k) * n_out, n_out) = rows * (g.asDiagonal() * b);
  }
  return y;
}

// Error of the step responses y against y_ref (rows: outputs stacked by time block,
// columns: scaled inputs, the first n_zone the zone fluxes) as a fraction of a peak
// response, for a test that lasts t_w, worst over every t_w ≥ window_s on the time grid.
// Cases: each zone alone (against its own peak: a local hot spot), all zones together
// (against their peak: a ring heating the whole band) and each ambient input (against the
// all-zones peak: film temperatures are slow parameters, their error counts in kelvin
// against the heating the guard watches).
double step_error(const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_ref, Eigen::Index n_zone,
                  const std::vector<double>& times, double window_s) {
  const auto n_t = static_cast<Eigen::Index>(times.size());
  const Eigen::Index n_out = y.rows() / n_t;
  const Eigen::Index n_case = y.cols() + 1;  // inputs, then all zones together
  Eigen::MatrixXd err(n_t, n_case), peak(n_t, n_case);
  for (Eigen::Index k = 0; k < n_t; ++k) {
    const auto rows = Eigen::seqN(k * n_out, n_out);
    for (Eigen::Index i = 0; i < y.cols(); ++i) {
      err(k, i) = (y(rows, i) - y_ref(rows, i)).cwiseAbs().maxCoeff();
      peak(k, i) = y_ref(rows, i).cwiseAbs().maxCoeff();
    }
    const Eigen::VectorXd all = y(rows, Eigen::seqN(0, n_zone)).rowwise().sum();
    const Eigen::VectorXd all_ref = y_ref(rows, Eigen::seqN(0, n_zone)).rowwise().sum();
    err(k, n_case - 1) = (all - all_ref).cwiseAbs().maxCoeff();
    peak(k, n_case - 1) = all_ref.cwiseAbs().maxCoeff();
  }
  double worst = 0.0;
  Eigen::VectorXd e_run = Eigen::VectorXd::Zero(n_case), p_run = Eigen::VectorXd::Zero(n_case);
  for (Eigen::Index k = 0; k < n_t; ++k) {
    e_run = e_run.cwiseMax(err.row(k).transpose());
    p_run = p_run.cwiseMax(peak.row(k).transpose());
    if (times[static_cast<std::size_t>(k)] < window_s * (1.0 - 1e-12)) continue;
    for (Eigen::Index c = 0; c < n_case; ++c) {
      const double ref = (c >= n_zone && c < n_case - 1) ? p_run[n_case - 1] : p_run[c];
      if (ref > 0.0) worst = std::max(worst, e_run[c] / ref);
    }
  }
  return worst;
}

// Exact zero-order-hold discretisation over t: (e^(At), ∫₀ᵗ e^(As) ds B), Van Loan.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> zoh(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                                double t) {
  const Eigen::Index r = a.rows(), m = b.cols();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(r + m, r + m);
  aug.topLeftCorner(r, r) = a * t;
  aug.topRightCorner(r, m) = b * t;
  const Eigen::MatrixXd e = aug.exp();
  return {e.topLeftCorner(r, r), e.topRightCorner(r, m)};
}

// Tables of V(T) = T_ref + ∫_{T_ref}^{T} (k/k_ref)^p and of its inverse, on uniform grids.
void build_transform(const std::function<double(double)>& k, ThermalRom& rom,
                     const ThermalRomOptions& o) {
  const double t_ref = o.reference_temp_K, k_ref = rom.reference_conductivity_W_per_mK;
  const double p = o.transform_exponent;
  const auto weight = [&](double t) {
    const double kt = k(t);
    if (!std::isfinite(kt) || kt <= 0.0) {
      fail("thermal_rom: conductivity(" + num(t) + " K) = " + num(kt) + " must be finite and > 0");
    }
    return std::pow(kt / k_ref, p);
  };
  // ∫ over [a, b] by 4-point Gauss–Legendre on 8 sub-intervals: k is at most piecewise
  // linear between table points; a kink costs < 1e-9 K on the 0.25 K grid.
  const auto integral = [&](double a, double b) {
    static constexpr std::array<double, 4> x{-0.8611363115940526, -0.3399810435848563,
                                             0.3399810435848563, 0.8611363115940526};
    static constexpr std::array<double, 4> w{0.3478548451374538, 0.6521451548625461,
                                             0.6521451548625461, 0.3478548451374538};
    double s = 0.0;
    constexpr int kSub = 8;
    const double h = (b - a) / kSub;
    for (int i = 0; i < kSub; ++i) {
      const double c = a + (i + 0.5) * h;
      for (std::size_t q = 0; q < 4; ++q) s += w[q] * 0.5 * h * weight(c + 0.5 * h * x[q]);
    }
    return s;
  };
  const double dt = o.transform_spacing_K;
  const int n = static_cast<int>(std::ceil((o.transform_max_K - o.transform_min_K) / dt)) + 1;
  rom.transform_t0_K = o.transform_min_K;
  rom.transform_dt_K = dt;
  rom.transform_V_K.resize(n);
  double acc = 0.0;
  rom.transform_V_K[0] = 0.0;
  for (int i = 1; i < n; ++i) {
    acc += integral(o.transform_min_K + (i - 1) * dt, o.transform_min_K + i * dt);
    rom.transform_V_K[i] = acc;
  }
  rom.transform_V_K.array() += t_ref - integral(o.transform_min_K, t_ref);
  // Inverse: uniform in V over the same span, by inverting the piecewise-linear table; the
  // spacing is the smallest slope's, so no V step is coarser than a T step.
  const double v_lo = rom.transform_V_K[0], v_hi = rom.transform_V_K[n - 1];
  double min_slope = 1.0;
  for (int i = 1; i < n; ++i) {
    min_slope = std::min(min_slope, (rom.transform_V_K[i] - rom.transform_V_K[i - 1]) / dt);
  }
  const double dv = dt * min_slope;
  const int m = static_cast<int>(std::ceil((v_hi - v_lo) / dv)) + 1;
  rom.inverse_v0_K = v_lo;
  rom.inverse_dv_K = dv;
  rom.inverse_T_K.resize(m);
  int seg = 0;
  for (int j = 0; j < m; ++j) {
    const double v = v_lo + j * dv;
    while (seg < n - 2 && rom.transform_V_K[seg + 1] < v) ++seg;
    const double v0 = rom.transform_V_K[seg], v1 = rom.transform_V_K[seg + 1];
    rom.inverse_T_K[j] = o.transform_min_K + (seg + (v - v0) / (v1 - v0)) * dt;
  }
}

double table_lookup(double x0, double dx, const Eigen::VectorXd& table, double x) {
  const Eigen::Index n = table.size();
  const double s = (x - x0) / dx;
  const Eigen::Index i =
      std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor(s)), 0, n - 2);
  const double f = s - static_cast<double>(i);
  return table[i] + f * (table[i + 1] - table[i]);
}

void add_node_output(ThermalRom& rom, std::map<int, int>& index, const CylinderThermalFe& fe,
                     int node, const char* what) {
  if (node < 0 || node >= fe.node_count()) {
    fail(std::string("thermal_rom: ") + what + " node " + std::to_string(node) +
         "; accepted: 0 .. " + std::to_string(fe.node_count() - 1));
  }
  if (index.count(node) != 0) return;
  const auto& g = fe.geometry();
  const int per_layer = g.n_theta * (g.n_z + 1);
  const int k_r = node / per_layer, j_z = (node % per_layer) / g.n_theta, i_t = node % g.n_theta;
  index[node] = static_cast<int>(rom.node_output_fe_node.size());
  rom.node_output_fe_node.push_back(node);
  rom.node_output_names.push_back("T_r" + std::to_string(k_r) + "_z" + std::to_string(j_z) + "_th" +
                                  std::to_string(i_t));
}

// Output layout (node outputs, camera CSR, stress bookkeeping), independent of the basis.
struct Layout {
  ThermalRom rom;  // metadata and index fields filled, matrices empty
  std::map<int, int> index;
};

Layout make_layout(const CylinderThermalFe& fe, const BoreZoneLayout& zones,
                   const ThermalRomOutputs& outputs, const ThermalRomOptions& o,
                   const Prepared& p) {
  Layout lay;
  ThermalRom& rom = lay.rom;
  auto& index = lay.index;
  rom.geometry = fe.geometry();
  rom.zones = zones;
  rom.options = o;
  rom.step_s = o.step_s;
  rom.reference_temp_K = o.reference_temp_K;
  rom.reference_conductivity_W_per_mK = fe.material().conductivity_W_per_mK(o.reference_temp_K);
  rom.transform_exponent = o.transform_exponent;
  const int n_zones = zone_input_count(zones);
  rom.zone_count = n_zones;
  rom.zone_area_m2 = p.sys.zone_area_m2;
  const auto& g = fe.geometry();
  const double dth = kTwoPi / g.n_theta, dz = g.length_m / g.n_z;
  rom.zone_bounds.resize(n_zones, 4);
  for (int z = 0; z < n_zones; ++z) rom.zone_bounds.row(z) << 1e300, -1e300, 1e300, -1e300;
  if (n_zones > zones.n_theta * zones.n_z) {  // the pattern covers the whole bore
    rom.zone_bounds.row(n_zones - 1) << 0.0, kTwoPi, 0.0, g.length_m;
  }
  for (int j = 0; j <= g.n_z; ++j) {
    for (int i = 0; i < g.n_theta; ++i) {
      const int z = p.zone_of_node[static_cast<std::size_t>(j * g.n_theta + i)];
      if (z < 0) continue;
      // θ continuous from the zone's start, so a zone across θ = 0 is one interval.
      const double start = zones.theta_start_rad + (z % zones.n_theta) * kTwoPi / zones.n_theta;
      double th = fe.node_theta_rad(i);
      while (th < start - kAngleSlack_rad) th += kTwoPi;
      while (th >= start + kTwoPi - kAngleSlack_rad) th -= kTwoPi;
      rom.zone_bounds(z, 0) = std::min(rom.zone_bounds(z, 0), th - 0.5 * dth);
      rom.zone_bounds(z, 1) = std::max(rom.zone_bounds(z, 1), th + 0.5 * dth);
      rom.zone_bounds(z, 2) =
          std::min(rom.zone_bounds(z, 2), std::max(0.0, fe.node_z_m(j) - 0.5 * dz));
      rom.zone_bounds(z, 3) =
          std::max(rom.zone_bounds(z, 3), std::min(g.length_m, fe.node_z_m(j) + 0.5 * dz));
    }
  }
  const ThermalBcs& bcs = fe.bcs();
  rom.ambient_K << bcs.inner.convection.ambient_K, bcs.outer.ambient_K, bcs.end_z0.ambient_K,
      bcs.end_zL.ambient_K;
  rom.film_wall_K = rom.ambient_K;
  if (!o.film_wall_temp_K.empty()) {
    if (o.film_wall_temp_K.size() != static_cast<std::size_t>(kAmbientInputs)) {
      fail("thermal_rom: film_wall_temp_K has " + std::to_string(o.film_wall_temp_K.size()) +
           " values (accepted: none or 4 — inner, outer, end_z0, end_zL)");
    }
    for (int k = 0; k < kAmbientInputs; ++k) {
      const double t = o.film_wall_temp_K[static_cast<std::size_t>(k)];
      if (!(std::isfinite(t) && t > 0.0)) {
        fail("thermal_rom: film_wall_temp_K[" + std::to_string(k) + "] = " + num(t) +
             " (accepted: finite > 0 K)");
      }
      rom.film_wall_K[k] = t;
    }
  }

  for (int nd : outputs.surface_nodes) add_node_output(rom, index, fe, nd, "surface");
  if (outputs.wall_inner_nodes.size() != outputs.wall_outer_nodes.size()) {
    fail("thermal_rom: wall_inner_nodes and wall_outer_nodes differ in size (" +
         std::to_string(outputs.wall_inner_nodes.size()) + " vs " +
         std::to_string(outputs.wall_outer_nodes.size()) + ")");
  }
  for (std::size_t i = 0; i < outputs.wall_inner_nodes.size(); ++i) {
    add_node_output(rom, index, fe, outputs.wall_inner_nodes[i], "wall_inner");
    add_node_output(rom, index, fe, outputs.wall_outer_nodes[i], "wall_outer");
  }
  // Camera zones.
  const CameraLayout& cam = outputs.camera;
  if (cam.n_theta < 1 || cam.n_z < 1) {
    fail("thermal_rom: camera n_theta = " + std::to_string(cam.n_theta) +
         ", n_z = " + std::to_string(cam.n_z) + " must both be >= 1");
  }
  const double cam_span = cam.theta_max_rad > cam.theta_min_rad
                              ? std::min(cam.theta_max_rad - cam.theta_min_rad, kTwoPi)
                              : kTwoPi;
  const double cz_lo = cam.z_max_m > cam.z_min_m ? cam.z_min_m : 0.0;
  const double cz_hi = cam.z_max_m > cam.z_min_m ? cam.z_max_m : g.length_m;
  const int cam_layer = cam.outer_surface ? g.n_r : 0;
  const int n_cam = cam.n_theta * cam.n_z;
  std::vector<std::vector<std::pair<int, double>>> cam_nodes(static_cast<std::size_t>(n_cam));
  for (int j = 0; j <= g.n_z; ++j) {
    const int row = axial_row(fe.node_z_m(j), cz_lo, cz_hi, cam.n_z);
    if (row < 0) continue;
    for (int i = 0; i < g.n_theta; ++i) {
      const int col = angle_column(fe.node_theta_rad(i), cam.theta_min_rad, cam_span, cam.n_theta);
      if (col < 0) continue;
      cam_nodes[static_cast<std::size_t>(row * cam.n_theta + col)].emplace_back(
          fe.node_index(i, j, cam_layer), tributary_area_m2(fe, j, fe.node_radius_m(cam_layer)));
    }
  }
  rom.camera_row_begin.push_back(0);
  for (int c = 0; c < n_cam; ++c) {
    const auto& list = cam_nodes[static_cast<std::size_t>(c)];
    if (list.empty()) {
      fail("thermal_rom: camera zone " + std::to_string(c) + " (theta column " +
           std::to_string(c % cam.n_theta) + ", z row " + std::to_string(c / cam.n_theta) +
           ") contains no surface node; use fewer zones or a finer mesh");
    }
    double total = 0.0;
    for (const auto& e : list) total += e.second;
    for (const auto& [nd, area] : list) {
      rom.camera_fe_node.push_back(nd);
      rom.camera_weight.push_back(area / total);
    }
    rom.camera_row_begin.push_back(static_cast<int>(rom.camera_fe_node.size()));
    rom.camera_names.push_back("camera_th" + std::to_string(c % cam.n_theta) + "_z" +
                               std::to_string(c / cam.n_theta));
  }
  const StressOutputMap& st = outputs.stress;
  if (st.point_count < 0) fail("thermal_rom: stress.point_count must be >= 0");
  if (st.point_count > 0) {
    if (!st.stress_Pa) fail("thermal_rom: stress.stress_Pa is empty but point_count > 0");
    if (st.temperature_node.size() != static_cast<std::size_t>(st.point_count)) {
      fail("thermal_rom: stress.temperature_node has " +
           std::to_string(st.temperature_node.size()) +
           " entries; accepted: point_count = " + std::to_string(st.point_count));
    }
    for (int nd : st.temperature_node) add_node_output(rom, index, fe, nd, "stress temperature");
  }
  for (int nd : outputs.surface_nodes) rom.surface_outputs.push_back(index[nd]);
  for (std::size_t i = 0; i < outputs.wall_inner_nodes.size(); ++i) {
    rom.wall_inner_outputs.push_back(index[outputs.wall_inner_nodes[i]]);
    rom.wall_outer_outputs.push_back(index[outputs.wall_outer_nodes[i]]);
  }
  rom.stress_point_count = st.point_count;
  rom.stress_names = st.names;
  rom.stress_names.resize(static_cast<std::size_t>(st.point_count));
  for (int i = 0; i < st.point_count; ++i) {
    if (rom.stress_names[static_cast<std::size_t>(i)].empty()) {
      rom.stress_names[static_cast<std::size_t>(i)] = "stress_point_" + std::to_string(i);
    }
    rom.stress_temperature_output.push_back(
        index[st.temperature_node[static_cast<std::size_t>(i)]]);
  }
  return lay;
}

// The stress map applied to fields T_ref·1 + v: returns S v (affine part removed).
class StressProbe {
 public:
  StressProbe(const StressOutputMap& map, int nodes, double t_ref)
      : map_(map), base_(Eigen::VectorXd::Constant(nodes, t_ref)) {
    if (map_.point_count > 0) offset_ = eval(base_);
  }
  [[nodiscard]] const Eigen::VectorXd& offset() const { return offset_; }
  // S v for a direction v, perturbing by at most 1 K so that an affine map stays affine.
  [[nodiscard]] Eigen::VectorXd apply(const Eigen::VectorXd& v) const {
    const double big = v.cwiseAbs().maxCoeff();
    if (big == 0.0) return Eigen::VectorXd::Zero(offset_.size());
    return (eval(base_ + v / big) - offset_) * big;
  }

 private:
  Eigen::VectorXd eval(const Eigen::VectorXd& field) const {
    Eigen::VectorXd s = map_.stress_Pa(field);
    if (s.size() != 3 * map_.point_count) {
      fail("thermal_rom: stress.stress_Pa returned " + std::to_string(s.size()) +
           " values; accepted: 3 * point_count = " + std::to_string(3 * map_.point_count));
    }
    if (!s.allFinite()) fail("thermal_rom: stress.stress_Pa returned a non-finite value");
    return s;
  }
  const StressOutputMap& map_;
  Eigen::VectorXd base_;
  Eigen::VectorXd offset_;
};

// Everything that does not depend on the balanced order.
struct Stage {
  Prepared p;
  DiagonalModel im;
  Eigen::MatrixXd im_input;  // Ψᵀ B
  Layout layout;
  Eigen::MatrixXd im_node_rows;    // node outputs × n_int
  Eigen::MatrixXd im_camera_rows;  // camera zones × n_int (area-weighted means)
  Eigen::MatrixXd im_stress_rows;  // 3·points × n_int (S Ψ)
  Eigen::VectorXd input_scale;
  Balancing bal;
};

Stage make_stage(const CylinderThermalFe& fe, const BoreZoneLayout& zones,
                 const ThermalRomOutputs& outputs, const ThermalRomOptions& o, bool balanced) {
  Stage st;
  st.p = prepare(fe, zones, o);
  st.im = intermediate_model(st.p, o);
  st.im_input = st.im.psi.transpose() * st.p.load;
  st.layout = make_layout(fe, zones, outputs, o, st.p);
  const ThermalRom& rom = st.layout.rom;
  const auto n_node = static_cast<Eigen::Index>(rom.node_output_fe_node.size());
  st.im_node_rows.resize(n_node, st.im.psi.cols());
  for (Eigen::Index i = 0; i < n_node; ++i) {
    st.im_node_rows.row(i) = st.im.psi.row(rom.node_output_fe_node[static_cast<std::size_t>(i)]);
  }
  const auto n_cam = static_cast<Eigen::Index>(rom.camera_names.size());
  st.im_camera_rows = Eigen::MatrixXd::Zero(n_cam, st.im.psi.cols());
  for (Eigen::Index c = 0; c < n_cam; ++c) {
    for (int e = rom.camera_row_begin[static_cast<std::size_t>(c)];
         e < rom.camera_row_begin[static_cast<std::size_t>(c) + 1]; ++e) {
      st.im_camera_rows.row(c) += rom.camera_weight[static_cast<std::size_t>(e)] *
                                  st.im.psi.row(rom.camera_fe_node[static_cast<std::size_t>(e)]);
    }
  }
  const int n_st = 3 * outputs.stress.point_count;
  st.im_stress_rows.resize(n_st, st.im.psi.cols());
  if (n_st > 0) {
    const StressProbe probe(outputs.stress, fe.node_count(), o.reference_temp_K);
    for (Eigen::Index j = 0; j < st.im.psi.cols(); ++j) {
      st.im_stress_rows.col(j) = probe.apply(st.im.psi.col(j));
    }
  }
  st.input_scale = Eigen::VectorXd::Constant(st.p.load.cols(), o.flux_scale_W_per_m2);
  st.input_scale.tail(kAmbientInputs).setConstant(kAmbientScale_K);
  if (!zones.pattern_W_per_m2.empty()) {  // the pattern at its nominal value
    st.input_scale[zones.n_theta * zones.n_z] = pattern_scale_W_per_m2(zones);
  }
  if (balanced) {
    const Eigen::MatrixXd b = st.im_input * st.input_scale.asDiagonal();
    Eigen::MatrixXd c(st.im_node_rows.rows() + n_cam, st.im_node_rows.cols());
    c << st.im_node_rows, st.im_camera_rows;
    if (n_st > 0) {
      // Stresses weighted to the same peak steady gain as the temperatures.
      const Eigen::MatrixXd x0 = st.im.mu.cwiseInverse().asDiagonal() * b;
      const double gt = (st.im_node_rows * x0).cwiseAbs().maxCoeff();
      const double gs = (st.im_stress_rows * x0).cwiseAbs().maxCoeff();
      Eigen::MatrixXd both(c.rows() + n_st, c.cols());
      both << c, (gs > 0.0 ? gt / gs : 1.0) * st.im_stress_rows;
      c.swap(both);
    }
    st.bal = balance(st.im.mu, b, c);
  }
  return st;
}

ThermalRom finish(const CylinderThermalFe& fe, const ThermalRomOutputs& outputs,
                  const ThermalRomOptions& o, const Stage& st, const Reduced& red) {
  ThermalRom rom = st.layout.rom;
  rom.intermediate_order = static_cast<int>(st.im.mu.size());
  rom.order = static_cast<int>(red.a.rows());
  rom.hankel_singular_values = st.bal.hsv;
  rom.steady_state_error = red.steady_error;
  rom.system = red.a;
  rom.input_rate = red.b;
  auto [ad, bd] = zoh(red.a, red.b, o.step_s);
  rom.transition = ad;
  rom.input = bd;
  rom.basis = st.im.psi * red.field;
  // Uniform field: the steady response of unit ambient offsets on every surface (the
  // ambient loads sum to H·1, and (K + H)⁻¹ H 1 = 1).
  Eigen::VectorXd e_amb = Eigen::VectorXd::Zero(red.b.cols());
  e_amb.tail(kAmbientInputs).setOnes();
  rom.uniform_coords = -red.a.partialPivLu().solve(red.b * e_amb);
  build_transform(fe.material().conductivity_W_per_mK, rom, o);

  rom.node_output = st.im_node_rows * red.field;
  const int n_cam = static_cast<int>(rom.camera_names.size());
  rom.camera_output = st.im_camera_rows * red.field;
  // Stresses: S Ψ' and the surface-node correction columns S e_a.
  const int n_st = 3 * rom.stress_point_count;
  rom.stress_output = st.im_stress_rows * red.field;
  rom.stress_offset_Pa = Eigen::VectorXd::Zero(n_st);
  rom.stress_corr_row_begin.assign(1, 0);
  if (n_st > 0) {
    const StressProbe probe(outputs.stress, fe.node_count(), o.reference_temp_K);
    rom.stress_offset_Pa = probe.offset();
    Eigen::MatrixXd corr(n_st, static_cast<Eigen::Index>(rom.surface_outputs.size()));
    for (std::size_t a = 0; a < rom.surface_outputs.size(); ++a) {
      Eigen::VectorXd unit = Eigen::VectorXd::Zero(fe.node_count());
      unit[outputs.surface_nodes[a]] = 1.0;
      corr.col(static_cast<Eigen::Index>(a)) = probe.apply(unit);
    }
    for (int row = 0; row < n_st; ++row) {
      const double big = corr.cols() > 0 ? corr.row(row).cwiseAbs().maxCoeff() : 0.0;
      for (Eigen::Index a = 0; a < corr.cols(); ++a) {
        if (big > 0.0 && std::abs(corr(row, a)) >= o.stress_drop_tolerance * big) {
          rom.stress_corr_output.push_back(rom.surface_outputs[static_cast<std::size_t>(a)]);
          rom.stress_corr_Pa_per_K.push_back(corr(row, a));
        }
      }
      rom.stress_corr_row_begin.push_back(static_cast<int>(rom.stress_corr_output.size()));
    }
  }

  // Kalman: the model sampled at the camera period.
  rom.camera_period_steps = o.camera_period_steps;
  rom.camera_sigma_K = o.camera_sigma_K;
  rom.flux_sigma_W_per_m2 = o.flux_sigma_W_per_m2;
  rom.flux_correlation_s = o.flux_correlation_s;
  rom.level_sigma_K_per_sqrt_s = o.level_sigma_K_per_sqrt_s;
  const double t_cam = o.camera_period_steps * o.step_s;
  const auto [a_cam, b_cam] = zoh(red.a, red.b, t_cam);
  // Flux error correlated over τ_c ≥ the frame: the white noise of the same low-frequency
  // power, PSD 2σ²τ_c, i.e. per frame a constant of variance 2σ²τ_c/t_cam through the ZOH map.
  const Eigen::MatrixXd g_noise = b_cam.leftCols(rom.zone_count);
  const double t_corr = std::max(o.flux_correlation_s, t_cam);
  const double var = o.flux_sigma_W_per_m2 * o.flux_sigma_W_per_m2 * 2.0 * t_corr / t_cam;
  // Heat-balance uncertainty (film coefficients, gas temperature): a random walk of the
  // level of the whole field, σ_g per √s, along the uniform field's coordinates.
  const Eigen::MatrixXd q = var * (g_noise * g_noise.transpose()) +
                            o.level_sigma_K_per_sqrt_s * o.level_sigma_K_per_sqrt_s * t_cam *
                                (rom.uniform_coords * rom.uniform_coords.transpose());
  const Eigen::MatrixXd rr =
      o.camera_sigma_K * o.camera_sigma_K * Eigen::MatrixXd::Identity(n_cam, n_cam);
  rom.prior_covariance = solve_filter_dare(a_cam, rom.camera_output, q, rr, &rom.riccati_iterations,
                                           &rom.riccati_residual);
  const Eigen::MatrixXd& pp = rom.prior_covariance;
  const Eigen::MatrixXd s = rom.camera_output * pp * rom.camera_output.transpose() + rr;
  rom.kalman_gain = s.ldlt().solve(rom.camera_output * pp).transpose();
  const Eigen::MatrixXd closed = a_cam * (Eigen::MatrixXd::Identity(rom.order, rom.order) -
                                          rom.kalman_gain * rom.camera_output);
  rom.closed_loop_radius = closed.eigenvalues().cwiseAbs().maxCoeff();
  return rom;
}

std::vector<double> error_times(const ThermalRomOptions& o, double slowest_rate) {
  // Log-spaced, 12 per decade, from Δt to 3 × the slowest time constant, with the window.
  std::vector<double> times;
  const double t_end = std::max(3.0 / slowest_rate, 2.0 * o.error_window_s);
  const int n = static_cast<int>(std::ceil(12.0 * std::log10(t_end / o.step_s))) + 1;
  for (int k = 0; k < n; ++k)
    times.push_back(o.step_s * std::pow(t_end / o.step_s, k / double(n - 1)));
  times.push_back(o.error_window_s);
  std::sort(times.begin(), times.end());
  return times;
}

double hankel_tail(const Balancing& bal, int r) {
  if (bal.hsv.size() == 0) return 0.0;
  return 2.0 * bal.hsv.tail(std::max<Eigen::Index>(bal.hsv.size() - r, 0)).sum() / bal.hsv[0];
}

}  // namespace

// ---------------------------------------------------------------------------------------------
int zone_input_count(const BoreZoneLayout& zones) {
  return zones.n_theta * zones.n_z + (zones.pattern_W_per_m2.empty() ? 0 : 1);
}

double pattern_scale_W_per_m2(const BoreZoneLayout& zones) {
  double big = 0.0;
  for (double q : zones.pattern_W_per_m2) big = std::max(big, std::abs(q));
  return big;
}

std::vector<int> bore_zone_map(const CylinderThermalFe& fe, const BoreZoneLayout& zones) {
  const auto& g = fe.geometry();
  if (zones.n_theta < 1 || zones.n_z < 1) {
    fail("thermal_rom: zones n_theta = " + std::to_string(zones.n_theta) +
         ", n_z = " + std::to_string(zones.n_z) + " must both be >= 1");
  }
  if (!std::isfinite(zones.theta_start_rad) || !std::isfinite(zones.z_min_m) ||
      !std::isfinite(zones.z_max_m)) {
    fail("thermal_rom: zone layout bounds must be finite");
  }
  const double z_lo = zones.z_max_m > zones.z_min_m ? zones.z_min_m : 0.0;
  const double z_hi = zones.z_max_m > zones.z_min_m ? zones.z_max_m : g.length_m;
  std::vector<int> map(static_cast<std::size_t>(g.n_theta * (g.n_z + 1)), -1);
  if (!zones.pattern_W_per_m2.empty()) {
    if (zones.pattern_W_per_m2.size() != map.size()) {
      fail("thermal_rom: zones.pattern_W_per_m2 has " +
           std::to_string(zones.pattern_W_per_m2.size()) + " values (accepted: none or " +
           std::to_string(map.size()) + ", one per bore node)");
    }
    for (double q : zones.pattern_W_per_m2) {
      if (!std::isfinite(q)) fail("thermal_rom: zones.pattern_W_per_m2 holds " + num(q));
    }
    if (pattern_scale_W_per_m2(zones) == 0.0) {
      fail(
          "thermal_rom: zones.pattern_W_per_m2 is all zero (accepted: a non-zero pattern, or "
          "none)");
    }
  }
  std::vector<int> count(static_cast<std::size_t>(zones.n_theta * zones.n_z), 0);
  for (int j = 0; j <= g.n_z; ++j) {
    const int row = axial_row(fe.node_z_m(j), z_lo, z_hi, zones.n_z);
    if (row < 0) continue;
    for (int i = 0; i < g.n_theta; ++i) {
      const int col =
          angle_column(fe.node_theta_rad(i), zones.theta_start_rad, kTwoPi, zones.n_theta);
      const int z = row * zones.n_theta + col;
      map[static_cast<std::size_t>(j * g.n_theta + i)] = z;
      ++count[static_cast<std::size_t>(z)];
    }
  }
  for (std::size_t z = 0; z < count.size(); ++z) {
    if (count[z] == 0) {
      fail("thermal_rom: heat-input zone " + std::to_string(z) + " (theta column " +
           std::to_string(static_cast<int>(z) % zones.n_theta) + ", z row " +
           std::to_string(static_cast<int>(z) / zones.n_theta) +
           ") contains no bore node; use fewer zones or a finer mesh");
    }
  }
  return map;
}

ThermalRomOutputs bore_monitoring_outputs(const CylinderThermalFe& fe, double z_min_m,
                                          double z_max_m, int grid_stride, int wall_stride,
                                          CameraLayout camera) {
  if (grid_stride < 1 || wall_stride < 1) {
    fail("thermal_rom: grid_stride = " + std::to_string(grid_stride) +
         ", wall_stride = " + std::to_string(wall_stride) + " must both be >= 1");
  }
  const auto& g = fe.geometry();
  ThermalRomOutputs out;
  out.camera = camera;
  const bool all = !(z_max_m > z_min_m);
  for (int j = 0; j <= g.n_z; j += grid_stride) {
    const double z = fe.node_z_m(j);
    if (!all && (z < z_min_m || z > z_max_m)) continue;
    for (int i = 0; i < g.n_theta; i += grid_stride) {
      out.surface_nodes.push_back(fe.node_index(i, j, 0));
      if ((i / grid_stride) % wall_stride == 0 && (j / grid_stride) % wall_stride == 0) {
        out.wall_inner_nodes.push_back(fe.node_index(i, j, 0));
        out.wall_outer_nodes.push_back(fe.node_index(i, j, g.n_r));
      }
    }
  }
  return out;
}

ThermalRomDefaults optical_engine_thermal_rom_defaults() {
  ThermalRomDefaults d;
  d.bcs.inner.convection = {400.0, 343.15};
  d.bcs.outer = {15.0, 298.15};
  d.bcs.end_z0 = {200.0, 353.15};
  d.bcs.end_zL = {200.0, 353.15};
  return d;
}

double rom_transform_K(const ThermalRom& rom, double temp_K) {
  return table_lookup(rom.transform_t0_K, rom.transform_dt_K, rom.transform_V_K, temp_K);
}

double rom_inverse_transform_K(const ThermalRom& rom, double v_K) {
  return table_lookup(rom.inverse_v0_K, rom.inverse_dv_K, rom.inverse_T_K, v_K);
}

ThermalRom build_thermal_rom_with_order(const CylinderThermalFe& fe, const BoreZoneLayout& zones,
                                        const ThermalRomOutputs& outputs,
                                        const ThermalRomOptions& options, int order) {
  if (order < 0) fail("thermal_rom: order = " + std::to_string(order) + " must be >= 0");
  const Stage st = make_stage(fe, zones, outputs, options, order > 0);
  if (order > st.bal.hsv.size() && order > 0) {
    fail("thermal_rom: order = " + std::to_string(order) + " exceeds the " +
         std::to_string(st.bal.hsv.size()) + " significant Hankel singular values");
  }
  const Reduced red = reduce(st.im, st.im_input, st.bal, order, st.im_node_rows);
  ThermalRom rom = finish(fe, outputs, options, st, red);
  rom.error_vs_order.push_back(RomOrderError{rom.order, 0.0, hankel_tail(st.bal, order)});
  return rom;
}

ThermalRom build_thermal_rom(const CylinderThermalFe& fe, const BoreZoneLayout& zones,
                             const ThermalRomOutputs& outputs, const ThermalRomOptions& options) {
  if (options.candidate_orders.empty()) fail("thermal_rom: candidate_orders is empty");
  const Stage st = make_stage(fe, zones, outputs, options, true);
  const std::vector<double> times = error_times(options, st.im.mu[0]);
  const Eigen::MatrixXd b_scaled = st.im_input * st.input_scale.asDiagonal();
  const Eigen::MatrixXd y_ref = diagonal_step_responses(st.im_node_rows, st.im.mu, b_scaled, times);
  std::vector<RomOrderError> table;
  int chosen = -1;
  for (int r : options.candidate_orders) {
    if (r > st.bal.hsv.size()) break;
    const Reduced red = reduce(st.im, st.im_input, st.bal, r, st.im_node_rows);
    const Eigen::MatrixXd y = step_responses(st.im_node_rows * red.field, red.a,
                                             red.b * st.input_scale.asDiagonal(), times);
    table.push_back(RomOrderError{
        r, step_error(y, y_ref, zones.n_theta * zones.n_z, times, options.error_window_s),
        hankel_tail(st.bal, r)});
    if (table.back().step_error <= options.error_target) {
      chosen = r;
      break;
    }
  }
  if (chosen < 0) {
    std::string t;
    for (const auto& e : table) t += " r=" + std::to_string(e.order) + ":" + num(e.step_error);
    throw std::runtime_error(
        "thermal_rom: no candidate order meets error_target = " + num(options.error_target) +
        " (errors:" + t + "); add larger candidate_orders");
  }
  const Reduced red = reduce(st.im, st.im_input, st.bal, chosen, st.im_node_rows);
  ThermalRom rom = finish(fe, outputs, options, st, red);
  rom.error_vs_order = table;
  return rom;
}

// ---------------------------------------------------------------------------------------------
namespace {
Eigen::VectorXd full_input(const ThermalRom& rom, const Eigen::VectorXd& zone_flux_W_per_m2) {
  if (zone_flux_W_per_m2.size() != rom.zone_count) {
    fail("thermal_rom: zone flux has " + std::to_string(zone_flux_W_per_m2.size()) +
         " values; accepted: zone_count = " + std::to_string(rom.zone_count));
  }
  Eigen::VectorXd u(rom.zone_count + kAmbientInputs);
  u.head(rom.zone_count) = zone_flux_W_per_m2;
  for (int s = 0; s < kAmbientInputs; ++s) {
    u[rom.zone_count + s] = rom_ambient_input_K(rom, s, rom.ambient_K[s]);
  }
  return u;
}
}  // namespace

double rom_ambient_input_K(const ThermalRom& rom, int surface, double ambient_K) {
  if (surface < 0 || surface >= kAmbientInputs) {
    fail("thermal_rom: surface " + std::to_string(surface) + " (accepted: 0 … 3)");
  }
  const double tw = rom.film_wall_K[surface];
  // The table's slope in the cell of T_w, as the online kernel takes it.
  const auto& t = rom.transform_V_K;
  double c = std::floor((tw - rom.transform_t0_K) / rom.transform_dt_K);
  c = std::clamp(c, 0.0, static_cast<double>(t.size() - 2));
  const auto i = static_cast<Eigen::Index>(c);
  const double slope = (t[i + 1] - t[i]) / rom.transform_dt_K;
  return rom_transform_K(rom, tw) + slope * (ambient_K - tw) - rom.reference_temp_K;
}

Eigen::VectorXd rom_step(const ThermalRom& rom, const Eigen::VectorXd& state,
                         const Eigen::VectorXd& zone_flux_W_per_m2) {
  if (state.size() != rom.order) {
    fail("thermal_rom: state has " + std::to_string(state.size()) +
         " values; accepted: order = " + std::to_string(rom.order));
  }
  return rom.transition * state + rom.input * full_input(rom, zone_flux_W_per_m2);
}

Eigen::VectorXd rom_uniform_state(const ThermalRom& rom, double temp_K) {
  return (rom_transform_K(rom, temp_K) - rom.reference_temp_K) * rom.uniform_coords;
}

Eigen::VectorXd rom_steady_state(const ThermalRom& rom, const Eigen::VectorXd& zone_flux_W_per_m2) {
  return -rom.system.partialPivLu().solve(rom.input_rate * full_input(rom, zone_flux_W_per_m2));
}

Eigen::VectorXd rom_node_temperatures_K(const ThermalRom& rom, const Eigen::VectorXd& state) {
  Eigen::VectorXd v = rom.node_output * state;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    v[i] = rom_inverse_transform_K(rom, rom.reference_temp_K + v[i]);
  }
  return v;
}

Eigen::VectorXd rom_camera_temperatures_K(const ThermalRom& rom, const Eigen::VectorXd& state) {
  Eigen::VectorXd v = rom.camera_output * state;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    v[i] = rom_inverse_transform_K(rom, rom.reference_temp_K + v[i]);
  }
  return v;
}

Eigen::VectorXd rom_stresses_Pa(const ThermalRom& rom, const Eigen::VectorXd& state) {
  Eigen::VectorXd s = rom.stress_output * state + rom.stress_offset_Pa;
  const Eigen::VectorXd v = rom.node_output * state;
  for (Eigen::Index row = 0; row < s.size(); ++row) {
    for (int e = rom.stress_corr_row_begin[static_cast<std::size_t>(row)];
         e < rom.stress_corr_row_begin[static_cast<std::size_t>(row) + 1]; ++e) {
      const double vv =
          rom.reference_temp_K + v[rom.stress_corr_output[static_cast<std::size_t>(e)]];
      s[row] += rom.stress_corr_Pa_per_K[static_cast<std::size_t>(e)] *
                (rom_inverse_transform_K(rom, vv) - vv);
    }
  }
  return s;
}

Eigen::VectorXd rom_field_K(const ThermalRom& rom, const Eigen::VectorXd& state) {
  Eigen::VectorXd v = rom.basis * state;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    v[i] = rom_inverse_transform_K(rom, rom.reference_temp_K + v[i]);
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
namespace {
std::vector<double> column_major(const Eigen::MatrixXd& m) {
  return {m.data(), m.data() + m.size()};
}
std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
}  // namespace

ThermalRomOnline::ThermalRomOnline(const ThermalRom& rom, SapphireLimitsConfig limits)
    : limits_(std::move(limits)) {
  base_.order = rom.order;
  base_.zone_count = rom.zone_count;
  base_.node_count = static_cast<int>(rom.node_output_fe_node.size());
  base_.camera_count = static_cast<int>(rom.camera_output.rows());
  base_.stress_point_count = rom.stress_point_count;
  base_.step_s = rom.step_s;
  base_.reference_temp_K = rom.reference_temp_K;
  base_.transform_t0_K = rom.transform_t0_K;
  base_.transform_dt_K = rom.transform_dt_K;
  base_.inverse_v0_K = rom.inverse_v0_K;
  base_.inverse_dv_K = rom.inverse_dv_K;
  for (int s = 0; s < kAmbientInputs; ++s) {
    base_.ambient_K[static_cast<std::size_t>(s)] = rom.ambient_K[s];
    base_.film_wall_K[static_cast<std::size_t>(s)] = rom.film_wall_K[s];
  }
  base_.limits = limits_.limits;
  transition_ = column_major(rom.transition);
  input_ = column_major(rom.input);
  uniform_ = to_vector(rom.uniform_coords);
  node_output_ = column_major(rom.node_output);
  camera_output_ = column_major(rom.camera_output);
  gain_ = column_major(rom.kalman_gain);
  stress_output_ = column_major(rom.stress_output);
  stress_offset_ = to_vector(rom.stress_offset_Pa);
  stress_corr_ = rom.stress_corr_Pa_per_K;
  transform_v_ = to_vector(rom.transform_V_K);
  inverse_t_ = to_vector(rom.inverse_T_K);
  node_fe_ = rom.node_output_fe_node;
  surface_ = rom.surface_outputs;
  wall_in_ = rom.wall_inner_outputs;
  wall_out_ = rom.wall_outer_outputs;
  corr_begin_ = rom.stress_corr_row_begin;
  corr_node_ = rom.stress_corr_output;
  stress_t_ = rom.stress_temperature_output;
}

models::SapphireRomView ThermalRomOnline::view() const {
  models::SapphireRomView v = base_;
  v.transition = transition_;
  v.input = input_;
  v.uniform_coords = uniform_;
  v.node_output = node_output_;
  v.node_fe_index = node_fe_;
  v.surface_nodes = surface_;
  v.wall_inner_nodes = wall_in_;
  v.wall_outer_nodes = wall_out_;
  v.camera_output = camera_output_;
  v.kalman_gain = gain_;
  v.stress_output = stress_output_;
  v.stress_offset_Pa = stress_offset_;
  v.stress_corr_row_begin = corr_begin_;
  v.stress_corr_node = corr_node_;
  v.stress_corr_Pa_per_K = stress_corr_;
  v.stress_temperature_node = stress_t_;
  v.transform_V_K = transform_v_;
  v.inverse_T_K = inverse_t_;
  v.limits.strength_temps_K = limits_.strength_temps_K;
  v.limits.strength_Pa = limits_.strength_Pa;
  return v;
}

// ---------------------------------------------------------------------------------------------
Eigen::MatrixXd solve_filter_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& h,
                                  const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                                  int* iterations, double* residual) {
  const Eigen::Index n = a.rows();
  if (a.cols() != n || h.cols() != n || q.rows() != n || q.cols() != n || r.rows() != h.rows() ||
      r.cols() != h.rows()) {
    fail("thermal_rom: solve_filter_dare: inconsistent sizes");
  }
  const Eigen::LLT<Eigen::MatrixXd> r_llt(r);
  if (r_llt.info() != Eigen::Success) fail("thermal_rom: solve_filter_dare: R is not SPD");
  // SDA (Chu, Fan & Lin 2005) on the dual control-form equation X = Āᵀ X (I + G X)⁻¹ Ā + Q
  // with Ā = Aᵀ, G = Hᵀ R⁻¹ H, whose solution is the filter's prior covariance P:
  //   A_{k+1} = A_k W⁻¹ A_k,  G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ,  X_{k+1} = X_k + A_kᵀ X_k W⁻¹ A_k,
  // W = I + G_k X_k; quadratic convergence.
  Eigen::MatrixXd ak = a.transpose();
  Eigen::MatrixXd gk = h.transpose() * r_llt.solve(h);
  Eigen::MatrixXd xk = q;
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
  int it = 0;
  while (it < 100) {
    ++it;
    const Eigen::PartialPivLU<Eigen::MatrixXd> w(eye + gk * xk);
    const Eigen::MatrixXd w_a = w.solve(ak);
    const Eigen::MatrixXd x_next = xk + ak.transpose() * xk * w_a;
    gk = gk + ak * w.solve(gk) * ak.transpose();
    ak = ak * w_a;
    const double change = (x_next - xk).norm();
    xk = 0.5 * (x_next + x_next.transpose());
    gk = 0.5 * (gk + gk.transpose());
    if (change <= 1e-14 * xk.norm()) break;
  }
  // Residual of the filter DARE at the result.
  const Eigen::MatrixXd s = h * xk * h.transpose() + r;
  const Eigen::MatrixXd ap = a * xk;
  const Eigen::MatrixXd next =
      ap * a.transpose() - ap * h.transpose() * s.ldlt().solve(h * xk * a.transpose()) + q;
  const double res = (next - xk).norm() / std::max(xk.norm(), 1e-300);
  if (iterations != nullptr) *iterations = it;
  if (residual != nullptr) *residual = res;
  if (!std::isfinite(res) || res > 1e-8) {
    throw std::runtime_error("thermal_rom: Riccati doubling did not converge (residual " +
                             num(res) + " after " + std::to_string(it) + " steps)");
  }
  return xk;
}

}  // namespace ringguard::offline
