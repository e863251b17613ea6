// Slider-crank kinematics against independent formulations: the textbook closed form for a
// centred pin, and, with an offset, a numerical solution of the loop-closure geometry
// (bisection for the pin height, finite differences for the rates, golden-section search for
// TDC and BDC) that shares no code or algebra with models/src/kinematics.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/kinematics.hpp"
#include "tolerance.hpp"

namespace {

using ringguard::models::CrankGeometry;
using ringguard::models::piston_motion;
using ringguard::test::Tolerance;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Pin height above the crank axis at geometric crank angle phi, by bisection on
// |pin − crankpin| = l along the vertical line x = e.
double pin_height_bisect(const CrankGeometry& g, double phi) {
  const double cx = g.crank_radius_m * std::sin(phi);
  const double cy = g.crank_radius_m * std::cos(phi);
  double lo = cy;  // pin directly level with the crank pin: distance < l
  double hi = cy + g.conrod_length_m + 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double d = std::hypot(g.pin_offset_m - cx, mid - cy);
    (d < g.conrod_length_m ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Golden-section search for the extremum of pin height on [a, b].
double golden_extremum(const CrankGeometry& g, double a, double b, bool maximise) {
  const double invphi = (std::sqrt(5.0) - 1.0) / 2.0;
  auto f = [&](double x) { return (maximise ? -1.0 : 1.0) * pin_height_bisect(g, x); };
  double c = b - invphi * (b - a);
  double d = a + invphi * (b - a);
  for (int i = 0; i < 200; ++i) {
    if (f(c) < f(d)) {
      b = d;
    } else {
      a = c;
    }
    c = b - invphi * (b - a);
    d = a + invphi * (b - a);
  }
  return 0.5 * (a + b);
}

const CrankGeometry kOptical{0.045, 0.1692, 0.0};
const CrankGeometry kOffset{0.045, 0.1692, 0.0012};

TEST(Kinematics, CentredPinMatchesTextbookClosedForm) {
  const double r = kOptical.crank_radius_m;
  const double l = kOptical.conrod_length_m;
  const double omega = ringguard::models::rpm_to_rad_per_s(1500.0);
  for (double deg = 0.0; deg <= 720.0; deg += 7.5) {
    const double t = deg * kDeg;
    const double root = std::sqrt(l * l - r * r * std::sin(t) * std::sin(t));
    const double s = r * (1.0 - std::cos(t)) + l - root;
    const double v = r * omega * std::sin(t) * (1.0 + r * std::cos(t) / root);
    const auto m = piston_motion(kOptical, deg, omega);
    EXPECT_CLOSE(m.position_m, s, Tolerance(1e-12, 1e-12)) << deg;
    EXPECT_CLOSE(m.velocity_m_per_s, v, Tolerance(1e-9, 1e-12)) << deg;
    EXPECT_CLOSE(m.conrod_angle_rad, std::asin(r * std::sin(t) / l), Tolerance(1e-12, 0)) << deg;
  }
  // Acceleration at TDC, downwards (the piston is decelerating upward motion): rω²(1 + r/l).
  const auto tdc = piston_motion(kOptical, 0.0, omega);
  EXPECT_CLOSE(tdc.acceleration_m_per_s2, r * omega * omega * (1.0 + r / l),
               Tolerance(1e-6, 1e-12));
  EXPECT_DOUBLE_EQ(ringguard::models::stroke_m(kOptical), 0.090);
}

TEST(Kinematics, OffsetPinMatchesNumericalLoopClosure) {
  const CrankGeometry& g = kOffset;
  const double phi_tdc = golden_extremum(g, -0.5, 0.5, true);
  const double phi_bdc = golden_extremum(g, kPi - 0.5, kPi + 0.5, false);
  EXPECT_CLOSE(ringguard::models::tdc_offset_angle_rad(g), phi_tdc, Tolerance(1e-7, 0));
  const double y_tdc = pin_height_bisect(g, phi_tdc);
  EXPECT_CLOSE(ringguard::models::stroke_m(g), y_tdc - pin_height_bisect(g, phi_bdc),
               Tolerance(1e-12, 0));
  EXPECT_GT(ringguard::models::stroke_m(g), 2.0 * g.crank_radius_m);

  const double omega = ringguard::models::rpm_to_rad_per_s(1200.0);
  const double dphi = 1e-4;
  for (double deg = 0.0; deg < 720.0; deg += 11.0) {
    const double phi = std::fmod(deg, 360.0) * kDeg + phi_tdc;
    const double y0 = pin_height_bisect(g, phi);
    const double yp = pin_height_bisect(g, phi + dphi);
    const double ym = pin_height_bisect(g, phi - dphi);
    const auto m = piston_motion(g, deg, omega);
    EXPECT_CLOSE(m.position_m, y_tdc - y0, Tolerance(2e-9, 0)) << deg;
    EXPECT_CLOSE(m.velocity_m_per_s, -(yp - ym) / (2 * dphi) * omega, Tolerance(1e-6, 1e-6)) << deg;
    EXPECT_CLOSE(m.acceleration_m_per_s2, -(yp - 2 * y0 + ym) / (dphi * dphi) * omega * omega,
                 Tolerance(1e-2, 1e-4))
        << deg;
    // Rod angle from the vector pin − crank pin. Tolerances: the golden-section TDC is good
    // to ~1e-8 rad (flat maximum), which shows as ~1e-9 m in position.
    const double cx = g.crank_radius_m * std::sin(phi);
    const double cy = g.crank_radius_m * std::cos(phi);
    EXPECT_CLOSE(m.conrod_angle_rad, std::atan2(cx - g.pin_offset_m, y0 - cy), Tolerance(2e-8, 0))
        << deg;
  }
}

TEST(Kinematics, ConrodRateIsTheTimeDerivativeOfTheConrodAngle) {
  const double omega = 150.0;
  const double h_deg = 1e-4;
  const double dt = h_deg * kDeg / omega;
  for (double deg = 3.0; deg < 360.0; deg += 17.0) {
    const double fd = (piston_motion(kOffset, deg + h_deg, omega).conrod_angle_rad -
                       piston_motion(kOffset, deg - h_deg, omega).conrod_angle_rad) /
                      (2 * dt);
    EXPECT_CLOSE(piston_motion(kOffset, deg, omega).conrod_rate_rad_per_s, fd,
                 Tolerance(1e-5, 1e-6))
        << deg;
  }
}

TEST(Kinematics, FourStrokeSymmetryAndValidity) {
  for (double deg = 0.0; deg < 360.0; deg += 13.0) {
    const auto a = piston_motion(kOffset, deg, 100.0);
    const auto b = piston_motion(kOffset, deg + 360.0, 100.0);
    EXPECT_DOUBLE_EQ(a.position_m, b.position_m);
  }
  EXPECT_TRUE(ringguard::models::is_valid(kOffset));
  EXPECT_FALSE(ringguard::models::is_valid(CrankGeometry{0.05, 0.05, 0.0}));
  EXPECT_FALSE(ringguard::models::is_valid(CrankGeometry{0.05, 0.2, 0.16}));
  EXPECT_FALSE(ringguard::models::is_valid(CrankGeometry{-0.05, 0.2, 0.0}));
  EXPECT_FALSE(ringguard::models::is_valid(CrankGeometry{std::nan(""), 0.2, 0.0}));
}

// The configured cylinder pressure (models/cylinder_pressure.hpp) against the ideal motored
// cycle's closed forms: the intake pressure on the intake stroke, p_i ε^n at the compression
// TDC (V = V_c, no pin offset), ambient on the exhaust stroke; a pressure table is read as
// itself; the back pressure is ambient + factor × gauge, or its table (not below ambient).
TEST(CylinderPressure, MotoredCycleClosedFormsAndTables) {
  ringguard::models::EngineConfig c;
  c.geometry.pin_offset_m = 0.0;
  const auto& op = c.operating;
  const double eps = c.geometry.compression_ratio;
  EXPECT_EQ(ringguard::models::modelled_cylinder_pressure_Pa(c, 90.0), op.intake_pressure_Pa);
  EXPECT_EQ(ringguard::models::modelled_cylinder_pressure_Pa(c, 600.0), op.ambient_pressure_Pa);
  EXPECT_NEAR(ringguard::models::modelled_cylinder_pressure_Pa(c, 360.0),
              op.intake_pressure_Pa * std::pow(eps, op.polytropic_index),
              1e-9 * op.intake_pressure_Pa * std::pow(eps, op.polytropic_index));
  // Wrapped: −360° is 360°, 1080° is 360°.
  EXPECT_EQ(ringguard::models::modelled_cylinder_pressure_Pa(c, -360.0),
            ringguard::models::modelled_cylinder_pressure_Pa(c, 360.0));
  EXPECT_EQ(ringguard::models::modelled_cylinder_pressure_Pa(c, 1080.0),
            ringguard::models::modelled_cylinder_pressure_Pa(c, 360.0));
  // Compression is symmetric about TDC in volume: p(360 − x) = p(360 + x) for x < 180.
  EXPECT_NEAR(ringguard::models::modelled_cylinder_pressure_Pa(c, 300.0),
              ringguard::models::modelled_cylinder_pressure_Pa(c, 420.0), 1e-6);
  ringguard::models::EngineConfig t = c;
  t.operating.pressure_model = ringguard::models::CylinderPressureModel::kTable;
  t.operating.cylinder_pressure_Pa = {{0.0, 720.0}, {1e5, 8.2e5}};
  EXPECT_NEAR(ringguard::models::modelled_cylinder_pressure_Pa(t, 360.0), 4.6e5, 1e-6);
  ringguard::models::OperatingPoint o = c.operating;
  o.back_pressure_factor = 0.5;
  EXPECT_NEAR(ringguard::models::ring_back_pressure_Pa(o, o.ambient_pressure_Pa + 2e5, 0.0),
              o.ambient_pressure_Pa + 1e5, 1e-9);
  EXPECT_EQ(ringguard::models::ring_back_pressure_Pa(o, 5e4, 0.0), o.ambient_pressure_Pa);
  o.back_pressure_Pa = {{0.0, 720.0}, {5e4, 3e5}};
  EXPECT_EQ(ringguard::models::ring_back_pressure_Pa(o, 1e6, 0.0), o.ambient_pressure_Pa);
  EXPECT_NEAR(ringguard::models::ring_back_pressure_Pa(o, 1e6, 360.0), 1.75e5, 1e-9);
}

}  // namespace
