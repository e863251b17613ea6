// Heat conduction in the hollow-cylinder wall: see thermal_fe.hpp for the formulation.
#include "ringguard/offline/thermal_fe.hpp"

#include <Eigen/IterativeLinearSolvers>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace ringguard::offline {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;
using SparseMatrix = Eigen::SparseMatrix<double>;

constexpr double kGauss = 0.57735026918962576451;  // 1/√3, weight 1
constexpr std::array<double, 2> kGaussPoints{-kGauss, kGauss};

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void require_finite_nonneg(double v, const std::string& name) {
  if (!std::isfinite(v) || v < 0.0) {
    fail("thermal_fe: " + name + " = " + num(v) + " must be finite and >= 0");
  }
}

void validate_convection(const ConvectionBc& c, const std::string& where) {
  require_finite_nonneg(c.h_W_per_m2K, where + ".h_W_per_m2K");
  if (!std::isfinite(c.ambient_K) || c.ambient_K <= 0.0) {
    fail("thermal_fe: " + where + ".ambient_K = " + num(c.ambient_K) +
         " must be finite and > 0 (K)");
  }
}

// Linear shape function on [−1, 1]: node side s = 0 (at −1) or 1 (at +1).
double lin(int side, double x) { return side == 0 ? 0.5 * (1.0 - x) : 0.5 * (1.0 + x); }
double dlin(int side) { return side == 0 ? -0.5 : 0.5; }

