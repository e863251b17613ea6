// Evaporation (eq. 23 with Chilton–Colburn) by hand, and the bore film grid against an
// independent bookkeeping: every cell's film is what the ring left when it uncovered the
// cell, less rate × the time the cell has been exposed, floored at zero.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "no_alloc.hpp"
#include "ringguard/models/bore_film.hpp"
#include "ringguard/models/evaporation.hpp"
#include "rng.hpp"
#include "tolerance.hpp"

namespace {
using namespace ringguard::models;
using ringguard::test::rel;

TEST(Evaporation, ChiltonColburnAndEquation23ByHand) {
  const GasSide g{500.0, 1.1, 1100.0, 0.9};
  const double hd = 500.0 / (1.1 * 1100.0 * std::pow(0.9, 2.0 / 3.0));
  EXPECT_CLOSE(mass_transfer_coefficient_m_per_s(g), hd, rel(1e-14));
  EXPECT_TRUE(std::isnan(mass_transfer_coefficient_m_per_s(GasSide{0.0, 1.1, 1100.0, 0.9})));

  const Antoine sq = antoine_constants(OilSpecies::kSqualane);
  const double t = 453.15;  // 180 °C, the diesel's bore
  const double pv = std::exp(23.415931871 - 6843.8124909 / (t - 112.446));
  const double flux = hd * pv * 0.42282 / (8.314462618 * t);
  const EvaporationRate r = evaporation_rate(sq, hd, t, 850.0);
  EXPECT_CLOSE(r.mass_flux_kg_per_m2s, flux, rel(1e-12));
  EXPECT_CLOSE(r.film_rate_m_per_s, flux / 850.0, rel(1e-12));
  EXPECT_TRUE(r.in_range);
  EXPECT_FALSE(evaporation_rate(sq, hd, 300.0, 850.0).in_range);  // below 363 K: extrapolated
  EXPECT_EQ(evaporate(1e-6, 1e-3, 1.0), 0.0);
  EXPECT_CLOSE(evaporate(1e-6, 1e-4, 1e-3), 1e-6 - 1e-7, rel(1e-14));
}

TEST(BoreFilm, AgreesWithIndependentBookkeepingAndClosesTheMassBalance) {
  const int nc = 7, na = 40;
  const double z_top = 0.005, z_bot = 0.097, bore = 0.091;
  const double stroke = 0.09;
  BoreFilm bf(nc, na, z_top, z_bot, bore, z_top, 0.0);
  auto rng = ringguard::test::test_rng();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> rate(nc * na);
  for (int i = 0; i < nc; ++i) {
    for (int k = 0; k < na; ++k) {
      rate[i * na + k] = 1e-4 * u(rng);  // up to 0.1 µm/ms
      bf.set_evaporation_rate(i, k, rate[i * na + k]);
    }
  }
  // Independent model: per cell, the film deposited and the time it was uncovered.
  std::vector<double> deposited(nc * na, 0.0), t_open(nc * na, -1.0);
  const double omega = 2 * std::numbers::pi * 1500 / 60;
  const int steps = 1440;
  const double dt = 4 * std::numbers::pi / omega / steps;  // one four-stroke cycle
  std::vector<double> left(nc);
  double z_prev = z_top;
  const double stored0 = bf.stored_m3();
  for (int s = 1; s <= 2 * steps; ++s) {
    const double theta = s * dt * omega;
    const double z = z_top + 0.5 * stroke * (1 - std::cos(theta));
    for (auto& l : left) l = 2e-6 * (0.5 + u(rng));
    bf.move_ring(z, left);
    for (int k = 0; k < na; ++k) {
      const double zc = bf.axial_centre_m(k);
      for (int i = 0; i < nc; ++i) {
        if (z > z_prev && zc >= z_prev && zc < z) {
          deposited[i * na + k] = left[i];
          t_open[i * na + k] = s * dt;
        } else if (z < z_prev && zc >= z && zc < z_prev) {
          t_open[i * na + k] = -1.0;
        }
      }
    }
    bf.evaporate(dt);
    z_prev = z;
    // Compare every cell.
    for (int i = 0; i < nc; ++i) {
      for (int k = 0; k < na; ++k) {
        double expect = 0.0;
        if (t_open[i * na + k] >= 0.0) {
          const double exposure = s * dt - t_open[i * na + k] + dt;  // evaporated this step too
          expect = std::max(deposited[i * na + k] - rate[i * na + k] * exposure, 0.0);
        }
        ASSERT_NEAR(bf.film_m(i, k), expect, 1e-18) << "step " << s << " cell " << i << "," << k;
      }
    }
  }
  const FilmLedger& l = bf.ledger();
  const double change = bf.stored_m3() - stored0;
  const double booked = l.deposited_m3 - l.evaporated_m3 - l.picked_up_m3;
  EXPECT_GT(l.deposited_m3, 0.0);
  EXPECT_GT(l.evaporated_m3, 0.0);
  EXPECT_GT(l.picked_up_m3, 0.0);
  EXPECT_LE(std::abs(change - booked), 1e-12 * l.deposited_m3);
}

TEST(BoreFilm, SupplyIsTheCellJustAboveTheTopEdge) {
  BoreFilm bf(3, 10, 0.0, 0.01, 0.09, 0.0, 0.0);
  std::vector<double> left{1e-6, 2e-6, 3e-6};
  bf.move_ring(0.0055, left);  // uncovers cells 0..4 (centres 0.5 … 4.5 mm)
  EXPECT_DOUBLE_EQ(bf.supply_m(1), 2e-6);
  std::vector<double> more{5e-6, 5e-6, 5e-6};
  bf.move_ring(0.0075, more);  // uncovers 5, 6
  EXPECT_DOUBLE_EQ(bf.supply_m(0), 5e-6);
  bf.move_ring(0.0052, left);  // covers 5, 6 (picked up), supply from cell 4 again
  EXPECT_DOUBLE_EQ(bf.supply_m(2), 3e-6);
  EXPECT_CLOSE(bf.ledger().picked_up_m3, 2 * 3 * 5e-6 * bf.cell_area_m2(), rel(1e-12));
  bf.move_ring(0.0, left);
  EXPECT_EQ(bf.supply_m(0), 0.0);
  EXPECT_EQ(bf.stored_m3(), 0.0);
}

TEST(BoreFilm, StepAllocatesNothing) {
  BoreFilm bf(91, 120, 0.0, 0.1, 0.091, 0.0, 0.0);
  std::vector<double> left(91, 1e-6);
  EXPECT_NO_ALLOCATION({
    bf.move_ring(0.05, left);
    bf.evaporate(1e-4);
    bf.move_ring(0.02, left);
  });
  EXPECT_GT(bf.stored_m3(), 0.0);
}
}  // namespace
