#include "ringguard/models/evaporation.hpp"

#include <cmath>
#include <limits>

namespace ringguard::models {

double mass_transfer_coefficient_m_per_s(const GasSide& g) noexcept {
  const bool ok = std::isfinite(g.htc_W_per_m2K) && std::isfinite(g.density_kg_per_m3) &&
                  std::isfinite(g.cp_J_per_kgK) && std::isfinite(g.lewis_number) &&
                  g.htc_W_per_m2K > 0.0 && g.density_kg_per_m3 > 0.0 && g.cp_J_per_kgK > 0.0 &&
                  g.lewis_number > 0.0;
  if (!ok) return std::numeric_limits<double>::quiet_NaN();
  return g.htc_W_per_m2K /
         (g.density_kg_per_m3 * g.cp_J_per_kgK * std::cbrt(g.lewis_number * g.lewis_number));
}

EvaporationRate evaporation_rate(const Antoine& a, double h_d_m_per_s, double film_temp_K,
                                 double oil_density_kg_per_m3) noexcept {
  const VapourPressure pv = vapour_pressure(a, film_temp_K);
  if (!(h_d_m_per_s >= 0.0) || !(oil_density_kg_per_m3 > 0.0) || !std::isfinite(pv.pressure_Pa)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, false};
  }
  // Vapour concentration at the film surface: ρ_v = p_v M / (R T) (ideal gas).
  const double flux = h_d_m_per_s * pv.pressure_Pa * a.molar_mass_kg_per_mol /
                      (kGasConstant_J_per_molK * film_temp_K);
  return {flux, flux / oil_density_kg_per_m3, pv.in_range};
}

}  // namespace ringguard::models