double eval_property(const std::function<double(double)>& f, double temp_K, const char* name) {
  const double v = f(temp_K);
  if (!std::isfinite(v) || v <= 0.0) {
    fail(std::string("thermal_fe: ") + name + "(" + num(temp_K) + " K) = " + num(v) +
         " must be finite and > 0");
  }
  return v;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
LinearTable1d::LinearTable1d(std::vector<double> temps_K, std::vector<double> values)
    : temps_K_(std::move(temps_K)), values_(std::move(values)) {
  if (temps_K_.size() < 2 || temps_K_.size() != values_.size()) {
    fail("LinearTable1d: needs >= 2 points and equal sizes, got " +
         std::to_string(temps_K_.size()) + " temperatures and " + std::to_string(values_.size()) +
         " values");
  }
  for (std::size_t i = 0; i < temps_K_.size(); ++i) {
    if (!std::isfinite(temps_K_[i]) || (i > 0 && !(temps_K_[i] > temps_K_[i - 1]))) {
      fail("LinearTable1d: temps_K[" + std::to_string(i) + "] = " + num(temps_K_[i]) +
           " must be finite and strictly increasing");
    }
    if (!std::isfinite(values_[i]) || values_[i] <= 0.0) {
      fail("LinearTable1d: values[" + std::to_string(i) + "] = " + num(values_[i]) +
           " must be finite and > 0");
    }
  }
}

double LinearTable1d::operator()(double temp_K) const {
  if (!(temp_K > temps_K_.front())) return values_.front();  // also NaN → first value
  if (temp_K >= temps_K_.back()) return values_.back();
  const auto it = std::upper_bound(temps_K_.begin(), temps_K_.end(), temp_K);
  const std::size_t i = static_cast<std::size_t>(it - temps_K_.begin());
  const double w = (temp_K - temps_K_[i - 1]) / (temps_K_[i] - temps_K_[i - 1]);
  return values_[i - 1] + w * (values_[i] - values_[i - 1]);
}

ThermalMaterial sapphire_material() {
  const LinearTable1d k({273.15, 373.15, 673.15}, {46.0, 25.0, 12.6});
  constexpr double kRho_kg_per_m3 = 3980.0;
  constexpr double kCp_J_per_kgK = 780.0;
  return ThermalMaterial{k, [](double) { return kRho_kg_per_m3 * kCp_J_per_kgK; }};
}

// ---------------------------------------------------------------------------------------------
CylinderThermalFe::CylinderThermalFe(CylinderGeometry geometry, ThermalMaterial material,
                                     ThermalBcs bcs, ThermalSolverOptions options)
    : geometry_(geometry), material_(std::move(material)), options_(options) {
  const auto& g = geometry_;
  if (!std::isfinite(g.inner_radius_m) || g.inner_radius_m <= 0.0) {
    fail("thermal_fe: inner_radius_m = " + num(g.inner_radius_m) + " must be finite and > 0");
  }
  if (!std::isfinite(g.outer_radius_m) || g.outer_radius_m <= g.inner_radius_m) {
    fail("thermal_fe: outer_radius_m = " + num(g.outer_radius_m) +
         " must be finite and > inner_radius_m = " + num(g.inner_radius_m));
  }
  if (!std::isfinite(g.length_m) || g.length_m <= 0.0) {
    fail("thermal_fe: length_m = " + num(g.length_m) + " must be finite and > 0");
  }
  if (g.n_theta < 3) fail("thermal_fe: n_theta = " + std::to_string(g.n_theta) + " must be >= 3");
  if (g.n_z < 1) fail("thermal_fe: n_z = " + std::to_string(g.n_z) + " must be >= 1");
  if (g.n_r < 1) fail("thermal_fe: n_r = " + std::to_string(g.n_r) + " must be >= 1");
  if (!material_.conductivity_W_per_mK) {
    fail("thermal_fe: material.conductivity_W_per_mK is empty (need k(T) in W/(m·K))");
  }
  if (options_.max_picard_iterations < 1) {
    fail("thermal_fe: max_picard_iterations = " + std::to_string(options_.max_picard_iterations) +
         " must be >= 1");
  }
  if (!std::isfinite(options_.picard_tolerance_K) || options_.picard_tolerance_K <= 0.0) {
    fail("thermal_fe: picard_tolerance_K = " + num(options_.picard_tolerance_K) +
         " must be finite and > 0");
  }
  set_bcs(std::move(bcs));
}

void CylinderThermalFe::set_bcs(ThermalBcs bcs) {
  validate_convection(bcs.inner.convection, "inner.convection");
  validate_convection(bcs.outer, "outer");
  validate_convection(bcs.end_z0, "end_z0");
  validate_convection(bcs.end_zL, "end_zL");
  const std::size_t n_surf =
      static_cast<std::size_t>(geometry_.n_theta) * static_cast<std::size_t>(geometry_.n_z + 1);
  for (const auto* arr : {&bcs.inner.h_node_W_per_m2K, &bcs.inner.flux_node_W_per_m2}) {
    const bool is_h = arr == &bcs.inner.h_node_W_per_m2K;
    const std::string name = is_h ? "inner.h_node_W_per_m2K" : "inner.flux_node_W_per_m2";
    if (!arr->empty() && arr->size() != n_surf) {
      fail("thermal_fe: " + name + " has " + std::to_string(arr->size()) +
           " values; accepted: empty or n_theta*(n_z+1) = " + std::to_string(n_surf));
    }
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const std::string ni = name + "[" + std::to_string(i) + "]";
      if (is_h) {
        require_finite_nonneg((*arr)[i], ni);
      } else if (!std::isfinite((*arr)[i])) {
        fail("thermal_fe: " + ni + " = " + num((*arr)[i]) + " must be finite");
      }
    }
  }
  bcs_ = std::move(bcs);
}

int CylinderThermalFe::node_count() const {
  return geometry_.n_theta * (geometry_.n_z + 1) * (geometry_.n_r + 1);
}

int CylinderThermalFe::node_index(int i_theta, int j_z, int k_r) const {
  const int i = ((i_theta % geometry_.n_theta) + geometry_.n_theta) % geometry_.n_theta;
  return (k_r * (geometry_.n_z + 1) + j_z) * geometry_.n_theta + i;
}

