// The ring's curved-beam FE (offline/ring_fe.hpp) against solutions it did not produce:
//  - closed ring, Fourier modes: the thin-ring modal compliance, from the statics of mode n
//    (N_n = qR/(n²−1), V_n = n·N_n, M_n = R·N_n) and complementary energy,
//        c_n = (R⁴/EI + R²/EA + n²R²/(κGA)) / (n² − 1)²,   c_0 = R²/EA,
//    whose inextensional limit is the classic R⁴/(EI(n²−1)²); the lumped FE load excites
//    the aliases m ≡ ±n (mod N), so the FE eigenvalue must equal Σ c_m over them exactly;
//  - closed ring under two diametral point loads: Castigliano's PR³/EI·(π/4 − 2/π) and
//    PR³/EI·(2/π − 1/2);
//  - split ring: a second formulation — the ring clamped at one tip is statically
//    determinate, so M, N, V follow from statics and the unit-load method integrated by
//    composite Simpson gives the flexibility, gauge-fixed the same way — and the classic
//    uniform-pressure free shape (1 + ½φ sin φ) and the handbook free-gap formula;
//  - dry fit: the Karush–Kuhn–Tucker conditions of the contact problem (which, the problem
//    being strictly convex, identify the unique solution), the conformability threshold
//    A* = λ_n·F_R of the closed ring, symmetry, and the ring's rigid float;
//  - the tension and free-gap pressure formulas by hand.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "ringguard/offline/ring_fe.hpp"
#include "tolerance.hpp"

