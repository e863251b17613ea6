// Transient and steady 3-D heat conduction in the wall of a hollow cylinder (the sapphire
// liner), by finite elements. First piece of the sapphire-cylinder thermal issue: the
// temperature field (no stress). linearise() hands the assembled matrices at a reference
// temperature to the model reduction (thermal_rom.hpp).
//
// Equation. ρc(T) ∂T/∂t = ∇·(k(T) ∇T) in the wall r_i ≤ r ≤ r_o, 0 ≤ z ≤ L, 0 ≤ θ < 2π,
// with on each of the four surfaces (inner bore r = r_i, outer r = r_o, ends z = 0, z = L)
//     −k ∂T/∂n = h (T − T∞) − q,
// n the outward normal, h ≥ 0 the film coefficient (h = 0: adiabatic) and q the prescribed
// heat flux *into* the wall (inner bore only, per node: the ring's friction heat). No
// Dirichlet condition: fix a surface temperature with a very large h (error ≈ q/h).
//
// Discretisation ("exact-geometry" formulation, not chord-faceted isoparametric hexes).
// Structured mesh of n_theta × n_z × n_r hexahedra, uniform in θ (periodic: node n_theta is
// node 0), z and r. Each element is the exact cylindrical block [r_k, r_k+1] × [θ_i, θ_i+1] ×
// [z_j, z_j+1]; its 8 trilinear shape functions are trilinear in the reference coordinates
// (ξ, η, ζ) ∈ [−1, 1]³, which map affinely to (r, θ, z), and the physical map (r, θ, z) →
// (r cos θ, r sin θ, z) is exact. So ∇N = N,r e_r + N,θ/r e_θ + N,z e_z and dV = r dr dθ dz
// with no geometry error: the wall volume and surface areas are exact. 2×2×2 Gauss
// quadrature for the volume terms (k(T), ρc(T) and the 1/r metric evaluated at the Gauss
// points with T interpolated), 2×2 Gauss on the faces (exact for the bilinear h, q and T
// fields on the faces, the per-node h and q being interpolated with the same functions).
//
// Time integration: backward Euler, (C/Δt + K(T¹)) T¹ = C/Δt T⁰ + F, Picard iteration on
// the T-dependent k and ρc within each step. C is the row-sum lumped capacity matrix by
// default (positive, no spurious under/overshoot at short times); the consistent matrix is
// an option. Steady state: K(T) T = F by Picard iteration (k at the previous iterate).
// Linear solves (the matrix is symmetric positive definite): Eigen::SimplicialLDLT for the
// steady state; for transient steps conjugate gradients with an incomplete-Cholesky
// preconditioner from the previous iterate to a relative residual of 1e-13 (the capacity
// term keeps them well conditioned; 2000 iterations at most, then the direct solve).
//
// Node numbering: node(i_theta, j_z, k_r) = (k_r·(n_z+1) + j_z)·n_theta + i_theta, so the
// first n_theta·(n_z+1) nodes are the inner-bore surface nodes in the order the per-node
// inner arrays use: index j_z·n_theta + i_theta (θ fastest), θ_i = 2π i/n_theta, z_j = jL/n_z.
//
// Offline only: allocates, throws std::invalid_argument on bad input (the message names the
// value and the accepted range). All quantities SI; temperatures in K.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <functional>
#include <span>
#include <vector>

namespace ringguard::offline {

/// A property of temperature, piecewise linear through (T, value) points; held constant
/// beyond the first and last point (no extrapolation).
class LinearTable1d {
 public:
  /// temps_K strictly increasing, ≥ 2 points, all finite; values finite and > 0.
  LinearTable1d(std::vector<double> temps_K, std::vector<double> values);
  double operator()(double temp_K) const;

