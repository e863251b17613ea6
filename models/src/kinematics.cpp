#include "ringguard/models/kinematics.hpp"

#include <cmath>
#include <numbers>

namespace ringguard::models {

bool is_valid(const CrankGeometry& g) noexcept {
  return std::isfinite(g.crank_radius_m) && std::isfinite(g.conrod_length_m) &&
         std::isfinite(g.pin_offset_m) && g.crank_radius_m > 0.0 &&
         g.conrod_length_m > g.crank_radius_m + std::abs(g.pin_offset_m);
}

double tdc_offset_angle_rad(const CrankGeometry& g) noexcept {
  // Highest piston: crank pin and piston pin collinear with the crank axis.
  return std::asin(g.pin_offset_m / (g.conrod_length_m + g.crank_radius_m));
}

double stroke_m(const CrankGeometry& g) noexcept {
  const double l = g.conrod_length_m;
  const double r = g.crank_radius_m;
  const double e = g.pin_offset_m;
  return std::sqrt((l + r) * (l + r) - e * e) - std::sqrt((l - r) * (l - r) - e * e);
}

PistonMotion piston_motion(const CrankGeometry& g, double crank_deg,
                           double speed_rad_per_s) noexcept {
  const double r = g.crank_radius_m;
  const double l = g.conrod_length_m;
  const double e = g.pin_offset_m;
  const double phi =
      std::fmod(crank_deg, 360.0) * (std::numbers::pi / 180.0) + tdc_offset_angle_rad(g);
  const double s_phi = std::sin(phi);
  const double c_phi = std::cos(phi);
  const double lateral = e - r * s_phi;                      // horizontal pin-to-crankpin distance
  const double root = std::sqrt(l * l - lateral * lateral);  // vertical projection of rod
  const double y = r * c_phi + root;
  const double y_tdc = std::sqrt((l + r) * (l + r) - e * e);

  // dy/dφ and d²y/dφ² of y = r cos φ + sqrt(l² − (e − r sin φ)²).
  const double d_lat = -r * c_phi;
  const double dd_lat = r * s_phi;
  const double d_root = -lateral * d_lat / root;
  const double dd_root = -(d_lat * d_lat + lateral * dd_lat) / root - d_root * d_root / root;
  const double dy = -r * s_phi + d_root;
  const double ddy = -r * c_phi + dd_root;

  PistonMotion m;
  m.position_m = y_tdc - y;
  m.velocity_m_per_s = -dy * speed_rad_per_s;
  m.acceleration_m_per_s2 = -ddy * speed_rad_per_s * speed_rad_per_s;
  // Rod angle β from the cylinder axis: sin β = (r sin φ − e) / l.
  m.conrod_angle_rad = std::asin(-lateral / l);
  m.conrod_rate_rad_per_s = (-d_lat / l) / std::cos(m.conrod_angle_rad) * speed_rad_per_s;
  return m;
}

}  // namespace ringguard::models
