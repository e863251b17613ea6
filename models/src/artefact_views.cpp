// Table lookup with the schema's extrapolation policies: see artefact_views.hpp.
#include "ringguard/models/artefact_views.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace ringguard::models {

TableLookup interpolate(std::span<const double> x, std::span<const double> y, double xq,
                        Extrapolation policy) noexcept {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n || std::isnan(xq)) return {kNaN, false};
  const auto lerp = [](double x0, double x1, double y0, double y1, double q) {
    return y0 + (y1 - y0) * ((q - x0) / (x1 - x0));
  };
  if (policy == Extrapolation::kPeriodic) {
    if (!std::isfinite(xq)) return {kNaN, false};
    constexpr double kPeriod = 2.0 * std::numbers::pi;
    double q = std::fmod(xq - x[0], kPeriod);
    if (q < 0.0) q += kPeriod;
    q += x[0];
    if (q >= x[n - 1]) return {lerp(x[n - 1], x[0] + kPeriod, y[n - 1], y[0], q), true};
    const auto it = std::upper_bound(x.begin(), x.end(), q);
    const auto i = static_cast<std::size_t>(it - x.begin());
    return {lerp(x[i - 1], x[i], y[i - 1], y[i], q), true};
  }
  if (xq < x[0] || xq > x[n - 1]) {
    const bool low = xq < x[0];
    switch (policy) {
      case Extrapolation::kClamp:
        return {low ? y[0] : y[n - 1], false};
      case Extrapolation::kLinear:
        if (std::isinf(xq)) return {kNaN, false};
        return {low ? lerp(x[0], x[1], y[0], y[1], xq)
                    : lerp(x[n - 2], x[n - 1], y[n - 2], y[n - 1], xq),
                false};
      case Extrapolation::kRefuse:
      case Extrapolation::kPeriodic:
        return {kNaN, false};
    }
  }
  if (xq == x[n - 1]) return {y[n - 1], true};
  const auto it = std::upper_bound(x.begin(), x.end(), xq);
  const auto i = static_cast<std::size_t>(it - x.begin());
  return {lerp(x[i - 1], x[i], y[i - 1], y[i], xq), true};
}

int SapphireDriveView::zone_of(double phi_rad, double deck_z_m) const noexcept {
  if (zones_around < 1 || zones_axial < 1 || !(z_max_m > z_min_m) || !std::isfinite(phi_rad) ||
      !std::isfinite(deck_z_m)) {
    return -1;
  }
  // The arithmetic of offline::bore_zone_map (thermal_rom.cpp: angle_column, axial_row), so a
  // point lands in the zone the model was built with: a point within 1e-9 rad below a column
  // edge counts in the next column.
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  constexpr double kSlack_rad = 1e-9;
  double rel = std::fmod(phi_rad - theta_start_rad + kSlack_rad, kTwoPi);
  if (rel < 0.0) rel += kTwoPi;
  rel -= kSlack_rad;
  const int c =
      std::clamp(static_cast<int>(std::floor((rel + kSlack_rad) / (kTwoPi / zones_around))), 0,
                 zones_around - 1);
  const double z = deck_z_m - mesh_z_offset_m;
  const double slack = 1e-12 * std::max(1.0, std::abs(z_max_m - z_min_m));
  if (z < z_min_m - slack || z > z_max_m + slack) return -1;
  const int j = std::clamp(
      static_cast<int>(std::floor((z - z_min_m) / ((z_max_m - z_min_m) / zones_axial) + 1e-9)), 0,
      zones_axial - 1);
  return j * zones_around + c;
}

}  // namespace ringguard::models
