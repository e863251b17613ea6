// Lubricant properties: temperature-dependent viscosity and the vapour pressure of the
// single evaporating species (PHYSICS.md, "Lubricant").
//
// Viscosity. Two law forms, both for the kinematic viscosity ν, converted to the dynamic
// viscosity μ = ρ·ν with a constant density ρ (PHYSICS.md pins ρ = 850 kg/m³; the derivative
// therefore ignores dρ/dT, consistent with that pin):
//   Vogel:               ν[cSt] = a·exp(b / (T[°C] + c))
//   Walther / ASTM D341: log10(log10(ν[cSt] + 0.7)) = A − B·log10(T[K])
// The D341 form with Z = ν + 0.7 is the standard's simple form, accurate for ν ≥ 2 cSt (D341
// adds correction terms below that). The dissertation evaluates μ at the local bore
// temperature (§3.4, §4); the Reynolds solve uses μ and, for Newton steps in temperature,
// dμ/dT.
//
// Vapour pressure. Antoine, ln(p/Pa) = A − B/(T/K + C), Landolt–Börnstein constants for
// C₃₀H₆₂ (PHYSICS.md): the dissertation's 11-methylnonacosane has no public data, its isomer
// squalane (the default) does; n-triacontane is the straight-chain alternative. Feeds the
// evaporation flux of eq. (23). Outside the fitted range the pressure is extrapolated with
// the Clausius–Clapeyron slope of the Antoine fit at the nearest range end and flagged.
//
// All inputs and outputs SI (K, Pa, m²/s, Pa·s) unless a name says otherwise; the law
// constants keep the units their published forms use (cSt, °C), as their names say.
// Pure functions, noexcept, no allocation.
#pragma once

#include <cstdint>

namespace ringguard::models {

/// Which viscosity–temperature law a Lubricant uses.
enum class ViscosityLaw : std::uint8_t {
  kVogel,    ///< ν[cSt] = a·exp(b/(T[°C] + c)); fields vogel_*
  kWalther,  ///< log10(log10(ν[cSt] + 0.7)) = A − B·log10(T[K]) (ASTM D341); fields walther_*
};

/// A Newtonian lubricant. Defaults: SAE 5W-30, the optical engine's oil (PHYSICS.md).
struct Lubricant {
  ViscosityLaw law{ViscosityLaw::kVogel};  ///< law used by viscosity()

  // Vogel constants, public xW-30-like set (PHYSICS.md): ν40 = 67.145 cSt, ν100 = 9.604 cSt.
  double vogel_a_cSt{0.076642};   ///< Vogel pre-factor a (cSt); > 0
  double vogel_b_degC{1009.863};  ///< Vogel b (°C); > 0 (ν falls with T)
  double vogel_c_degC{109.047};   ///< Vogel c (°C); valid_min_K − 273.15 + c must be > 0

  // Walther constants fitted (fit_walther) through the Vogel law above at 40 °C and 100 °C:
  // ν40 = 67.145154 cSt, ν100 = 9.6040413 cSt. Agrees with the Vogel law to within 0.8 % at
  // 70 °C, 1.1 % at 20 °C and 120 °C, 3.1 % at 150 °C, 6.7 % at 200 °C and 11 % at −20 °C —
  // that spread is a fair measure of how little the two-point data pins at the range ends.
  double walther_A{8.6943832126};  ///< Walther A (dimensionless, ν in cSt, T in K)
  double walther_B{3.3783686916};  ///< Walther B (dimensionless, per decade of T[K]); > 0

  double density_kg_per_m3{850.0};  ///< density ρ (kg/m³), temperature-independent; > 0