double CylinderThermalFe::node_radius_m(int k_r) const {
  return geometry_.inner_radius_m +
         (geometry_.outer_radius_m - geometry_.inner_radius_m) * k_r / geometry_.n_r;
}
double CylinderThermalFe::node_theta_rad(int i_theta) const {
  return 2.0 * std::numbers::pi * i_theta / geometry_.n_theta;
}
double CylinderThermalFe::node_z_m(int j_z) const {
  return geometry_.length_m * j_z / geometry_.n_z;
}

// ---------------------------------------------------------------------------------------------
namespace {

// Everything the assembly needs, gathered once per solve.
struct Assembly {
  const CylinderThermalFe& fe;
  const ThermalMaterial& mat;
  const ThermalBcs& bcs;
  double dr, dth, dz;

  // Element volume loop: conduction K (+ capacity C if wanted) at the temperature field T.
  void volume(const Eigen::VectorXd& T, Triplets* k_trip, Triplets* c_trip, bool lumped,
              Eigen::VectorXd* c_lumped) const {
    const auto& g = fe.geometry();
    for (int k = 0; k < g.n_r; ++k) {
      const double r0 = fe.node_radius_m(k);
      for (int j = 0; j < g.n_z; ++j) {
        for (int i = 0; i < g.n_theta; ++i) {
          std::array<int, 8> nodes{};
          for (int a = 0; a < 8; ++a) {
            nodes[a] = fe.node_index(i + (a & 1), j + ((a >> 1) & 1), k + ((a >> 2) & 1));
          }
          Eigen::Matrix<double, 8, 8> ke = Eigen::Matrix<double, 8, 8>::Zero();
          Eigen::Matrix<double, 8, 8> ce = Eigen::Matrix<double, 8, 8>::Zero();
          for (double xr : kGaussPoints) {
            const double r = r0 + 0.5 * (1.0 + xr) * dr;
            for (double xz : kGaussPoints) {
              for (double xt : kGaussPoints) {
                Eigen::Matrix<double, 8, 1> n, gr, gt, gz;
                for (int a = 0; a < 8; ++a) {
                  const int st = a & 1, sz = (a >> 1) & 1, sr = (a >> 2) & 1;
                  const double lt = lin(st, xt), lz = lin(sz, xz), lr = lin(sr, xr);
                  n[a] = lt * lz * lr;
                  gr[a] = lt * lz * dlin(sr) * 2.0 / dr;
                  gt[a] = dlin(st) * 2.0 / dth * lz * lr / r;  // (1/r) ∂N/∂θ
                  gz[a] = lt * dlin(sz) * 2.0 / dz * lr;
                }
                double t_gp = 0.0;
                for (int a = 0; a < 8; ++a) t_gp += n[a] * T[nodes[a]];
                const double w = r * dr * dth * dz / 8.0;  // dV at the Gauss point
                if (k_trip != nullptr) {
                  const double kk =
                      eval_property(mat.conductivity_W_per_mK, t_gp, "conductivity_W_per_mK");
                  ke.noalias() +=
                      kk * w * (gr * gr.transpose() + gt * gt.transpose() + gz * gz.transpose());
                }
                if (c_trip != nullptr || c_lumped != nullptr) {
                  const double rc = eval_property(mat.volumetric_heat_capacity_J_per_m3K, t_gp,
                                                  "volumetric_heat_capacity_J_per_m3K");
                  ce.noalias() += rc * w * (n * n.transpose());
                }
              }
            }
          }
          for (int a = 0; a < 8; ++a) {
            for (int b = 0; b < 8; ++b) {
              if (k_trip != nullptr) k_trip->emplace_back(nodes[a], nodes[b], ke(a, b));
              if (c_trip != nullptr && !lumped) c_trip->emplace_back(nodes[a], nodes[b], ce(a, b));
            }
            if (c_lumped != nullptr && lumped) (*c_lumped)[nodes[a]] += ce.row(a).sum();
          }
        }
      }
    }
  }