 private:
  std::vector<double> temps_K_;
  std::vector<double> values_;
};

struct CylinderGeometry {
  double inner_radius_m{0.0};  ///< bore radius r_i (m), > 0
  double outer_radius_m{0.0};  ///< r_o (m), > r_i
  double length_m{0.0};        ///< axial length L (m), > 0
  int n_theta{0};              ///< elements round the circumference, ≥ 3
  int n_z{0};                  ///< elements along the axis, ≥ 1
  int n_r{0};                  ///< elements through the wall, ≥ 1
};

struct ThermalMaterial {
  /// k(T) in W/(m·K), T in K; must return a finite value > 0 for the temperatures met.
  std::function<double(double)> conductivity_W_per_mK;
  /// ρ·c_p(T) in J/(m³·K), T in K; finite and > 0. Needed only for transient steps.
  std::function<double(double)> volumetric_heat_capacity_J_per_m3K;
};

/// Single-crystal sapphire from PHYSICS.md: k through 46/25/12.6 W/(m·K) at 0/100/400 °C
/// (piecewise linear, constant outside 273.15–673.15 K), ρc_p = 3980 kg/m³ × 780 J/(kg·K)
/// (the 20 °C value; the rise of c_p with T is not tabulated there and is left out).
ThermalMaterial sapphire_material();

struct ConvectionBc {
  double h_W_per_m2K{0.0};   ///< film coefficient (W/(m²·K)), ≥ 0; 0 = adiabatic
  double ambient_K{293.15};  ///< T∞ (K)
};

struct InnerSurfaceBc {
  ConvectionBc convection;  ///< uniform h and T∞ on the bore
  /// Empty: convection.h_W_per_m2K everywhere. Else n_theta·(n_z+1) values (W/(m²·K), ≥ 0),
  /// index j_z·n_theta + i_theta, replacing the uniform h (interpolated bilinearly).
  std::vector<double> h_node_W_per_m2K;
  /// Empty: no flux. Else n_theta·(n_z+1) values of the heat flux into the wall (W/m²),
  /// same indexing, interpolated bilinearly on the bore.
  std::vector<double> flux_node_W_per_m2;
};

struct ThermalBcs {
  InnerSurfaceBc inner;  ///< bore, r = r_i
  ConvectionBc outer;    ///< r = r_o
  ConvectionBc end_z0;   ///< z = 0
  ConvectionBc end_zL;   ///< z = L
};

enum class CapacityMatrix { kLumped, kConsistent };

struct ThermalSolverOptions {
  int max_picard_iterations{100};   ///< ≥ 1
  double picard_tolerance_K{1e-9};  ///< stop when max |ΔT| between iterates ≤ this (K), > 0
  CapacityMatrix capacity{CapacityMatrix::kLumped};
};

struct ThermalSolveReport {
  bool converged{false};      ///< Picard reached picard_tolerance_K
  int iterations{0};          ///< Picard iterations (linear solves) done
  double last_change_K{0.0};  ///< max |ΔT| of the last iteration (K)
};

/// Heat flows over the surfaces for a temperature field (W).
struct SurfaceHeatFlows {
  double flux_in_W{0.0};               ///< ∫ q dA over the bore (into the wall)
  double convection_out_inner_W{0.0};  ///< ∫ h (T − T∞) dA, leaving the wall, per surface
  double convection_out_outer_W{0.0};
  double convection_out_end_z0_W{0.0};
  double convection_out_end_zL_W{0.0};
  double convection_out_total_W() const {
    return convection_out_inner_W + convection_out_outer_W + convection_out_end_z0_W +
           convection_out_end_zL_W;
  }
};

/// The FE's equations linearised at a uniform reference temperature T_ref: k and ρc taken
/// at T_ref everywhere, so that
///     C dT/dt + (K + H) T = Σ_s A_s T∞_s + F_q + Z u,
/// which is exactly what step() solves when k and ρc are constant (backward Euler:
/// (C/Δt + K + H) T¹ = C/Δt T⁰ + F). Every matrix is assembled by the same quadrature as
/// step() and solve_steady(). N = node_count(); node numbering as the FE's.
struct ThermalLinearSystem {
  double reference_temp_K{0.0};
  /// K: ∫ k(T_ref) ∇N_a·∇N_b dV (W/K), N × N, symmetric positive semi-definite, K·1 = 0.
  Eigen::SparseMatrix<double> conduction_W_per_K;
  /// H: Σ over the four surfaces of ∫ h N_a N_b dA (W/K), N × N, symmetric PSD.
  Eigen::SparseMatrix<double> convection_W_per_K;
  /// C at ρc(T_ref) (J/K), N × N: diagonal for CapacityMatrix::kLumped, else consistent.
  Eigen::SparseMatrix<double> capacity_J_per_K;
  /// N × 4; column s = ∫ h_s N_a dA over surface s (W/K) — 0 inner, 1 outer, 2 end_z0,
  /// 3 end_zL — so column s × T∞_s is that surface's ambient load (W). H·1 = row sums.
  Eigen::MatrixXd ambient_load_W_per_K;
  /// ∫ q N_a dA of bcs().inner.flux_node_W_per_m2 (W), N; zero when that is empty.
  Eigen::VectorXd flux_load_W;
  /// N × n_zones; column z = ∫ q_z N_a dA for a unit flux (1 W/m²) on the bore nodes of
  /// zone z, bilinearly interpolated between nodes as the per-node flux of step() is (so
  /// a zone's flux fades over the element next to its edge) (W per W/m² = m²).
  Eigen::MatrixXd zone_flux_load_m2;
  /// Effective area of each zone (m²) = column sums of zone_flux_load_m2: a uniform flux
  /// q on zone z puts q × zone_area_m2[z] watts into the wall.
  Eigen::VectorXd zone_area_m2;
};

class CylinderThermalFe {
 public:
  /// Validates everything (throws std::invalid_argument); material callables must be set
  /// (the heat capacity may be empty if only steady solves are made).
  CylinderThermalFe(CylinderGeometry geometry, ThermalMaterial material, ThermalBcs bcs,
                    ThermalSolverOptions options = {});

