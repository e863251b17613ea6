// The configured cylinder and ring back pressures (cylinder_pressure.hpp).
#include "ringguard/models/cylinder_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ringguard/models/kinematics.hpp"

namespace ringguard::models {

namespace {
double wrap_720(double crank_deg) noexcept {
  return std::fmod(std::fmod(crank_deg, 720.0) + 720.0, 720.0);
}
}  // namespace

double modelled_cylinder_pressure_Pa(const EngineConfig& c, double crank_deg) noexcept {
  const double th = wrap_720(crank_deg);
  const auto& op = c.operating;
  if (op.pressure_model == CylinderPressureModel::kTable) return op.cylinder_pressure_Pa.at(th);
  if (th < 180.0) return op.intake_pressure_Pa;
  if (th >= 540.0) return op.ambient_pressure_Pa;
  const auto& geo = c.geometry;
  const CrankGeometry g{0.5 * geo.stroke_m, geo.conrod_m, geo.pin_offset_m};
  const double area = 0.25 * std::numbers::pi * geo.bore_m * geo.bore_m;
  const double v_d = area * stroke_m(g);
  const double v_c = v_d / (geo.compression_ratio - 1.0);
  const double v = v_c + area * piston_motion(g, th, 0.0).position_m;
  return op.intake_pressure_Pa * std::pow((v_c + v_d) / v, op.polytropic_index);
}

double ring_back_pressure_Pa(const OperatingPoint& op, double cylinder_pressure_Pa,
                             double crank_deg) noexcept {
  if (!op.back_pressure_Pa.empty()) {
    return std::max(op.back_pressure_Pa.at(wrap_720(crank_deg)), op.ambient_pressure_Pa);
  }
  const double gauge = std::max(cylinder_pressure_Pa - op.ambient_pressure_Pa, 0.0);
  return op.ambient_pressure_Pa + op.back_pressure_factor * gauge;
}

}  // namespace ringguard::models