namespace {

using ringguard::offline::DryFitStatus;
using ringguard::offline::RingFe;
using ringguard::offline::RingFeOptions;
using ringguard::offline::RingSection;
using ringguard::offline::RingTopology;
using ringguard::test::Tolerance;
constexpr double kPi = std::numbers::pi;

// Tolerance{abs, rel} without braces, which the comparison macros cannot take.
Tolerance tol(double abs, double rel) { return Tolerance{abs, rel}; }

// The optical engine's top ring (PHYSICS.md: bore 91 mm; width, thickness, steel assumed).
RingSection optical_ring() { return RingSection::for_bore(0.091, 1.2e-3, 3.5e-3, 210e9, 0.3); }

RingFeOptions closed(bool shear) { return RingFeOptions{RingTopology::kClosed, shear}; }
RingFeOptions split(bool shear) { return RingFeOptions{RingTopology::kSplitAtAntiThrust, shear}; }

// Modal compliance per unit centroid length load (m per N/m), derived in the file comment.
double modal_compliance(const RingSection& s, int m, bool shear) {
  const double r = s.mean_radius_m;
  const double ei = s.youngs_modulus_Pa * s.second_moment_m4();
  const double ea = s.youngs_modulus_Pa * s.area_m2();
  const double kga = 5.0 / 6.0 * s.shear_modulus_Pa() * s.area_m2();
  if (m == 0) return r * r / ea;
  const double n2 = static_cast<double>(m) * m;
  const double num = r * r * r * r / ei + r * r / ea + (shear ? n2 * r * r / kga : 0.0);
  return num / ((n2 - 1.0) * (n2 - 1.0));
}

// Amplitude of a nodal field along cos(nφ_j) (least squares).
double cos_amplitude(const Eigen::VectorXd& u, int n) {
  double num = 0.0, den = 0.0;
  const int nodes = static_cast<int>(u.size());
  for (int j = 0; j < nodes; ++j) {
    const double c = std::cos(n * 2.0 * kPi * j / nodes);
    num += u(j) * c;
    den += c * c;
  }
  return num / den;
}

Eigen::VectorXd cos_load(int nodes, int n, double amplitude) {
  Eigen::VectorXd w(nodes);
  for (int j = 0; j < nodes; ++j) w(j) = amplitude * std::cos(n * 2.0 * kPi * j / nodes);
  return w;
}

// Σ c_m over the harmonics a point-load train sampling cos(nφ) at N nodes excites, with the
// weights of its Fourier series: m ≡ ±n (mod N) for n ≥ 1; c_0 + 2·Σ_k c_{kN} for n = 0. The
// tail beyond k = K, where shear makes c_m ≈ (R²/κGA)/m², is added in closed form
// (Σ_{k>K} 1/(k + x)² ≈ 1/(K + ½ + x)).
double alias_sum(const RingSection& s, int nodes, int n, bool shear) {
  constexpr int kTerms = 20000;
  const double a =
      shear ? s.mean_radius_m * s.mean_radius_m / (5.0 / 6.0 * s.shear_modulus_Pa() * s.area_m2())
            : 0.0;
  const double nn = static_cast<double>(nodes) * nodes;
  const double x = static_cast<double>(n) / nodes;
  if (n == 0) {
    double sum = modal_compliance(s, 0, shear);
    for (int k = 1; k <= kTerms; ++k) sum += 2.0 * modal_compliance(s, k * nodes, shear);
    return sum + 2.0 * a / (nn * (kTerms + 0.5));
  }
  double sum = 0.0;
  for (int k = 0; k <= kTerms; ++k) {
    sum +=
        modal_compliance(s, k * nodes + n, shear) + modal_compliance(s, (k + 1) * nodes - n, shear);
  }
  return sum + a / nn * (1.0 / (kTerms + 0.5 + x) + 1.0 / (kTerms + 1.5 - x));
}

Eigen::MatrixXd projector(const Eigen::MatrixXd& e) {
  const int n = static_cast<int>(e.rows());
  return Eigen::MatrixXd::Identity(n, n) - e * (e.transpose() * e).inverse() * e.transpose();
}

// ---------------------------------------------------------------- closed ring, modes

TEST(RingFe, ClosedRingModesMatchInextensionalThinRingTheory) {
  const RingSection s = optical_ring();
  const RingFe fe(s, 91, closed(false));
  const double w0 = 100.0;                                     // N/m of face circumference
  const double q0 = w0 * s.face_radius_m() / s.mean_radius_m;  // per centroid length
  const double ei = s.youngs_modulus_Pa * s.second_moment_m4();
  const double r4 = std::pow(s.mean_radius_m, 4);
  std::printf("closed ring, Euler-Bernoulli, N = 91: FE vs R^4/(EI (n^2-1)^2)\n");
  for (int n = 2; n <= 8; ++n) {
    const Eigen::VectorXd u = fe.compliance() * cos_load(91, n, w0);
    const double amp = cos_amplitude(u, n);
    const double theory = q0 * r4 / (ei * (n * n - 1.0) * (n * n - 1.0));
    std::printf("  n = %d  u = %.6e m  theory %.6e m  error %+.3e\n", n, amp, theory,
                amp / theory - 1.0);
    EXPECT_CLOSE(amp, theory, tol(0.0, 0.01)) << "n = " << n;
    // The response is the pure mode (circulant C): no other harmonic in it.
    EXPECT_ALL_CLOSE(std::span<const double>(u.data(), 91),
                     std::span<const double>(cos_load(91, n, amp).data(), 91),
                     tol(1e-9 * std::abs(amp), 0.0));
  }
}

// Leading-order aliasing error of the lumped load at harmonic n on N nodes (closed form in
// the section constants, independent of the FE): Σ_{k≥1} (ĉ_{kN−n} + ĉ_{kN+n}) / c_n with
// the large-m modal compliance ĉ_m = R⁴/(EI·m⁴) + R²/(κGA·m²) (shear) — c_m without the −1 in
// (m² − 1)² and without R²/EA, so it is accurate to ≈ 2/(N − n)² + I/(AR²) relatively.
double alias_error_leading(const RingSection& s, int nodes, int n, bool shear) {
  const double r = s.mean_radius_m;
  const double bend = std::pow(r, 4) / (s.youngs_modulus_Pa * s.second_moment_m4());
  const double a = shear ? r * r / (5.0 / 6.0 * s.shear_modulus_Pa() * s.area_m2()) : 0.0;
  auto c_hat = [&](double m) { return bend / (m * m * m * m) + a / (m * m); };
  constexpr int kTerms = 4000;
  double sum = 0.0;
  for (int k = 1; k <= kTerms; ++k) {
    sum += c_hat(static_cast<double>(k) * nodes - n) + c_hat(static_cast<double>(k) * nodes + n);
  }
  sum += 2.0 * a / (static_cast<double>(nodes) * nodes * (kTerms + 0.5));  // shear tail
  return sum / modal_compliance(s, n, shear);
}

TEST(RingFe, ClosedRingModesConvergeToContinuumTheory) {
  // The element is exact, so the FE's whole error against the continuum c_n is the aliasing
  // of the lumped load (harmonics kN ± n), which the closed form above predicts: O(N⁻⁴) for
  // bending, O(N⁻²) once shear dominates c_m at m ≈ N (2.5e-3 at n = 8, N = 91 — the
  // k ≥ 2 aliases add ~60 % to the first pair's (c_{N−n} + c_{N+n})/c_n).
  const RingSection s = optical_ring();
  const double w0 = 100.0;
  const double q0 = w0 * s.face_radius_m() / s.mean_radius_m;
  const double i_over_ar2 = s.second_moment_m4() / (s.area_m2() * std::pow(s.mean_radius_m, 2));
  for (const bool shear : {false, true}) {
    std::printf("closed ring, %s: |FE/c_n - 1| for a sampled cos(n phi) load (predicted)\n",
                shear ? "Timoshenko (shear)" : "Euler-Bernoulli");
    std::printf(
        "   n        N=45                  N=91                  N=181          "
        "order(45-91) order(91-181)\n");
    const int grids[3] = {45, 91, 181};
    std::vector<RingFe> fes;
    for (const int nodes : grids) fes.emplace_back(s, nodes, closed(shear));
    for (const int n : {2, 4, 6, 8}) {
      double err[3];
      for (int g = 0; g < 3; ++g) {
        const double amp = cos_amplitude(
            fes[static_cast<std::size_t>(g)].compliance() * cos_load(grids[g], n, w0), n);
        err[g] = amp / (q0 * modal_compliance(s, n, shear)) - 1.0;
        const double predicted = alias_error_leading(s, grids[g], n, shear);
        const double dn = grids[g] - n;
        // Rounding floor 1e-9 (C is accurate to ~1e-10 of its largest entry).
        EXPECT_CLOSE(err[g], predicted, tol(1e-9, 2.0 / (dn * dn) + 2.0 * i_over_ar2))
            << "N = " << grids[g] << " n = " << n << " shear " << shear;
      }
      const double p1 = std::log(err[0] / err[1]) / std::log(91.0 / 45.0);
      const double p2 = std::log(err[1] / err[2]) / std::log(181.0 / 91.0);
      std::printf("  %2d  %.3e (%.3e)  %.3e (%.3e)  %.3e (%.3e)   %.2f         %.2f\n", n, err[0],
                  alias_error_leading(s, 45, n, shear), err[1],
                  alias_error_leading(s, 91, n, shear), err[2],
                  alias_error_leading(s, 181, n, shear), p1, p2);
      EXPECT_GT(err[2], 0.0);  // aliases add compliance
      // Aliasing of the lumped load: O(N^-4) for bending, O(N^-2) once shear dominates c_m.
      EXPECT_GT(p2, shear ? 1.9 : 3.8) << "n = " << n;
      EXPECT_LT(err[2], err[1]);
    }
  }
}

TEST(RingFe, ClosedRingEigenvaluesEqualTheAliasSum) {
  // The element is exact for the beam theory, so with lumped loads the FE mode n is the
  // continuum response to the nodal point-load train: Σ c_m over m ≡ ±n (mod N).
  const RingSection s = optical_ring();
  for (const bool shear : {false, true}) {
    for (const int nodes : {45, 91}) {
      const RingFe fe(s, nodes, closed(shear));
      for (const int n : {0, 2, 3, 5, 8, 13}) {
        const double sum = alias_sum(s, nodes, n, shear);
        const double q_per_w = s.face_radius_m() / s.mean_radius_m;
        const double amp = cos_amplitude(fe.compliance() * cos_load(nodes, n, 1.0), n);
        EXPECT_CLOSE(amp, q_per_w * sum, tol(0.0, 1e-8))
            << "N = " << nodes << " n = " << n << " shear " << shear;
      }
    }
  }
}

// Nodal breathing of the closed ring under a uniform face pressure p applied as the FE's
// lumped nodal loads (m). Continuum: w = p·b per unit face length, a force p·b·R_f per radian,
// hoop force p·b·R_f, so u = p·R·R_f/(E·a) = q·c_0 (q = w·R_f/R, c_0 = R²/EA). The nodal point
// loads also excite the harmonics kN (k ≥ 1), each with weight 2 (the Fourier series of a
// point-load train), which add the local indentation under each load:
//     u_node = q·(c_0 + 2·Σ_k c_{kN}) ≈ p·R·R_f/(E·a)·(1 + 2ζ(2)·EA/(κGA·N²) + 2ζ(4)·AR²/(I·N⁴)),
// with c_m → R²/(κGA·m²) + R⁴/(EI·m⁴) (m = kN ≫ 1) and ζ(2) = π²/6, ζ(4) = π⁴/90. The terms
// this drops are ≈ 2ζ(4)·(2EA/κGA + 1)/N⁴ ≈ 2.4e-7 relative at N = 91.
double closed_ring_nodal_breathing_m(const RingSection& s, int nodes, double pressure_Pa,
                                     bool shear) {
  const double ea_over_kga = shear ? s.youngs_modulus_Pa / (5.0 / 6.0 * s.shear_modulus_Pa()) : 0.0;
  const double ar2_over_i = s.area_m2() * std::pow(s.mean_radius_m, 2) / s.second_moment_m4();
  const double n2 = static_cast<double>(nodes) * nodes;
  const double aliases =
      kPi * kPi / 3.0 * ea_over_kga / n2 + std::pow(kPi, 4) / 45.0 * ar2_over_i / (n2 * n2);
  return pressure_Pa * s.mean_radius_m * s.face_radius_m() /
         (s.youngs_modulus_Pa * s.radial_thickness_m) * (1.0 + aliases);
}

TEST(RingFe, ClosedRingBreathingUnderFacePressure) {
  const RingSection s = optical_ring();
  const double p = 1e6;
  const double continuum =
      p * s.mean_radius_m * s.face_radius_m() / (s.youngs_modulus_Pa * s.radial_thickness_m);
  for (const bool shear : {false, true}) {
    const RingFe fe(s, 91, closed(shear));
    const Eigen::VectorXd u = fe.compliance() * Eigen::VectorXd::Constant(91, p * s.axial_width_m);
    const double expected = closed_ring_nodal_breathing_m(s, 91, p, shear);
    for (int j = 0; j < 91; ++j) EXPECT_CLOSE(u(j), expected, tol(0.0, 1e-6)) << j;
    std::printf(
        "breathing (%s): FE %.7e m, p R R_f/(E a) %.7e m (FE %+.3e), with the "
        "point-load aliases %.7e m (FE %+.2e)\n",
        shear ? "shear" : "EB", u(0), continuum, u(0) / continuum - 1.0, expected,
        u(0) / expected - 1.0);
  }
}

TEST(RingFe, ClosedRingDiametralLoadsMatchCastigliano) {
  // Two inward point loads P at φ = 0 and π (N divisible by 4, so nodes sit at ±π/2 too).
  // Castigliano on the quarter ring with the FE's energy ∫(M²/EI + N²/EA + V²/κGA) ds: the
  // redundant moment follows from ∂U/∂M₀ = 0, M(θ) = PR/2·(|sin θ| − 2/π), N = −P/2·|sin θ|,
  // V = P/2·cos θ (θ from a load), and the unit-load method gives
  //   loaded diameter:    −ΔD = PR³/EI·(π/4 − 2/π) + π/4·PR/EA + π/4·PR/κGA,
  //   other diameter:     +ΔD = PR³/EI·(2/π − 1/2) − PR/(2EA) + PR/(2κGA).
  // The N²/EA term is (π/4)·I/(AR²)/(π/4 − 2/π) = 2.8e-3 of the bending term on the loaded
  // diameter for this section, so it must be kept. The element is exact and the loads sit
  // on nodes, so the FE matches to rounding at any N, even the coarsest.
  const RingSection s = optical_ring();
  const double r = s.mean_radius_m;
  const double ei = s.youngs_modulus_Pa * s.second_moment_m4();
  const double ea = s.youngs_modulus_Pa * s.area_m2();
  const double kga = 5.0 / 6.0 * s.shear_modulus_Pa() * s.area_m2();
  const double force = 10.0;  // N
  for (const bool shear : {false, true}) {
    for (const int nodes : {8, 92}) {
      const RingFe fe(s, nodes, closed(shear));
      Eigen::VectorXd w = Eigen::VectorXd::Zero(nodes);
      w(0) = w(nodes / 2) = -force / fe.node_load_length_m();
      const Eigen::VectorXd u = fe.compliance() * w;
      const double loaded = -(force * r * r * r / ei * (kPi / 4 - 2 / kPi) +
                              kPi / 4 * force * r / ea + (shear ? kPi / 4 * force * r / kga : 0.0));
      const double other = force * r * r * r / ei * (2 / kPi - 0.5) - force * r / (2 * ea) +
                           (shear ? force * r / (2 * kga) : 0.0);
      EXPECT_CLOSE(u(0) + u(nodes / 2), loaded, tol(0.0, 1e-8))
          << "N = " << nodes << " shear " << shear;
      EXPECT_CLOSE(u(nodes / 4) + u(3 * nodes / 4), other, tol(0.0, 1e-8))
          << "N = " << nodes << " shear " << shear;
    }
  }
}

// ---------------------------------------------------------------- structure of C

TEST(RingFe, ComplianceIsSymmetricSemiDefiniteWithTranslationNullSpace) {
  const RingSection s = optical_ring();
  for (const RingTopology topo : {RingTopology::kClosed, RingTopology::kSplitAtAntiThrust}) {
    const RingFe fe(s, 91, RingFeOptions{topo, true});
    const Eigen::MatrixXd& c = fe.compliance();
    const double cmax = c.cwiseAbs().maxCoeff();
    EXPECT_LT((c - c.transpose()).cwiseAbs().maxCoeff(), 1e-14 * cmax);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c);
    const Eigen::VectorXd& lam = eig.eigenvalues();  // ascending
    const double lmax = lam(90);
    EXPECT_LT(std::abs(lam(0)), 1e-12 * lmax);
    EXPECT_LT(std::abs(lam(1)), 1e-12 * lmax);
    EXPECT_GT(lam(2), 1e-7 * lmax);
    // The null vectors span {cos φ_j, sin φ_j}.
    const Eigen::MatrixXd p = projector(fe.translation_basis());
    EXPECT_LT((p * eig.eigenvectors().leftCols(2)).norm(), 1e-8);
    // n = 1 content removed: C·cos = C·sin = 0 and Eᵀ·C = 0.
    EXPECT_LT((c * fe.translation_basis()).cwiseAbs().maxCoeff(), 1e-12 * cmax * 91);
    EXPECT_LT((fe.translation_basis().transpose() * c).cwiseAbs().maxCoeff(), 1e-12 * cmax * 91);
    std::printf("%s: lambda_max %.3e, lambda_3 %.3e, |lambda_1,2| %.1e %.1e (m per N/m)\n",
                topo == RingTopology::kClosed ? "closed" : "split", lmax, lam(2), lam(0), lam(1));
  }
}