  // Visit the four-node faces of every surface with 2×2 Gauss: visitor(surface, nodes,
  // shape values at the point, dA, h at the point, q at the point, T∞). surface 0..3 =
  // inner, outer, end_z0, end_zL.
  template <class Visitor>
  void faces(Visitor&& visit) const {
    const auto& g = fe.geometry();
    const auto inner_h = [&](int node) {
      return bcs.inner.h_node_W_per_m2K.empty() ? bcs.inner.convection.h_W_per_m2K
                                                : bcs.inner.h_node_W_per_m2K[node];
    };
    const auto inner_q = [&](int node) {
      return bcs.inner.flux_node_W_per_m2.empty() ? 0.0 : bcs.inner.flux_node_W_per_m2[node];
    };
    // Lateral surfaces: face over (θ, z) at radial layer k_r.
    for (int s = 0; s < 2; ++s) {
      const int kr = s == 0 ? 0 : g.n_r;
      const double r = fe.node_radius_m(kr);
      const ConvectionBc& c = s == 0 ? bcs.inner.convection : bcs.outer;
      for (int j = 0; j < g.n_z; ++j) {
        for (int i = 0; i < g.n_theta; ++i) {
          std::array<int, 4> nodes{};
          std::array<double, 4> hn{}, qn{};
          for (int a = 0; a < 4; ++a) {
            nodes[a] = fe.node_index(i + (a & 1), j + ((a >> 1) & 1), kr);
            hn[a] = s == 0 ? inner_h(nodes[a]) : c.h_W_per_m2K;  // inner nodes index = bore index
            qn[a] = s == 0 ? inner_q(nodes[a]) : 0.0;
          }
          for (double xz : kGaussPoints) {
            for (double xt : kGaussPoints) {
              std::array<double, 4> n{};
              double h = 0.0, q = 0.0;
              for (int a = 0; a < 4; ++a) {
                n[a] = lin(a & 1, xt) * lin((a >> 1) & 1, xz);
                h += n[a] * hn[a];
                q += n[a] * qn[a];
              }
              visit(s, nodes, n, r * dth * dz / 4.0, h, q, c.ambient_K);
            }
          }
        }
      }
    }
    // End faces: over (θ, r) at z = 0 or L.
    for (int s = 2; s < 4; ++s) {
      const int jz = s == 2 ? 0 : g.n_z;
      const ConvectionBc& c = s == 2 ? bcs.end_z0 : bcs.end_zL;
      for (int k = 0; k < g.n_r; ++k) {
        const double r0 = fe.node_radius_m(k);
        for (int i = 0; i < g.n_theta; ++i) {
          std::array<int, 4> nodes{};
          for (int a = 0; a < 4; ++a) nodes[a] = fe.node_index(i + (a & 1), jz, k + ((a >> 1) & 1));
          for (double xr : kGaussPoints) {
            const double r = r0 + 0.5 * (1.0 + xr) * dr;
            for (double xt : kGaussPoints) {
              std::array<double, 4> n{};
              for (int a = 0; a < 4; ++a) n[a] = lin(a & 1, xt) * lin((a >> 1) & 1, xr);
              visit(s, nodes, n, r * dth * dr / 4.0, c.h_W_per_m2K, 0.0, c.ambient_K);
            }
          }
        }
      }
    }
  }

  // Surface matrix H (∫ h N_a N_b dA) and load F (∫ (h T∞ + q) N_a dA).
  void surfaces(Triplets& h_trip, Eigen::VectorXd& f) const {
    faces([&](int, const std::array<int, 4>& nodes, const std::array<double, 4>& n, double da,
              double h, double q, double ambient) {
      for (int a = 0; a < 4; ++a) {
        f[nodes[a]] += (h * ambient + q) * n[a] * da;
        if (h == 0.0) continue;
        for (int b = 0; b < 4; ++b) h_trip.emplace_back(nodes[a], nodes[b], h * n[a] * n[b] * da);
      }
    });
  }
};

Assembly make_assembly(const CylinderThermalFe& fe, const ThermalMaterial& mat,
                       const ThermalBcs& bcs) {
  const auto& g = fe.geometry();
  return Assembly{fe,
                  mat,
                  bcs,
                  (g.outer_radius_m - g.inner_radius_m) / g.n_r,
                  2.0 * std::numbers::pi / g.n_theta,
                  g.length_m / g.n_z};
}

void check_size(const Eigen::VectorXd& v, int n, const char* name) {
  if (v.size() != n) {
    fail(std::string("thermal_fe: ") + name + " has " + std::to_string(v.size()) +
         " values; accepted: node_count() = " + std::to_string(n));
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || v[i] <= 0.0) {
      fail(std::string("thermal_fe: ") + name + "[" + std::to_string(i) + "] = " + num(v[i]) +
           " must be finite and > 0 (K)");
    }
  }
}

