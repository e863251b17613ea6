#include "ringguard/models/lubricant.hpp"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>

namespace ringguard::models {

namespace {

constexpr double kZeroCelsius_K = 273.15;
constexpr double kCSt_m2_per_s = 1e-6;      // 1 cSt = 1 mm²/s
constexpr double kWaltherOffset_cSt = 0.7;  // ASTM D341: Z = ν + 0.7 (ν ≥ 2 cSt)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Kinematic {
  double nu_m2_per_s;
  double d_dT_m2_per_s_per_K;
};

// ν = a·exp(b/(t + c)), t in °C;  dν/dT = −ν·b/(t + c)² (dt = dT).
Kinematic vogel(const Lubricant& oil, double temp_K) noexcept {
  const double shifted_degC = temp_K - kZeroCelsius_K + oil.vogel_c_degC;
  if (!(shifted_degC > 0.0)) return {kNaN, kNaN};  // pole at t = −c; beyond it, no law
  const double nu_cSt = oil.vogel_a_cSt * std::exp(oil.vogel_b_degC / shifted_degC);
  const double dnu_cSt = -nu_cSt * oil.vogel_b_degC / (shifted_degC * shifted_degC);
  return {nu_cSt * kCSt_m2_per_s, dnu_cSt * kCSt_m2_per_s};
}

// W = log10(log10(Z)) = A − B·log10(T), Z = ν + 0.7. With L = log10 Z:
// dW/dT = −B/(T·ln10) and dW/dν = 1/(L·Z·ln²10), so dν/dT = −B·L·Z·ln10/T.
Kinematic walther(const Lubricant& oil, double temp_K) noexcept {
  if (!(temp_K > 0.0)) return {kNaN, kNaN};
  const double w = oil.walther_A - oil.walther_B * std::log10(temp_K);
  const double l = std::pow(10.0, w);
  const double z = std::pow(10.0, l);
  const double nu_cSt = z - kWaltherOffset_cSt;
  const double dnu_cSt = -oil.walther_B * l * z * std::numbers::ln10 / temp_K;
  return {nu_cSt * kCSt_m2_per_s, dnu_cSt * kCSt_m2_per_s};
}

Kinematic kinematic(const Lubricant& oil, double temp_K) noexcept {
  if (!std::isfinite(temp_K)) return {kNaN, kNaN};
  return oil.law == ViscosityLaw::kWalther ? walther(oil, temp_K) : vogel(oil, temp_K);
}

// W(ν) of ASTM D341, ν in cSt; NaN where undefined (ν + 0.7 ≤ 1).
double walther_w(double nu_cSt) noexcept {
  const double l = std::log10(nu_cSt + kWaltherOffset_cSt);
  return l > 0.0 ? std::log10(l) : kNaN;
}

bool all_finite(std::initializer_list<double> xs) noexcept {
  for (const double x : xs) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

bool is_valid(const Lubricant& oil) noexcept {
  if (!all_finite({oil.vogel_a_cSt, oil.vogel_b_degC, oil.vogel_c_degC, oil.walther_A,
                   oil.walther_B, oil.density_kg_per_m3, oil.valid_min_K, oil.valid_max_K})) {
    return false;
  }
  if (!(oil.density_kg_per_m3 > 0.0 && oil.valid_min_K > 0.0 &&
        oil.valid_min_K < oil.valid_max_K)) {
    return false;
  }
  switch (oil.law) {
    case ViscosityLaw::kVogel:
      return oil.vogel_a_cSt > 0.0 && oil.vogel_b_degC > 0.0 &&
             oil.valid_min_K - kZeroCelsius_K + oil.vogel_c_degC > 0.0;
    case ViscosityLaw::kWalther:
      return oil.walther_B > 0.0;
  }
  return false;  // an enum value outside the declared ones
}

Viscosity viscosity(const Lubricant& oil, double temp_K) noexcept {
  const Kinematic k = kinematic(oil, temp_K);
  return Viscosity{
      oil.density_kg_per_m3 * k.nu_m2_per_s, oil.density_kg_per_m3 * k.d_dT_m2_per_s_per_K,
      !std::isnan(k.nu_m2_per_s) && temp_K >= oil.valid_min_K && temp_K <= oil.valid_max_K};
}

double kinematic_viscosity_m2_per_s(const Lubricant& oil, double temp_K) noexcept {
  return kinematic(oil, temp_K).nu_m2_per_s;
}

bool fit_walther(double t1_K, double nu1_m2_per_s, double t2_K, double nu2_m2_per_s, double& A,
                 double& B) noexcept {
  if (!all_finite({t1_K, nu1_m2_per_s, t2_K, nu2_m2_per_s})) return false;
  if (!(t1_K > 0.0 && t2_K > 0.0) || t1_K == t2_K) return false;
  const double w1 = walther_w(nu1_m2_per_s / kCSt_m2_per_s);
  const double w2 = walther_w(nu2_m2_per_s / kCSt_m2_per_s);
  if (!std::isfinite(w1) || !std::isfinite(w2)) return false;
  const double x1 = std::log10(t1_K);
  const double x2 = std::log10(t2_K);
  const double b = (w1 - w2) / (x2 - x1);  // W = A − B·x: a straight line on the D341 chart
  if (!(b > 0.0) || !std::isfinite(b)) return false;
  A = w1 + b * x1;
  B = b;
  return true;
}

Antoine antoine_constants(OilSpecies s) noexcept {
  // Landolt–Börnstein via PHYSICS.md; M of C₃₀H₆₂ = 30·12.011 + 62·1.008 g/mol.
  switch (s) {
    case OilSpecies::kTriacontane:
      return Antoine{21.847387879, 5681.6287170, -171.85, 462.0, 722.0, 0.42282};
    case OilSpecies::kSqualane:
      break;
  }
  return Antoine{23.415931871, 6843.8124909, -112.446, 363.0, 513.0, 0.42282};
}

bool is_valid(const Antoine& a) noexcept {
  return all_finite({a.a, a.b_K, a.c_K, a.valid_min_K, a.valid_max_K, a.molar_mass_kg_per_mol}) &&
         a.b_K > 0.0 && a.valid_min_K > 0.0 && a.valid_min_K < a.valid_max_K &&
         a.valid_min_K + a.c_K > 0.0 && a.molar_mass_kg_per_mol > 0.0;
}

VapourPressure vapour_pressure(const Antoine& a, double temp_K) noexcept {
  if (!std::isfinite(temp_K) || !(temp_K > 0.0)) return {kNaN, kNaN, false, false};
  if (temp_K >= a.valid_min_K && temp_K <= a.valid_max_K) {
    // d ln p/dT = B/(T + C)².
    const double shifted_K = temp_K + a.c_K;
    const double p = std::exp(a.a - a.b_K / shifted_K);
    return {p, p * a.b_K / (shifted_K * shifted_K), true, false};
  }
  // Clausius–Clapeyron: ln p linear in 1/T through the range end with Antoine's slope there.
  const double end_K = temp_K < a.valid_min_K ? a.valid_min_K : a.valid_max_K;
  const double end_shifted_K = end_K + a.c_K;
  const double ln_p_end = a.a - a.b_K / end_shifted_K;
  const double ratio = end_K / end_shifted_K;
  const double slope_K = -a.b_K * ratio * ratio;  // S = d ln p/d(1/T) at the end
  const double p = std::exp(ln_p_end + slope_K * (1.0 / temp_K - 1.0 / end_K));
  return {p, -p * slope_K / (temp_K * temp_K), false, true};
}

}  // namespace ringguard::models