TEST(RingFe, ClosedRingIsRotationallyInvariant) {
  const RingFe fe(optical_ring(), 91, closed(true));
  const Eigen::MatrixXd& c = fe.compliance();
  const double cmax = c.cwiseAbs().maxCoeff();
  for (int i = 0; i < 91; ++i) {
    for (int j = 0; j < 91; ++j) {
      const int d = ((i - j) % 91 + 91) % 91;
      ASSERT_NEAR(c(i, j), c(d, 0), 1e-10 * cmax) << i << "," << j;
      ASSERT_NEAR(c(d, 0), c((91 - d) % 91, 0), 1e-10 * cmax) << d;
    }
  }
}

TEST(RingFe, SplitRingIsMirrorSymmetricAboutThrustAxis) {
  const RingFe fe(optical_ring(), 91, split(true));
  const Eigen::MatrixXd& c = fe.compliance();
  const double cmax = c.cwiseAbs().maxCoeff();
  for (int i = 0; i < 91; ++i) {
    for (int j = 0; j < 91; ++j) {
      ASSERT_NEAR(c(i, j), c((91 - i) % 91, (91 - j) % 91), 1e-10 * cmax) << i << "," << j;
    }
  }
  // And it is not rotationally invariant: the tips are far softer than the back.
  EXPECT_GT(c(45, 45), 3.0 * c(0, 0));
}

