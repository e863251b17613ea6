#include "ringguard/models/ring_face.hpp"

#include <algorithm>
#include <cmath>

namespace ringguard::models {

FaceProfile FaceProfile::barrel(double width_m, double crown_height_m, double crown_offset_m,
                                double tilt_rad) noexcept {
  FaceProfile p;
  p.kind_ = ProfileKind::kBarrel;
  p.width_m_ = width_m;
  p.crown_m_ = crown_height_m;
  p.crown_pos_m_ = 0.5 * width_m + crown_offset_m;
  p.tilt_slope_ = std::tan(tilt_rad);
  p.valid_ = std::isfinite(width_m) && std::isfinite(crown_height_m) &&
             std::isfinite(crown_offset_m) && std::isfinite(tilt_rad) && width_m > 0.0 &&
             crown_height_m >= 0.0 && std::abs(crown_offset_m) < 0.5 * width_m &&
             std::abs(tilt_rad) < 0.1;
  if (p.valid_) p.locate_minimum();
  return p;
}

FaceProfile FaceProfile::table(double width_m, const double* drop_m, int n,
                               double tilt_rad) noexcept {
  FaceProfile p;
  p.kind_ = ProfileKind::kTable;
  p.width_m_ = width_m;
  p.tilt_slope_ = std::tan(tilt_rad);
  p.valid_ = std::isfinite(width_m) && width_m > 0.0 && drop_m != nullptr && n >= 2 &&
             n <= kMaxProfilePoints && std::isfinite(tilt_rad) && std::abs(tilt_rad) < 0.1;
  if (!p.valid_) return p;
  p.n_ = n;
  for (int i = 0; i < n; ++i) {
    p.valid_ = p.valid_ && std::isfinite(drop_m[i]);
    p.drop_[i] = drop_m[i];
  }
  if (!p.valid_) return p;
  const double dx = width_m / (n - 1);
  // Slopes by second-order differences (centred inside, one-sided at the ends), so a
  // sampled parabola is reproduced exactly.
  for (int i = 0; i < n; ++i) {
    if (n == 2) {
      p.dslope_[i] = (p.drop_[1] - p.drop_[0]) / dx;
    } else if (i == 0) {
      p.dslope_[i] = (-3.0 * p.drop_[0] + 4.0 * p.drop_[1] - p.drop_[2]) / (2.0 * dx);
    } else if (i == n - 1) {
      p.dslope_[i] = (3.0 * p.drop_[n - 1] - 4.0 * p.drop_[n - 2] + p.drop_[n - 3]) / (2.0 * dx);
    } else {
      p.dslope_[i] = (p.drop_[i + 1] - p.drop_[i - 1]) / (2.0 * dx);
    }
  }
  p.crown_m_ = *std::max_element(p.drop_.begin(), p.drop_.begin() + n) -
               *std::min_element(p.drop_.begin(), p.drop_.begin() + n);
  p.locate_minimum();
  return p;
}

double FaceProfile::raw(double x) const noexcept {
  double g = tilt_slope_ * x;
  if (kind_ == ProfileKind::kBarrel) {
    const double u = 2.0 * (x - crown_pos_m_) / width_m_;
    return g + crown_m_ * u * u;
  }
  const double dx = width_m_ / (n_ - 1);
  const double t_all = std::clamp(x / dx, 0.0, static_cast<double>(n_ - 1));
  const int i = std::min(static_cast<int>(t_all), n_ - 2);
  const double t = t_all - i;
  const double h00 = (1 + 2 * t) * (1 - t) * (1 - t);
  const double h10 = t * (1 - t) * (1 - t);
  const double h01 = t * t * (3 - 2 * t);
  const double h11 = t * t * (t - 1);
  return g + h00 * drop_[i] + h10 * dx * dslope_[i] + h01 * drop_[i + 1] +
         h11 * dx * dslope_[i + 1];
}

double FaceProfile::raw_slope(double x) const noexcept {
  if (kind_ == ProfileKind::kBarrel) {
    return tilt_slope_ + 8.0 * crown_m_ * (x - crown_pos_m_) / (width_m_ * width_m_);
  }
  const double dx = width_m_ / (n_ - 1);
  const double t_all = std::clamp(x / dx, 0.0, static_cast<double>(n_ - 1));
  const int i = std::min(static_cast<int>(t_all), n_ - 2);
  const double t = t_all - i;
  const double d00 = 6 * t * t - 6 * t;
  const double d10 = 3 * t * t - 4 * t + 1;
  const double d01 = -d00;
  const double d11 = 3 * t * t - 2 * t;
  return tilt_slope_ + (d00 * drop_[i] + d01 * drop_[i + 1]) / dx + d10 * dslope_[i] +
         d11 * dslope_[i + 1];
}

void FaceProfile::locate_minimum() noexcept {
  if (kind_ == ProfileKind::kBarrel) {
    // Vertex of the rotated parabola, clamped to the face.
    const double x =
        crown_m_ > 0.0 ? crown_pos_m_ - tilt_slope_ * width_m_ * width_m_ / (8.0 * crown_m_)
                       : (tilt_slope_ > 0.0 ? 0.0 : (tilt_slope_ < 0.0 ? width_m_ : crown_pos_m_));
    x_min_m_ = std::clamp(x, 0.0, width_m_);
  } else {
    // Dense scan, then golden refinement around the best sample.
    constexpr int kScan = 2001;
    double best = raw(0.0);
    double xb = 0.0;
    for (int i = 1; i < kScan; ++i) {
      const double x = width_m_ * i / (kScan - 1);
      const double v = raw(x);
      if (v < best) {
        best = v;
        xb = x;
      }
    }
    double a = std::max(0.0, xb - width_m_ / (kScan - 1));
    double b = std::min(width_m_, xb + width_m_ / (kScan - 1));
    const double r = 0.6180339887498949;
    for (int k = 0; k < 80; ++k) {
      const double c = b - r * (b - a);
      const double d = a + r * (b - a);
      if (raw(c) < raw(d)) {
        b = d;
      } else {
        a = c;
      }
    }
    x_min_m_ = 0.5 * (a + b);
  }
  g_min_m_ = raw(x_min_m_);
}

}  // namespace ringguard::models
