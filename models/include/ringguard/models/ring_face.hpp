// Ring face profile across the axial width b (PHYSICS.md, "Ring face and film").
//
// Face coordinate x runs from the top edge (x = 0, the edge facing the combustion chamber,
// dissertation Fig. 12) to the bottom edge (x = b). The film at x is
//     h(x) = h_min + g(x),   g ≥ 0,   min g = 0,
// so h_min is always the smallest clearance across the face. g is the face shape:
//   - barrel (parabolic): δ·(2(x − x_c)/b)² with crown height δ and crown position
//     x_c = b/2 + offset, plus a rotation by twist/tilt angle α (slope tan α, positive
//     opening the gap towards the bottom edge, §3.5.1) — the minimum is then re-located;
//   - table: measured drop g_i at evenly spaced x_i = i·b/(n−1), n ≤ kMaxProfilePoints,
//     interpolated by a C¹ cubic Hermite (slopes by centred differences), then rotated by α.
// A FaceProfile is a plain value (no heap); prepare() must be called after changing it.
#pragma once

#include <array>
#include <cstdint>

namespace ringguard::models {

inline constexpr int kMaxProfilePoints = 64;

enum class ProfileKind : std::uint8_t { kBarrel, kTable };

class FaceProfile {
 public:
  /// Parabolic barrel face. width_m > 0, crown_height_m ≥ 0, |crown_offset_m| < width/2.
  static FaceProfile barrel(double width_m, double crown_height_m, double crown_offset_m = 0.0,
                            double tilt_rad = 0.0) noexcept;
  /// Tabulated drop (m) at n evenly spaced points across the width (2 ≤ n ≤ 64).
  static FaceProfile table(double width_m, const double* drop_m, int n,
                           double tilt_rad = 0.0) noexcept;

  /// True when the parameters are finite and in range (see the factory comments).
  [[nodiscard]] bool valid() const noexcept { return valid_; }
  bool operator==(const FaceProfile&) const = default;
  [[nodiscard]] double width_m() const noexcept { return width_m_; }
  [[nodiscard]] ProfileKind kind() const noexcept { return kind_; }
  [[nodiscard]] double crown_height_m() const noexcept { return crown_m_; }
  /// For a barrel: g(x) = a2 x² + a1 x + a0 (before the clamp at 0); zeros for a table.
  void barrel_coefficients(double& a2, double& a1, double& a0) const noexcept {
    if (kind_ != ProfileKind::kBarrel) {
      a2 = a1 = a0 = 0.0;
      return;
    }
    const double c = 4.0 * crown_m_ / (width_m_ * width_m_);
    a2 = c;
    a1 = tilt_slope_ - 2.0 * c * crown_pos_m_;
    a0 = c * crown_pos_m_ * crown_pos_m_ - g_min_m_;
  }
  /// Position of the minimum clearance, face coordinate (m).
  [[nodiscard]] double min_position_m() const noexcept { return x_min_m_; }

  /// g(x) ≥ 0 (m) and its slope dg/dx at face coordinate x ∈ [0, b]. Inline for the
  /// barrel, the section solver's hot path.
  [[nodiscard]] double drop_m(double x_m) const noexcept {
    if (kind_ == ProfileKind::kBarrel) {
      const double u = 2.0 * (x_m - crown_pos_m_) / width_m_;
      const double g = tilt_slope_ * x_m + crown_m_ * u * u - g_min_m_;
      return g > 0.0 ? g : 0.0;
    }
    const double g = raw(x_m) - g_min_m_;
    return g > 0.0 ? g : 0.0;
  }
  [[nodiscard]] double slope(double x_m) const noexcept {
    if (kind_ == ProfileKind::kBarrel) {
      return tilt_slope_ + 8.0 * crown_m_ * (x_m - crown_pos_m_) / (width_m_ * width_m_);
    }
    return raw_slope(x_m);
  }

 private:
  double raw(double x_m) const noexcept;        // shape before removing its minimum
  double raw_slope(double x_m) const noexcept;  // its derivative
  void locate_minimum() noexcept;

  ProfileKind kind_{ProfileKind::kBarrel};
  bool valid_{false};
  double width_m_{0.0};
  double crown_m_{0.0};
  double crown_pos_m_{0.0};
  double tilt_slope_{0.0};
  int n_{0};
  std::array<double, kMaxProfilePoints> drop_{};
  std::array<double, kMaxProfilePoints> dslope_{};
  double x_min_m_{0.0};
  double g_min_m_{0.0};
};

}  // namespace ringguard::models