// ---------------------------------------------------------------- split ring

// Second formulation: clamp tip A (node (N+1)/2), integrate the statically determinate
// resultants from the loads between each section and the free tip B (composite Simpson),
// unit-load method, then the same gauge (P·G·P) and nodal-load scaling.
Eigen::MatrixXd split_ring_by_statics(const RingSection& s, int nodes, bool shear) {
  const double r = s.mean_radius_m;
  const double ei = s.youngs_modulus_Pa * s.second_moment_m4();
  const double ea = s.youngs_modulus_Pa * s.area_m2();
  const double kga = 5.0 / 6.0 * s.shear_modulus_Pa() * s.area_m2();
  const double beta = 2.0 * kPi / nodes;
  const int first = (nodes + 1) / 2;  // tip A, arc index 0
  auto angle = [&](int k) { return (first + k) * beta; };
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(nodes, nodes);  // arc order
  constexpr int kSub = 32;                                  // Simpson subintervals per element
  std::vector<double> mm(nodes), nn(nodes), vv(nodes);
  for (int e = 0; e + 1 < nodes; ++e) {
    for (int q = 0; q <= kSub; ++q) {
      const double wq = (q == 0 || q == kSub ? 1.0 : (q % 2 ? 4.0 : 2.0)) * beta / kSub / 3.0;
      const double phi = angle(e) + beta * q / kSub;
      const double px = r * std::cos(phi), py = r * std::sin(phi);
      for (int k = e + 1; k < nodes; ++k) {
        const double fx = std::cos(angle(k)), fy = std::sin(angle(k));
        mm[k] = (r * fx - px) * fy - (r * fy - py) * fx;
        nn[k] = -fx * std::sin(phi) + fy * std::cos(phi);
        vv[k] = fx * std::cos(phi) + fy * std::sin(phi);
      }
      for (int k1 = e + 1; k1 < nodes; ++k1) {
        for (int k2 = e + 1; k2 < nodes; ++k2) {
          double v = mm[k1] * mm[k2] / ei + nn[k1] * nn[k2] / ea;
          if (shear) v += vv[k1] * vv[k2] / kga;
          g(k1, k2) += wq * r * v;
        }
      }
    }
  }
  Eigen::MatrixXd global(nodes, nodes);
  for (int k1 = 0; k1 < nodes; ++k1) {
    for (int k2 = 0; k2 < nodes; ++k2) {
      global((first + k1) % nodes, (first + k2) % nodes) = g(k1, k2);
    }
  }
  Eigen::MatrixXd e(nodes, 2);
  for (int j = 0; j < nodes; ++j) e.row(j) << std::cos(j * beta), std::sin(j * beta);
  const Eigen::MatrixXd p = projector(e);
  return (2.0 * kPi * s.face_radius_m() / nodes) * (p * global * p);
}

