// Oil evaporation from the exposed bore film (dissertation chapter 4, eq. (23); PHYSICS.md).
//
// Evaporative mass flux from a film at temperature T_film (the local bore temperature: a
// micron film follows its wall, §4.2), vapour far from the wall taken as zero:
//     m'' = h_D · p_v(T_film) · M / (R · T_film)                      (kg/(m²·s))
// with the mass-transfer coefficient from the gas-side heat transfer coefficient by the
// Chilton–Colburn analogy
//     h_D = h / (ρ_gas · c_p,gas · Le^(2/3))                           (m/s).
// Eq. (23), ΔQ = m'' Δt ΔA / ρ_oil, is a volume; per unit area it is a film-thickness loss
// Δh = m'' Δt / ρ_oil, limited by the film that is there.
//
// Pure functions, noexcept, no allocation.
#pragma once

#include "ringguard/models/lubricant.hpp"

namespace ringguard::models {

inline constexpr double kGasConstant_J_per_molK = 8.314462618;

struct GasSide {
  double htc_W_per_m2K;      ///< gas-side heat transfer coefficient h, > 0
  double density_kg_per_m3;  ///< ρ_gas, > 0
  double cp_J_per_kgK;       ///< c_p,gas, > 0
  double lewis_number;       ///< Le = α/D, > 0
};

/// Chilton–Colburn mass-transfer coefficient h_D (m/s); NaN for invalid input.
[[nodiscard]] double mass_transfer_coefficient_m_per_s(const GasSide& g) noexcept;

struct EvaporationRate {
  double mass_flux_kg_per_m2s;  ///< m'' ≥ 0
  double film_rate_m_per_s;     ///< m''/ρ_oil ≥ 0, the film thinning rate
  bool in_range;                ///< the vapour-pressure law is inside its fitted range
};

/// m'' at film temperature `film_temp_K` (> 0) for species `a`, oil density `rho_oil`.
[[nodiscard]] EvaporationRate evaporation_rate(const Antoine& a, double h_d_m_per_s,
                                               double film_temp_K,
                                               double oil_density_kg_per_m3) noexcept;

/// Film after evaporating for dt at `rate_m_per_s`: max(h − rate·dt, 0) (m). The oil that
/// actually left is h − the result.
[[nodiscard]] constexpr double evaporate(double film_m, double rate_m_per_s, double dt_s) noexcept {
  const double left = film_m - rate_m_per_s * dt_s;
  return left > 0.0 ? left : 0.0;
}

}  // namespace ringguard::models