// Transient steps: the capacity term C/Δt makes the matrix well conditioned, so conjugate
// gradients with an incomplete-Cholesky preconditioner, started from the previous iterate,
// reach a relative residual of 1e-13 in tens of iterations — against seconds for a sparse
// direct factorisation on a 20 000-node mesh (measured: `ringguard thermal` on the optical
// engine's 72 × 60 × 4 mesh). A solve that does not converge falls back to the direct one.
Eigen::VectorXd solve_spd_iterative(const SparseMatrix& a, const Eigen::VectorXd& b,
                                    const Eigen::VectorXd& guess);

Eigen::VectorXd solve_spd(const SparseMatrix& a, const Eigen::VectorXd& b) {
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(a);
  if (ldlt.info() != Eigen::Success) {
    throw std::runtime_error("thermal_fe: LDLT factorisation failed (matrix not SPD?)");
  }
  return ldlt.solve(b);
}

Eigen::VectorXd solve_spd_iterative(const SparseMatrix& a, const Eigen::VectorXd& b,
                                    const Eigen::VectorXd& guess) {
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double>>
      cg;
  cg.setTolerance(1e-13);
  cg.setMaxIterations(2000);
  cg.compute(a);
  if (cg.info() == Eigen::Success) {
    Eigen::VectorXd x = cg.solveWithGuess(b, guess);
    if (cg.info() == Eigen::Success && x.allFinite()) return x;
  }
  return solve_spd(a, b);
}

// Picard iteration on the temperature dependence of the properties: `build(t, trip, rhs)`
// assembles the linear system at the iterate t; solve, repeat until max |ΔT| ≤ tolerance.
template <class Build>
Eigen::VectorXd picard(const ThermalSolverOptions& o, int n, const Eigen::VectorXd& start,
                       ThermalSolveReport* report, bool transient, Build&& build) {
  Eigen::VectorXd t = start;
  ThermalSolveReport rep;
  Triplets trip;
  Eigen::VectorXd rhs;
  for (int it = 0; it < o.max_picard_iterations; ++it) {
    build(t, trip, rhs);
    SparseMatrix a(n, n);
    a.setFromTriplets(trip.begin(), trip.end());
    const Eigen::VectorXd t_new = transient ? solve_spd_iterative(a, rhs, t) : solve_spd(a, rhs);
    rep.iterations = it + 1;
    rep.last_change_K = (t_new - t).cwiseAbs().maxCoeff();
    t = t_new;
    if (rep.last_change_K <= o.picard_tolerance_K) {
      rep.converged = true;
      break;
    }
  }
  if (report != nullptr) *report = rep;
  return t;
}

}  // namespace

