#include "ringguard/models/bore_film.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ringguard::models {

BoreFilm::BoreFilm(int n_circ, int n_axial, double z_top_m, double z_bottom_m, double bore_m,
                   double z_ring_m, double initial_film_m)
    : n_circ_(std::max(n_circ, 3)),
      n_axial_(std::max(n_axial, 2)),
      z_top_(z_top_m),
      dz_((z_bottom_m - z_top_m) / std::max(n_axial, 2)),
      area_(std::numbers::pi * bore_m / std::max(n_circ, 3) * dz_),
      z_ring_(z_ring_m),
      film_(static_cast<std::size_t>(n_circ_) * n_axial_, 0.0),
      rate_(film_.size(), 0.0) {
  for (int i = 0; i < n_circ_; ++i) {
    for (int k = 0; k < n_axial_; ++k) {
      if (exposed(k)) film_[index(i, k)] = initial_film_m;
    }
  }
}

void BoreFilm::move_ring(double z_new_m, std::span<const double> film_left_m) noexcept {
  const double z_old = z_ring_;
  z_ring_ = z_new_m;
  if (z_new_m == z_old) return;
  // Cells whose centre lies between the old and new top-edge positions change state.
  const double lo = std::min(z_old, z_new_m);
  const double hi = std::max(z_old, z_new_m);
  const int k0 = std::max(0, static_cast<int>(std::ceil((lo - z_top_) / dz_ - 0.5)));
  const int k1 = std::min(n_axial_ - 1, static_cast<int>(std::floor((hi - z_top_) / dz_ - 0.5)));
  const bool down = z_new_m > z_old;
  for (int k = k0; k <= k1; ++k) {
    const double zc = axial_centre_m(k);
    // Uncovered going down: z_old ≤ zc < z_new. Covered going up: z_new ≤ zc < z_old.
    if (!(zc >= lo && zc < hi)) continue;
    for (int i = 0; i < n_circ_; ++i) {
      double& f = film_[index(i, k)];
      if (down) {
        const double add = film_left_m.size() == static_cast<std::size_t>(n_circ_)
                               ? std::max(film_left_m[i], 0.0)
                               : 0.0;
        // A cell still holding oil (it was never covered) keeps it: deposition adds.
        f += add;
        ledger_.deposited_m3 += add * area_;
      } else {
        ledger_.picked_up_m3 += f * area_;
        f = 0.0;
      }
    }
  }
}

double BoreFilm::supply_m(int i) const noexcept {
  // Highest k with z_k < z_ring.
  const int k = static_cast<int>(std::ceil((z_ring_ - z_top_) / dz_ - 0.5)) - 1;
  if (k < 0) return 0.0;
  return film_[index(i, std::min(k, n_axial_ - 1))];
}

void BoreFilm::evaporate(double dt_s) noexcept {
  for (int k = 0; k < n_axial_; ++k) {
    if (!exposed(k)) continue;
    for (int i = 0; i < n_circ_; ++i) {
      double& f = film_[index(i, k)];
      const double after = f - rate_[index(i, k)] * dt_s;
      const double next = after > 0.0 ? after : 0.0;
      ledger_.evaporated_m3 += (f - next) * area_;
      f = next;
    }
  }
}

double BoreFilm::stored_m3() const noexcept {
  double s = 0.0;
  for (const double f : film_) s += f;
  return s * area_;
}

}  // namespace ringguard::models