TEST(RingFe, SplitRingMatchesStaticallyDeterminateSecondFormulation) {
  const RingSection s = optical_ring();
  for (const bool shear : {false, true}) {
    for (const int nodes : {45, 91}) {
      const RingFe fe(s, nodes, split(shear));
      const Eigen::MatrixXd ref = split_ring_by_statics(s, nodes, shear);
      const double diff = (fe.compliance() - ref).cwiseAbs().maxCoeff();
      const double scale = ref.cwiseAbs().maxCoeff();
      std::printf("split ring N = %d %s: max |C_FE - C_statics| / max |C| = %.2e\n", nodes,
                  shear ? "shear" : "EB", diff / scale);
      EXPECT_LT(diff, 1e-9 * scale);
    }
  }
}

TEST(RingFe, SplitRingFreeShapeIsTheClassicUniformPressureShape) {
  // Thin theory: M = p_e·b·R_f·R·(1 + cos φ) from the gap, u'' + u = R²M/EI, so
  // u = p_e·b·R_f·R³/EI·(1 + ½φ sin φ) + translation, φ ∈ (−π, π).
  const RingSection s = optical_ring();
  const double pe = 0.2e6;
  const RingFe fe(s, 91, split(false));
  const Eigen::VectorXd free_shape = fe.free_shape_for_uniform_pressure(pe);
  const double scale = pe * s.axial_width_m * s.face_radius_m() * std::pow(s.mean_radius_m, 3) /
                       (s.youngs_modulus_Pa * s.second_moment_m4());
  Eigen::VectorXd classic(91);
  for (int j = 0; j < 91; ++j) {
    const double phi = std::remainder(fe.node_angle_rad(j), 2.0 * kPi);
    classic(j) = scale * (1.0 + 0.5 * phi * std::sin(phi));
  }
  classic = projector(fe.translation_basis()) * classic;
  const double err = (free_shape - classic).cwiseAbs().maxCoeff() / classic.cwiseAbs().maxCoeff();
  std::printf(
      "split free shape (p_e = 0.2 MPa): max %.4e m at the tips %.4e m; max dev from "
      "classic %.2e of max\n",
      free_shape.maxCoeff(), free_shape(45), err);
  EXPECT_LT(err, 0.01);
  // Free gap: FE tip separation vs the handbook formula inverted, m = 3π p_e b R_f R³/EI.
  const double m_formula = 3.0 * kPi * scale;
  const double m_fe = fe.free_gap_change_m(pe);
  std::printf("free gap at p_e = 0.2 MPa: FE %.5e m, 3 pi p b R_f R^3/EI %.5e m (%+.2e)\n", m_fe,
              m_formula, m_fe / m_formula - 1.0);
  EXPECT_CLOSE(m_fe, m_formula, tol(0.0, 0.01));
  EXPECT_CLOSE(RingFe::elastic_pressure_from_free_gap(m_fe, s, 2.0 * s.face_radius_m()), pe,
               tol(0.0, 0.01));
  // The closed ring's free shape is a circle larger by the breathing; it has no gap.
  const RingFe closed_fe(s, 91, closed(true));
  const Eigen::VectorXd circle = closed_fe.free_shape_for_uniform_pressure(pe);
  EXPECT_CLOSE(circle.minCoeff(), circle.maxCoeff(), tol(0.0, 1e-9));
  EXPECT_TRUE(std::isnan(closed_fe.free_gap_change_m(pe)));
}

// ---------------------------------------------------------------- dry fit

// KKT of the contact problem: feasibility, complementarity, force balance, stationarity
// (h recomputed from c and T with the compliance).
void expect_kkt(const RingFe& fe, const RingFe::DryFit& fit, const Eigen::VectorXd& d, double f_r) {
  ASSERT_TRUE(fit.converged) << ringguard::offline::to_string(fit.status);
  const int n = fe.nodes();
  const Eigen::VectorXd fr = Eigen::VectorXd::Constant(n, f_r);
  const Eigen::VectorXd h = d - fe.compliance() * (fr - fit.contact_load_N_per_m) -
                            fe.translation_basis() * fit.translation_m;
  const double hscale = std::max(d.cwiseAbs().maxCoeff(), 1e-6);
  for (int j = 0; j < n; ++j) {
    EXPECT_GE(fit.clearance_m(j), 0.0) << j;
    EXPECT_GE(fit.contact_load_N_per_m(j), 0.0) << j;
    EXPECT_EQ(fit.clearance_m(j) * fit.contact_load_N_per_m(j), 0.0) << j;
    EXPECT_NEAR(fit.clearance_m(j), h(j), 1e-9 * hscale) << j;
  }
  const Eigen::Vector2d net = fe.translation_basis().transpose() * (fr - fit.contact_load_N_per_m);
  EXPECT_LT(net.norm(), 1e-9 * f_r * n);
  EXPECT_LT(fit.max_force_imbalance_N, 1e-9 * f_r * fe.node_load_length_m() * n);
}