Eigen::VectorXd CylinderThermalFe::solve_steady(const Eigen::VectorXd& initial_guess_K,
                                                ThermalSolveReport* report) const {
  const int n = node_count();
  check_size(initial_guess_K, n, "initial_guess_K");
  bool any_h = bcs_.inner.convection.h_W_per_m2K > 0.0 || bcs_.outer.h_W_per_m2K > 0.0 ||
               bcs_.end_z0.h_W_per_m2K > 0.0 || bcs_.end_zL.h_W_per_m2K > 0.0;
  if (!bcs_.inner.h_node_W_per_m2K.empty()) {
    any_h = bcs_.outer.h_W_per_m2K > 0.0 || bcs_.end_z0.h_W_per_m2K > 0.0 ||
            bcs_.end_zL.h_W_per_m2K > 0.0 ||
            std::any_of(bcs_.inner.h_node_W_per_m2K.begin(), bcs_.inner.h_node_W_per_m2K.end(),
                        [](double h) { return h > 0.0; });
  }
  if (!any_h) {
    fail(
        "thermal_fe: steady solve needs h_W_per_m2K > 0 on some surface (all adiabatic: "
        "singular)");
  }
  const Assembly as = make_assembly(*this, material_, bcs_);
  Triplets h_trip;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  as.surfaces(h_trip, f);

  return picard(options_, n, initial_guess_K, report, false,
                [&](const Eigen::VectorXd& t, Triplets& trip, Eigen::VectorXd& rhs) {
                  trip = h_trip;
                  as.volume(t, &trip, nullptr, false, nullptr);
                  rhs = f;
                });
}

Eigen::VectorXd CylinderThermalFe::step(const Eigen::VectorXd& temps_K, double dt_s,
                                        ThermalSolveReport* report) const {
  const int n = node_count();
  check_size(temps_K, n, "temps_K");
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    fail("thermal_fe: dt_s = " + num(dt_s) + " must be finite and > 0 (s)");
  }
  if (!material_.volumetric_heat_capacity_J_per_m3K) {
    fail("thermal_fe: material.volumetric_heat_capacity_J_per_m3K is empty (needed for step)");
  }
  const bool lumped = options_.capacity == CapacityMatrix::kLumped;
  const Assembly as = make_assembly(*this, material_, bcs_);
  Triplets h_trip;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  as.surfaces(h_trip, f);

  return picard(options_, n, temps_K, report, true,
                [&](const Eigen::VectorXd& t, Triplets& trip, Eigen::VectorXd& rhs) {
                  trip = h_trip;
                  Triplets c_trip;
                  Eigen::VectorXd c_lumped = Eigen::VectorXd::Zero(n);
                  as.volume(t, &trip, &c_trip, lumped, &c_lumped);
                  rhs = f;
                  if (lumped) {
                    for (int a = 0; a < n; ++a) {
                      trip.emplace_back(a, a, c_lumped[a] / dt_s);
                      rhs[a] += c_lumped[a] / dt_s * temps_K[a];
                    }
                  } else {
                    SparseMatrix c(n, n);
                    c.setFromTriplets(c_trip.begin(), c_trip.end());
                    rhs += (c * temps_K) / dt_s;
                    for (const auto& e : c_trip)
                      trip.emplace_back(e.row(), e.col(), e.value() / dt_s);
                  }
                });
}

SurfaceHeatFlows CylinderThermalFe::heat_flows(const Eigen::VectorXd& temps_K) const {
  check_size(temps_K, node_count(), "temps_K");
  const Assembly as = make_assembly(*this, material_, bcs_);
  SurfaceHeatFlows out;
  std::array<double, 4> conv{};
  as.faces([&](int s, const std::array<int, 4>& nodes, const std::array<double, 4>& n, double da,
               double h, double q, double ambient) {
    double t = 0.0;
    for (int a = 0; a < 4; ++a) t += n[a] * temps_K[nodes[a]];
    conv[static_cast<std::size_t>(s)] += h * (t - ambient) * da;
    out.flux_in_W += q * da;
  });
  out.convection_out_inner_W = conv[0];
  out.convection_out_outer_W = conv[1];
  out.convection_out_end_z0_W = conv[2];
  out.convection_out_end_zL_W = conv[3];
  return out;
}