  /// Replace the boundary conditions (e.g. a new friction-heat map), validated as above.
  void set_bcs(ThermalBcs bcs);

  const CylinderGeometry& geometry() const { return geometry_; }
  const ThermalBcs& bcs() const { return bcs_; }
  const ThermalMaterial& material() const { return material_; }
  int node_count() const;
  int node_index(int i_theta, int j_z, int k_r) const;
  double node_radius_m(int k_r) const;
  double node_theta_rad(int i_theta) const;
  double node_z_m(int j_z) const;

  /// Steady state K(T)·T = F from the initial guess (size node_count()), Picard on k(T).
  /// Throws std::invalid_argument when no surface has h > 0 (the problem is singular).
  Eigen::VectorXd solve_steady(const Eigen::VectorXd& initial_guess_K,
                               ThermalSolveReport* report = nullptr) const;

  /// One backward-Euler step of dt_s (s, > 0) from temps_K (size node_count()).
  Eigen::VectorXd step(const Eigen::VectorXd& temps_K, double dt_s,
                       ThermalSolveReport* report = nullptr) const;

  /// Surface heat flows of a field, by the same 2×2 Gauss face quadrature as the assembly.
  SurfaceHeatFlows heat_flows(const Eigen::VectorXd& temps_K) const;

  /// The system linearised at the uniform temperature reference_temp_K (K, finite, > 0),
  /// with the current bcs(), for model reduction. bore_zone_of_node partitions the bore
  /// nodes into heat-input zones: n_theta·(n_z+1) entries (index j_z·n_theta + i_theta, as
  /// the per-node inner arrays), each −1 (no zone) or in [0, zone_count); zone_count ≥ 0.
  /// Throws std::invalid_argument naming a bad value; the heat capacity callable must be set.
  ThermalLinearSystem linearise(double reference_temp_K, std::span<const int> bore_zone_of_node,
                                int zone_count) const;

 private:
  CylinderGeometry geometry_;
  ThermalMaterial material_;
  ThermalBcs bcs_;
  ThermalSolverOptions options_;
};

}  // namespace ringguard::offline
