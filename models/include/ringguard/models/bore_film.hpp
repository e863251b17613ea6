// The oil film on the bore above the top ring (dissertation §4.3): a grid of
// circumferential × axial nodes over the band the ring sweeps.
//
// Node (i, k): circumferential node i (angle 2πi/N from the thrust side, the ring's nodes),
// axial cell k of height Δz, centre z_k = z_top + (k + ½)Δz (z down from the deck). A node is
// exposed to the combustion chamber while its centre is above the ring's top edge
// (z_k < z_ring); only exposed nodes hold a film here — below the ring the bore belongs to
// the lower rings' oil and is flooded for the top ring on downstrokes (§4.3.1).
//   - downstroke: nodes the ring's top edge uncovers receive the film it leaves behind
//     (§4.3.1, deposition);
//   - exposed nodes lose oil by evaporation (eq. 23) at a per-node rate set at setup from
//     the local bore temperature;
//   - upstroke: the film just ahead of the top edge is the ring's supply h̄ (§4.3.2), and
//     the nodes the ring covers give up their oil (pick-up).
// Every volume that enters or leaves is booked, so stored − initial = deposited −
// evaporated − picked up holds to rounding.
//
// Sized at construction (the only allocation); every other call is noexcept and
// allocation-free.
#pragma once

#include <span>
#include <vector>

namespace ringguard::models {

struct FilmLedger {
  double deposited_m3{0.0};
  double evaporated_m3{0.0};
  double picked_up_m3{0.0};
};

class BoreFilm {
 public:
  /// n_circ ≥ 3 around a bore of diameter bore_m, n_axial ≥ 2 cells over [z_top, z_bottom],
  /// ring top edge initially at z_ring (nodes above it start with `initial_film_m`).
  BoreFilm(int n_circ, int n_axial, double z_top_m, double z_bottom_m, double bore_m,
           double z_ring_m, double initial_film_m);

  [[nodiscard]] int circumferential_nodes() const noexcept { return n_circ_; }
  [[nodiscard]] int axial_nodes() const noexcept { return n_axial_; }
  [[nodiscard]] double axial_centre_m(int k) const noexcept { return z_top_ + (k + 0.5) * dz_; }
  [[nodiscard]] double cell_area_m2() const noexcept { return area_; }
  [[nodiscard]] double ring_position_m() const noexcept { return z_ring_; }
  [[nodiscard]] double film_m(int i, int k) const noexcept { return film_[index(i, k)]; }
  [[nodiscard]] bool exposed(int k) const noexcept { return axial_centre_m(k) < z_ring_; }

  /// Evaporation rate (m/s of film) of node (i, k); set once, e.g. from the bore temperature.
  void set_evaporation_rate(int i, int k, double rate_m_per_s) noexcept {
    rate_[index(i, k)] = rate_m_per_s;
  }

  /// The ring's top edge moves to z_new. Moving down, the uncovered cells of column i get
  /// film_left[i]; moving up, the covered cells give up their oil. film_left.size() must be
  /// n_circ (ignored when moving up).
  void move_ring(double z_new_m, std::span<const double> film_left_m) noexcept;

  /// Supply film h̄ for column i: the film of the exposed cell nearest above the top edge
  /// (0 when no cell is exposed).
  [[nodiscard]] double supply_m(int i) const noexcept;

  /// Evaporates every exposed cell for dt (s).
  void evaporate(double dt_s) noexcept;

  [[nodiscard]] double stored_m3() const noexcept;
  [[nodiscard]] const FilmLedger& ledger() const noexcept { return ledger_; }
  void reset_ledger() noexcept { ledger_ = FilmLedger{}; }
  /// Film of every cell, column-major by circumferential node: [i * n_axial + k].
  [[nodiscard]] std::span<const double> films() const noexcept { return film_; }

 private:
  [[nodiscard]] int index(int i, int k) const noexcept { return i * n_axial_ + k; }
  int n_circ_, n_axial_;
  double z_top_, dz_, area_, z_ring_;
  std::vector<double> film_, rate_;
  FilmLedger ledger_{};
};

}  // namespace ringguard::models