TEST(RingFe, FreeShapeInRoundBoreGivesUniformContact) {
  const RingSection s = optical_ring();
  const double pe = 0.2e6;
  for (const RingTopology topo : {RingTopology::kSplitAtAntiThrust, RingTopology::kClosed}) {
    const RingFe fe(s, 91, RingFeOptions{topo, true});
    for (const double back : {0.0, 1.5e6}) {
      const Eigen::VectorXd d = Eigen::VectorXd::Zero(91);
      const RingFe::DryFit fit = fe.dry_fit(d, pe, back);
      expect_kkt(fe, fit, d, (pe + back) * s.axial_width_m);
      EXPECT_EQ(fit.iterations, 1);
      for (int j = 0; j < 91; ++j) {
        EXPECT_EQ(fit.clearance_m(j), 0.0);
        EXPECT_CLOSE(fit.contact_load_N_per_m(j), (pe + back) * s.axial_width_m, tol(0.0, 1e-9));
      }
    }
  }
}

TEST(RingFe, ClosedRingConformsBelowThresholdAndOpensAtBulgesAbove) {
  // Closed ring, N = 90 (so an order-n pattern repeats every 90/n nodes). In contact
  // everywhere, C(F_R − c) = d gives c = F_R − (A/λ_n) cos nφ: contact holds while
  // A ≤ A* = λ_n·F_R, λ_n the mode-n compliance (≈ c_n·R_f/R).
  const RingSection s = optical_ring();
  const int nodes = 90;
  const RingFe fe(s, nodes, closed(true));
  const double pe = 0.2e6, back = 0.0, f_r = (pe + back) * s.axial_width_m;
  for (const int n : {2, 3, 5}) {
    const double lambda = cos_amplitude(fe.compliance() * cos_load(nodes, n, 1.0), n);
    EXPECT_CLOSE(lambda, modal_compliance(s, n, true) * s.face_radius_m() / s.mean_radius_m,
                 tol(0.0, 2e-3));
    const double a_star = lambda * f_r;
    // Below the threshold: all touching, loads by the closed form.
    {
      const Eigen::VectorXd d = cos_load(nodes, n, 0.9 * a_star);
      const RingFe::DryFit fit = fe.dry_fit(d, pe, back);
      expect_kkt(fe, fit, d, f_r);
      EXPECT_EQ(fit.iterations, 1);
      const Eigen::VectorXd expected =
          Eigen::VectorXd::Constant(nodes, f_r) - cos_load(nodes, n, 0.9 * f_r);
      for (int j = 0; j < nodes; ++j) {
        EXPECT_EQ(fit.clearance_m(j), 0.0) << j;
        EXPECT_NEAR(fit.contact_load_N_per_m(j), expected(j), 1e-9 * f_r) << j;
      }
    }
    // Above: gaps open where the bore bulges (cos nφ = 1), contact stays where it is
    // smallest (cos nφ = −1); n-fold symmetric.
    {
      const Eigen::VectorXd d = cos_load(nodes, n, 2.0 * a_star);
      const RingFe::DryFit fit = fe.dry_fit(d, pe, back);
      expect_kkt(fe, fit, d, f_r);
      int off = 0;
      for (int j = 0; j < nodes; ++j) off += fit.clearance_m(j) > 0.0;
      std::printf(
          "closed N = 90, n = %d, A = 2 A* = %.3e m: %d iterations, %d nodes off, "
          "max clearance %.3e m\n",
          n, 2.0 * a_star, fit.iterations, off, fit.clearance_m.maxCoeff());
      EXPECT_GT(fit.clearance_m(0), 0.0);
      EXPECT_GT(fit.contact_load_N_per_m(nodes / (2 * n)), 0.0);
      EXPECT_EQ(off % n, 0);
      const int shift = nodes / n;
      for (int j = 0; j < nodes; ++j) {
        EXPECT_NEAR(fit.clearance_m(j), fit.clearance_m((j + shift) % nodes), 1e-9 * a_star);
        EXPECT_NEAR(fit.contact_load_N_per_m(j), fit.contact_load_N_per_m((j + shift) % nodes),
                    1e-9 * f_r);
      }
      EXPECT_NEAR(fit.translation_m.norm(), 0.0, 1e-9 * a_star);
    }
  }
}

// Angular distance of node j from the split ring's gap at φ = π (rad).
double distance_from_gap_rad(const RingFe& fe, int j) {
  return std::abs(std::remainder(fe.node_angle_rad(j) - kPi, 2.0 * kPi));
}

