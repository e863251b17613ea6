// Slider-crank kinematics with piston-pin offset.
//
// Geometry (all SI): crank radius r = stroke_nominal / 2, conrod length l, pin offset e —
// the lateral distance of the piston-pin path from the crankshaft axis, positive towards
// the side the crank pin moves to just after TDC. Crank angle θ is the engine angle of a
// four-stroke cycle, 0–720°, 0 = TDC of the intake stroke (top of the piston travel, so
// with an offset the crank is not vertical at θ = 0), 360° = TDC of the firing stroke.
// Piston position s is measured downwards from TDC (s ≥ 0); its velocity and acceleration
// are the time derivatives at constant crank speed ω, positive downwards.
//
// Pure functions, noexcept, no allocation.
#pragma once

namespace ringguard::models {

struct CrankGeometry {
  double crank_radius_m{0.045};    ///< half the nominal stroke (m); > 0
  double conrod_length_m{0.1692};  ///< pin-to-pin length (m); > crank_radius_m + |pin_offset_m|
  double pin_offset_m{0.0};        ///< piston-pin offset (m), sign as in the file comment
};

/// True when the geometry can turn a full revolution (l > r + |e|, r > 0).
[[nodiscard]] bool is_valid(const CrankGeometry& g) noexcept;

struct PistonMotion {
  double position_m{0.0};             ///< distance below TDC (m), 0 at TDC
  double velocity_m_per_s{0.0};       ///< ds/dt (m/s), positive moving down
  double acceleration_m_per_s2{0.0};  ///< d²s/dt² (m/s²), positive down, at constant ω
  double conrod_angle_rad{0.0};       ///< angle of the conrod from the cylinder axis (rad)
  double conrod_rate_rad_per_s{0.0};  ///< its time derivative (rad/s)
};

/// Crank angle (rad from vertical) at which the piston is highest; 0 without offset.
[[nodiscard]] double tdc_offset_angle_rad(const CrankGeometry& g) noexcept;

/// Actual stroke (m): BDC − TDC position; slightly more than 2r with an offset.
[[nodiscard]] double stroke_m(const CrankGeometry& g) noexcept;

/// Piston motion at engine crank angle `crank_deg` (any real value; taken modulo 360°)
/// and crank speed `speed_rad_per_s` (may be 0 or negative). Requires is_valid(g).
[[nodiscard]] PistonMotion piston_motion(const CrankGeometry& g, double crank_deg,
                                         double speed_rad_per_s) noexcept;

/// rpm → rad/s.
[[nodiscard]] constexpr double rpm_to_rad_per_s(double rpm) noexcept {
  return rpm * 0.10471975511965977;  // 2π/60
}

}  // namespace ringguard::models