ThermalLinearSystem CylinderThermalFe::linearise(double reference_temp_K,
                                                 std::span<const int> bore_zone_of_node,
                                                 int zone_count) const {
  if (!std::isfinite(reference_temp_K) || reference_temp_K <= 0.0) {
    fail("thermal_fe: reference_temp_K = " + num(reference_temp_K) + " must be finite and > 0 (K)");
  }
  if (!material_.volumetric_heat_capacity_J_per_m3K) {
    fail("thermal_fe: material.volumetric_heat_capacity_J_per_m3K is empty (needed for linearise)");
  }
  const std::size_t n_surf =
      static_cast<std::size_t>(geometry_.n_theta) * static_cast<std::size_t>(geometry_.n_z + 1);
  if (zone_count < 0) {
    fail("thermal_fe: zone_count = " + std::to_string(zone_count) + " must be >= 0");
  }
  if (bore_zone_of_node.size() != n_surf) {
    fail("thermal_fe: bore_zone_of_node has " + std::to_string(bore_zone_of_node.size()) +
         " values; accepted: n_theta*(n_z+1) = " + std::to_string(n_surf));
  }
  for (std::size_t i = 0; i < n_surf; ++i) {
    if (bore_zone_of_node[i] < -1 || bore_zone_of_node[i] >= zone_count) {
      fail("thermal_fe: bore_zone_of_node[" + std::to_string(i) +
           "] = " + std::to_string(bore_zone_of_node[i]) + "; accepted: -1 (no zone) or 0 .. " +
           std::to_string(zone_count - 1));
    }
  }
  const int n = node_count();
  const Assembly as = make_assembly(*this, material_, bcs_);
  const Eigen::VectorXd t_ref = Eigen::VectorXd::Constant(n, reference_temp_K);
  const bool lumped = options_.capacity == CapacityMatrix::kLumped;

  ThermalLinearSystem sys;
  sys.reference_temp_K = reference_temp_K;
  Triplets k_trip, c_trip, h_trip;
  Eigen::VectorXd c_lumped = Eigen::VectorXd::Zero(n);
  as.volume(t_ref, &k_trip, &c_trip, lumped, &c_lumped);
  sys.conduction_W_per_K.resize(n, n);
  sys.conduction_W_per_K.setFromTriplets(k_trip.begin(), k_trip.end());
  sys.capacity_J_per_K.resize(n, n);
  if (lumped) {
    c_trip.clear();
    for (int a = 0; a < n; ++a) c_trip.emplace_back(a, a, c_lumped[a]);
  }
  sys.capacity_J_per_K.setFromTriplets(c_trip.begin(), c_trip.end());

  sys.ambient_load_W_per_K = Eigen::MatrixXd::Zero(n, 4);
  sys.flux_load_W = Eigen::VectorXd::Zero(n);
  sys.zone_flux_load_m2 = Eigen::MatrixXd::Zero(n, zone_count);
  // Same face quadrature as surfaces(): the flux of the zone indicator is interpolated from
  // the nodes with the face shape functions, exactly as a per-node flux in step().
  as.faces([&](int s, const std::array<int, 4>& nodes, const std::array<double, 4>& nv, double da,
               double h, double q, double) {
    for (int a = 0; a < 4; ++a) {
      sys.ambient_load_W_per_K(nodes[a], s) += h * nv[a] * da;
      sys.flux_load_W[nodes[a]] += q * nv[a] * da;
      if (h != 0.0) {
        for (int b = 0; b < 4; ++b) h_trip.emplace_back(nodes[a], nodes[b], h * nv[a] * nv[b] * da);
      }
    }
    if (s != 0) return;
    for (int b = 0; b < 4; ++b) {  // the source node b's zone, interpolated by N_b
      const int zone = bore_zone_of_node[static_cast<std::size_t>(nodes[b])];
      if (zone < 0) continue;
      for (int a = 0; a < 4; ++a) sys.zone_flux_load_m2(nodes[a], zone) += nv[b] * nv[a] * da;
    }
  });
  sys.convection_W_per_K.resize(n, n);
  sys.convection_W_per_K.setFromTriplets(h_trip.begin(), h_trip.end());
  sys.zone_area_m2 = sys.zone_flux_load_m2.colwise().sum().transpose();
  return sys;
}

}  // namespace ringguard::offline