TEST(RingFe, SplitRingInOrderFourBore) {
  // d = A cos 4φ. Away from its tips the split ring conforms as the closed ring does, with the
  // load F_R − (A/λ₄)·cos 4φ, λ₄ the closed ring's mode-4 compliance (the continuum alias sum
  // of the nodal load train, ≈ c₄·R_f/R): each touching node acts as a support, and a
  // disturbance from the tips decays by 2 − √3 per node (three-moment equation), i.e. to
  // ~1e-13 over the 22 nodes to φ = ±π/2. The back (|φ| ≤ 3π/4) stays in contact while
  // A < A* = λ₄·F_R ≈ 4.6 µm, the closed ring's threshold. The free tips, though, cannot
  // carry the end moment M = EI(n² − 1)A/R² that conforming needs: the nodal loads supply it
  // as a force pair ±M/Δs per node (±M/Δs² per unit length, Δs = 2πR/N), so the tips carry a
  // concentrated load and the nodes behind them lift once M/Δs² > F_R, i.e. for
  // A > A_tip ≈ F_R·Δs²·R²/(EI(n² − 1)) ≈ 0.3 µm at N = 91 (→ 0 as N → ∞: in the continuum a
  // free tip lifts for any A). A = 0.1 µm ≈ A_tip/3 and 1 µm ≈ 3·A_tip bracket it.
  const RingSection s = optical_ring();
  const RingFe fe(s, 91, split(true));
  const double pe = 0.2e6, f_r = pe * s.axial_width_m;
  const double r = s.mean_radius_m;
  const double ei = s.youngs_modulus_Pa * s.second_moment_m4();
  const double lambda4 = alias_sum(s, 91, 4, true) * s.face_radius_m() / r;
  const double ds = 2.0 * kPi * r / 91;
  const double a_tip = f_r * ds * ds * r * r / (ei * 15.0);
  std::printf("split N = 91, n = 4: A* = lambda_4 F_R = %.3e m, A_tip = %.3e m\n", lambda4 * f_r,
              a_tip);
  for (const double amp : {0.1e-6, 1e-6, 10e-6}) {
    const Eigen::VectorXd d = cos_load(91, 4, amp);
    const RingFe::DryFit fit = fe.dry_fit(d, pe, 0.0);
    expect_kkt(fe, fit, d, f_r);
    int off = 0, off_back = 0;
    for (int j = 0; j < 91; ++j) {
      off += fit.clearance_m(j) > 0.0;
      off_back += fit.clearance_m(j) > 0.0 && distance_from_gap_rad(fe, j) > kPi / 4;
    }
    std::printf(
        "split N = 91, n = 4, A = %.1f um: %d iterations, %d nodes off (%d beyond "
        "pi/4 of the gap), max clearance %.3e m, load %.1f..%.1f N/m\n",
        amp * 1e6, fit.iterations, off, off_back, fit.clearance_m.maxCoeff(),
        fit.contact_load_N_per_m.minCoeff(), fit.contact_load_N_per_m.maxCoeff());
    if (amp < lambda4 * f_r) {
      EXPECT_EQ(off_back, 0);
      // Rounding: the touching set's system has cond ≈ 1e4.
      for (int j = 0; j < 91; ++j) {
        if (distance_from_gap_rad(fe, j) < kPi / 2) continue;
        EXPECT_NEAR(fit.contact_load_N_per_m(j),
                    f_r - amp / lambda4 * std::cos(4.0 * fe.node_angle_rad(j)), 1e-9 * f_r)
            << j;
      }
      // The tips (nodes 45, 46) carry the concentrated end load.
      Eigen::Index at_max = 0;
      fit.contact_load_N_per_m.maxCoeff(&at_max);
      EXPECT_TRUE(at_max == 45 || at_max == 46) << at_max;
    }
    if (amp < a_tip / 2) {
      EXPECT_EQ(off, 0);
      EXPECT_EQ(fit.iterations, 1);
    }
    if (amp > 2 * a_tip && amp < lambda4 * f_r) {
      EXPECT_GT(off, 0);  // tip lift
      EXPECT_EQ(fit.clearance_m(45), 0.0);
    }
    if (amp > lambda4 * f_r) {
      EXPECT_GT(fit.clearance_m(0), 0.0);  // φ = 0 is a bulge of cos 4φ
      EXPECT_GT(off_back, 0);
    }
    for (int j = 0; j < 91; ++j) {  // mirror symmetry about the thrust axis
      EXPECT_NEAR(fit.clearance_m(j), fit.clearance_m((91 - j) % 91), 1e-9 * amp);
      EXPECT_NEAR(fit.contact_load_N_per_m(j), fit.contact_load_N_per_m((91 - j) % 91), 1e-9 * f_r);
    }
  }
}

TEST(RingFe, RingFloatsWithABoreOffsetAndFollowsUniformGrowthOnlyWhenSplit) {
  const RingSection s = optical_ring();
  const double pe = 0.2e6, f_r = pe * s.axial_width_m;
  const RingFe fe(s, 91, split(true));
  const Eigen::VectorXd d = cos_load(91, 3, 8e-6);
  const RingFe::DryFit base = fe.dry_fit(d, pe, 0.0);
  ASSERT_TRUE(base.converged);
  // A bore shifted by (5, −3) µm: same clearances and loads, the ring translates with it.
  const Eigen::Vector2d shift(5e-6, -3e-6);
  const RingFe::DryFit moved = fe.dry_fit(d + fe.translation_basis() * shift, pe, 0.0);
  expect_kkt(fe, moved, d + fe.translation_basis() * shift, f_r);
  for (int j = 0; j < 91; ++j) {
    EXPECT_NEAR(moved.clearance_m(j), base.clearance_m(j), 1e-12);
    EXPECT_NEAR(moved.contact_load_N_per_m(j), base.contact_load_N_per_m(j), 1e-9 * f_r);
  }
  EXPECT_NEAR((moved.translation_m - base.translation_m - shift).norm(), 0.0, 1e-12);

  // Uniform bore growth g = 20 µm. The split ring follows it by bending: conforming to the
  // radius R + g changes the curvature by −g/R², i.e. the moment by −EI·g/R² everywhere. A
  // uniform load change Δq (per centroid length) changes the moment at α from a tip by
  // −Δq·R²(1 − cos α) and a force pair at the tip by D·cos α, so D = −Δq·R² and
  // Δq = −EI·g/R⁴: the load falls uniformly by Δw = EI·g/(R³·R_f) (2 % of F_R here), up to
  // the extension the inextensional argument neglects, O(I/(AR²)) = 5e-4 of Δw. The tip
  // pair's negative force exceeds the local load, so the tips lift over a few degrees:
  // crudely, where the fitted ring's moment w·R_f·R(1 − cos α) < EI·g/R², α < 11°.
  const double g = 20e-6;
  const double r = s.mean_radius_m;
  const double ei = s.youngs_modulus_Pa * s.second_moment_m4();
  const double dw = ei * g / (r * r * r * s.face_radius_m());
  const double i_over_ar2 = s.second_moment_m4() / (s.area_m2() * r * r);
  const Eigen::VectorXd grow = Eigen::VectorXd::Constant(91, g);
  const RingFe::DryFit opened = fe.dry_fit(grow, pe, 0.0);
  expect_kkt(fe, opened, grow, f_r);
  int off = 0;
  for (int j = 0; j < 91; ++j) {
    if (opened.clearance_m(j) > 0.0) {
      ++off;
      EXPECT_LT(distance_from_gap_rad(fe, j), kPi / 12) << j;
    }
    if (distance_from_gap_rad(fe, j) > kPi / 3) {
      EXPECT_NEAR(opened.contact_load_N_per_m(j), f_r - dw, 2.0 * i_over_ar2 * dw) << j;
    }
  }
  EXPECT_GT(off, 0);
  std::printf(
      "split ring, bore +20 um: load %.3f N/m away from the tips (F_R - EI g/(R^3 R_f) "
      "= %.3f), %d tip nodes off, %.2f..%.2f N/m\n",
      opened.contact_load_N_per_m(0), f_r - dw, off, opened.contact_load_N_per_m.minCoeff(),
      opened.contact_load_N_per_m.maxCoeff());
  // The closed ring cannot breathe that far (its n = 0 mode is extensional) and floats free,
  // centred (T = 0), with the clearance g less its nodal breathing under F_R.
  const RingFe closed_fe(s, 91, closed(true));
  const RingFe::DryFit floating = closed_fe.dry_fit(grow, pe, 0.0);
  expect_kkt(closed_fe, floating, grow, f_r);
  const double breathing = closed_ring_nodal_breathing_m(s, 91, pe, true);
  for (int j = 0; j < 91; ++j) {
    EXPECT_EQ(floating.contact_load_N_per_m(j), 0.0);
    EXPECT_CLOSE(floating.clearance_m(j), g - breathing, tol(1e-6 * breathing, 0.0));
  }
  EXPECT_LT(floating.translation_m.norm(), 1e-15);
  std::printf("closed ring, bore +20 um: floats, %d iterations, clearance %.4e m\n",
              floating.iterations, floating.clearance_m(0));
}