  // Documented validity range of the viscosity law, −20 °C … 200 °C. Low end: a cold test
  // cell start, 10 K above the 5W grade's cold-cranking point (SAE J300: −30 °C), where the
  // oil is still Newtonian enough for a ν(T) law to mean something. High end: ν(200 °C) =
  // 2.01 cSt, the lower limit of the simple D341 form, and already 50 K past 150 °C, the
  // hottest point SAE J300 grades an oil at (HTHS) — beyond it both laws are guesses.
  double valid_min_K{253.15};  ///< lowest temperature the law is trusted at (K)
  double valid_max_K{473.15};  ///< highest temperature the law is trusted at (K)
};

/// Dynamic viscosity and its temperature derivative.
struct Viscosity {
  double dynamic_Pa_s;     ///< μ = ρ·ν (Pa·s)
  double d_dT_Pa_s_per_K;  ///< dμ/dT at constant ρ (Pa·s/K), analytic; < 0
  bool in_range;           ///< temperature inside [valid_min_K, valid_max_K]
};

/// True when every field is finite, ρ > 0, 0 < valid_min_K < valid_max_K, and the selected
/// law's constants are physical: Vogel a > 0, b > 0 and T[°C] + c > 0 over the whole valid
/// range; Walther B > 0.
[[nodiscard]] bool is_valid(const Lubricant& oil) noexcept;

/// μ and dμ/dT at `temp_K`. Requires is_valid(oil). Outside the valid range the law is
/// evaluated anyway (its smooth extrapolation) and in_range is false. Where the law is not
/// defined — Vogel at T[°C] ≤ −c, Walther at T ≤ 0 K — or temp_K is not finite, both numbers
/// are NaN and in_range is false. Performs no heap allocation.
[[nodiscard]] Viscosity viscosity(const Lubricant& oil, double temp_K) noexcept;

/// Kinematic viscosity ν (m²/s) at `temp_K`; same domain rules as viscosity() (NaN where the
/// law is undefined; no flag — call viscosity() for in_range).
[[nodiscard]] double kinematic_viscosity_m2_per_s(const Lubricant& oil, double temp_K) noexcept;

/// Fit the Walther/ASTM D341 constants (A, B) through two points (T₁, ν₁), (T₂, ν₂) — used to
/// build the Walther default from the Vogel one. Returns false, leaving A and B unchanged,
/// when an input is not finite, a temperature is ≤ 0 K, T₁ = T₂, a viscosity is ≤ 0.3 cSt
/// (log10(ν + 0.7) ≤ 0, the double log undefined), or the points give B ≤ 0 (viscosity not
/// falling with temperature).
[[nodiscard]] bool fit_walther(double t1_K, double nu1_m2_per_s, double t2_K, double nu2_m2_per_s,
                               double& A, double& B) noexcept;

/// The evaporating species' Antoine data (PHYSICS.md).
enum class OilSpecies : std::uint8_t {
  kSqualane,     ///< C₃₀H₆₂, branched; the default (isomer of 11-methylnonacosane)
  kTriacontane,  ///< n-C₃₀H₆₂, straight chain
};

/// Antoine constants for ln(p/Pa) = a − b_K/(T/K + c_K).
struct Antoine {
  double a;                      ///< A (dimensionless, natural log of Pa)
  double b_K;                    ///< B (K); > 0
  double c_K;                    ///< C (K); valid_min_K + c_K > 0
  double valid_min_K;            ///< lowest temperature of the fitted data (K)
  double valid_max_K;            ///< highest temperature of the fitted data (K)
  double molar_mass_kg_per_mol;  ///< molar mass M of the species (kg/mol)
};

/// Landolt–Börnstein constants (PHYSICS.md): squalane A = 23.415931871, B = 6843.8124909 K,
/// C = −112.446 K, 363–513 K; n-triacontane A = 21.847387879, B = 5681.6287170 K,
/// C = −171.85 K, 462–722 K; M = 0.42282 kg/mol for both (C₃₀H₆₂).
[[nodiscard]] Antoine antoine_constants(OilSpecies s) noexcept;

/// True when all fields are finite, b_K > 0, 0 < valid_min_K < valid_max_K,
/// valid_min_K + c_K > 0 and M > 0.
[[nodiscard]] bool is_valid(const Antoine& a) noexcept;

/// Saturation vapour pressure and its temperature derivative.
struct VapourPressure {
  double pressure_Pa;    ///< p_v (Pa)
  double d_dT_Pa_per_K;  ///< dp_v/dT (Pa/K), analytic; > 0
  bool in_range;         ///< T inside [valid_min_K, valid_max_K]: the Antoine fit itself
  bool extrapolated;     ///< T outside the range: Clausius–Clapeyron extrapolation
};

/// p_v at `temp_K`. Requires is_valid(a). Inside [valid_min_K, valid_max_K] (ends included):
/// Antoine, in_range = true. Outside: Clausius–Clapeyron from the nearest range end T_e,
///   ln p = ln p_A(T_e) + S·(1/T − 1/T_e),  S = d ln p_A/d(1/T) at T_e = −B·T_e²/(T_e + C)²,
/// i.e. ln p linear in 1/T (constant enthalpy of vaporisation −R·S), continuous in value and
/// slope at T_e; in_range = false, extrapolated = true. Not finite or ≤ 0 K: both numbers
/// NaN, both flags false. Performs no heap allocation.
[[nodiscard]] VapourPressure vapour_pressure(const Antoine& a, double temp_K) noexcept;

}  // namespace ringguard::models
