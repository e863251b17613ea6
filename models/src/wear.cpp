#include "ringguard/models/wear.hpp"

#include <cmath>
#include <limits>

namespace ringguard::models {

namespace {

// Eq. (1) for any "load" — per length (N/m → m²/s) or per area (Pa → m/s).
double archard(const WearMaterial& m, double load, double speed_m_per_s) noexcept {
  if (!is_valid(m) || !std::isfinite(load) || !std::isfinite(speed_m_per_s) || load < 0.0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return m.wear_coefficient * load * std::abs(speed_m_per_s) / m.hardness_Pa;
}

}  // namespace

bool is_valid(const WearMaterial& m) noexcept {
  return std::isfinite(m.wear_coefficient) && std::isfinite(m.hardness_Pa) &&
         m.wear_coefficient >= 0.0 && m.hardness_Pa > 0.0;
}

double archard_volume_rate_m2_per_s(const WearMaterial& m, double asperity_load_N_per_m,
                                    double sliding_speed_m_per_s) noexcept {
  return archard(m, asperity_load_N_per_m, sliding_speed_m_per_s);
}

double archard_depth_rate_m_per_s(const WearMaterial& m, double asperity_pressure_Pa,
                                  double sliding_speed_m_per_s) noexcept {
  return archard(m, asperity_pressure_Pa, sliding_speed_m_per_s);
}

}  // namespace ringguard::models