TEST(RingFe, DryFitReportsInvalidInput) {
  const RingFe fe(optical_ring(), 91);
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(91);
  EXPECT_EQ(fe.dry_fit(Eigen::VectorXd::Zero(90), 2e5, 0.0).status, DryFitStatus::kInvalidInput);
  EXPECT_EQ(fe.dry_fit(d, -1.0, 0.0).status, DryFitStatus::kInvalidInput);
  EXPECT_EQ(fe.dry_fit(d, 0.0, 0.0).status, DryFitStatus::kInvalidInput);
  EXPECT_EQ(fe.dry_fit(d, std::nan(""), 0.0).status, DryFitStatus::kInvalidInput);
  Eigen::VectorXd bad = d;
  bad(3) = std::nan("");
  const RingFe::DryFit fit = fe.dry_fit(bad, 2e5, 0.0);
  EXPECT_EQ(fit.status, DryFitStatus::kInvalidInput);
  EXPECT_FALSE(fit.converged);
  EXPECT_TRUE(std::isnan(fit.clearance_m(0)));
}

// ---------------------------------------------------------------- formulas, validation

TEST(RingFe, ElasticPressureFormulasByHand) {
  // F_t = 20 N, b = 1.2 mm, D = 91 mm: p_e = 40 / (1.2e-3 · 0.091) = 366 300.366 Pa.
  EXPECT_CLOSE(RingFe::elastic_pressure_from_tension(20.0, 1.2e-3, 0.091), 366300.366,
               tol(0.0, 1e-8));
  // m = 10 mm, E = 210 GPa, a = 3.5 mm, D = 91 mm: D/a − 1 = 25, 25³ = 15 625,
  // 9π/4 = 7.068583, 7.068583 · 0.091 · 15 625 = 10 050.64, p_e = 2.1e9 / 10 050.64
  // = 208 941.9 Pa. The handbook's rounded 7.07 gives 2.1e9 / 10 052.66 = 208 900.0 Pa,
  // lower by 7.07/(9π/4) − 1 = 2.004e-4.
  const RingSection s = optical_ring();
  const double p_exact = RingFe::elastic_pressure_from_free_gap(0.010, s, 0.091);
  EXPECT_CLOSE(p_exact, 208941.9, tol(0.0, 1e-6));
  const double p_rounded = 210e9 * 0.010 / (7.07 * 0.091 * 15625.0);
  EXPECT_CLOSE(p_rounded, 208900.0, tol(0.0, 1e-6));
  EXPECT_CLOSE(p_exact / p_rounded - 1.0, 7.07 / (9.0 * kPi / 4.0) - 1.0, tol(1e-9, 0.0));
  EXPECT_THROW((void)RingFe::elastic_pressure_from_tension(-1.0, 1.2e-3, 0.091),
               std::invalid_argument);
  EXPECT_THROW((void)RingFe::elastic_pressure_from_free_gap(0.01, s, 3e-3), std::invalid_argument);
}

TEST(RingFe, ConstructorRejectsBadInput) {
  const RingSection s = optical_ring();
  EXPECT_THROW(RingFe(s, 90), std::invalid_argument);  // split needs odd N
  EXPECT_NO_THROW(RingFe(s, 90, closed(true)));
  EXPECT_THROW(RingFe(s, 7, closed(true)), std::invalid_argument);
  EXPECT_THROW(RingFe(s, 723, closed(true)), std::invalid_argument);
  RingSection b = s;
  b.mean_radius_m = 1e-3;  // ≤ a/2
  EXPECT_THROW(RingFe(b, 91), std::invalid_argument);
  b = s;
  b.poisson_ratio = 0.6;
  EXPECT_THROW(RingFe(b, 91), std::invalid_argument);
  b = s;
  b.youngs_modulus_Pa = std::nan("");
  EXPECT_THROW(RingFe(b, 91), std::invalid_argument);
  try {
    RingFe(s, 90);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nodes = 90"), std::string::npos) << e.what();
  }
}

}  // namespace
