// The ring estimator with the sapphire thermal sub-step: see cylinder_estimator.hpp.
#include "ringguard/models/cylinder_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ringguard/models/kinematics.hpp"

namespace ringguard::models {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

bool finite_positive(double x) noexcept { return std::isfinite(x) && x > 0.0; }

// Overlap length of [a0, a1) and [b0, b1).
double overlap(double a0, double a1, double b0, double b1) noexcept {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

// Interval of x on ascending nodes: lower index and weight, clamped at the ends.
void bracket(std::span<const double> v, double x, int& i, double& w) noexcept {
  const int n = static_cast<int>(v.size());
  if (n < 2 || !(x > v[0])) {
    i = 0;
    w = 0.0;
    return;
  }
  if (!(x < v[n - 1])) {
    i = n - 2;
    w = 1.0;
    return;
  }
  int lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (v[mid] <= x) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  i = lo;
  w = (x - v[lo]) / (v[lo + 1] - v[lo]);
}
}  // namespace

CylinderEstimator::CylinderEstimator(const RingEstimatorModel& ring_model,
                                     const SapphireRomView& thermal_view,
                                     const CylinderCouplingView& coupling)
    : ring_model_(ring_model), c_(coupling), ring_(ring_model), thermal_(thermal_view) {
  auto require = [&](bool ok, const std::string& what) {
    if (!ok && error_.empty()) error_ = "cylinder estimator: " + what;
  };
  require(ring_model.ok(), "ring model: " + ring_model.error());
  require(thermal_.status() == SapphireStatus::kOk, "sapphire view failed validation");
  if (!error_.empty()) return;
  const int n = ring_model.nodes();
  const auto& c = coupling;
  require(c.zone_columns >= 1 && c.zone_columns <= n,
          "zone_columns = " + std::to_string(c.zone_columns) + " (accepted 1 … ring nodes)");
  require(c.zone_rows >= 1, "zone_rows must be ≥ 1");
  require(c.zone_columns * static_cast<long>(c.zone_rows) <= thermal_view.zone_count,
          "zone_columns × zone_rows exceeds the model's zone_count");
  require(std::isfinite(c.zone_theta0_rad), "zone_theta0_rad must be finite");
  require(std::isfinite(c.zone_z_top_m) && std::isfinite(c.zone_z_bottom_m) &&
              c.zone_z_bottom_m > c.zone_z_top_m,
          "zone_z_bottom_m must exceed zone_z_top_m");
  require(c.friction_to_bore_fraction >= 0.0 && c.friction_to_bore_fraction <= 1.0,
          "friction_to_bore_fraction outside [0, 1]");
  require(
      c.fixed_zone_flux_W_per_m2.empty() ||
          c.fixed_zone_flux_W_per_m2.size() == static_cast<std::size_t>(thermal_view.zone_count),
      "fixed_zone_flux_W_per_m2 needs zone_count values");
  for (const double q : c.fixed_zone_flux_W_per_m2) {
    require(std::isfinite(q), "fixed_zone_flux_W_per_m2 has a non-finite value");
  }
  const std::size_t na = c.grid_theta_rad.size(), nb = c.grid_z_m.size();
  require(na >= 1 && nb >= 1 && c.grid_node.size() == na * nb,
          "bore grid: grid_node needs grid_theta × grid_z indices");
  for (std::size_t a = 0; a < na; ++a) {
    require(std::isfinite(c.grid_theta_rad[a]) && c.grid_theta_rad[a] >= 0.0 &&
                c.grid_theta_rad[a] < kTwoPi &&
                (a == 0 || c.grid_theta_rad[a] > c.grid_theta_rad[a - 1]),
            "grid_theta_rad must ascend in [0, 2π)");
  }
  for (std::size_t b = 0; b < nb; ++b) {
    require(std::isfinite(c.grid_z_m[b]) && (b == 0 || c.grid_z_m[b] > c.grid_z_m[b - 1]),
            "grid_z_m must ascend");
  }
  for (const int k : c.grid_node) {
    require(k >= 0 && k < thermal_view.node_count, "grid_node index outside the node outputs");
  }
  require(finite_positive(c.loop_step_s), "loop_step_s must be > 0");
  require(c.camera_period_steps >= 1, "camera_period_steps must be ≥ 1");
  if (!error_.empty()) return;
  const double l = thermal_view.step_s / c.loop_step_s;
  substeps_ = static_cast<int>(std::lround(l));
  require(substeps_ >= 1 && std::abs(l - substeps_) <= 1e-9 * l,
          "the model's step_s is not a whole number of loop_step_s");
  if (!error_.empty()) return;

  n_ = n;
  cells_ = ring_model.geometry().bore_axial_nodes;
  zones_ = thermal_view.zone_count;
  const auto nn = static_cast<std::size_t>(n);
  col_a_.assign(nn, 0);
  col_b_.assign(nn, 0);
  share_a_.assign(nn, 0.0);
  share_b_.assign(nn, 0.0);
  // Node i's arc [φ_i − π/N, φ_i + π/N) against the columns, in θ relative to θ0 (mod 2π).
  const double dphi = kTwoPi / n;
  const double dcol = kTwoPi / c.zone_columns;
  for (int i = 0; i < n; ++i) {
    double a0 = std::fmod(i * dphi - 0.5 * dphi - c.zone_theta0_rad, kTwoPi);
    if (a0 < 0.0) a0 += kTwoPi;
    const int ca = std::min(static_cast<int>(a0 / dcol), c.zone_columns - 1);
    const double end_a = (ca + 1) * dcol;
    const double in_a = std::min(dphi, end_a - a0);
    col_a_[i] = ca;
    share_a_[i] = in_a / dphi;
    col_b_[i] = (ca + 1) % c.zone_columns;
    share_b_[i] = 1.0 - share_a_[i];
  }
  column_sum_.assign(static_cast<std::size_t>(c.zone_columns), 0.0);
  heat_.assign(static_cast<std::size_t>(zones_), 0.0);
  flux_.assign(static_cast<std::size_t>(zones_), 0.0);
  film_t_.assign(nn, 0.0);
  bore_t_.assign(nn * static_cast<std::size_t>(cells_), 0.0);
  cam_k_.assign(static_cast<std::size_t>(thermal_view.camera_count), 0.0);
  cam_valid_.assign(static_cast<std::size_t>(thermal_view.camera_count), 0);
  node_theta_.resize(nn);
  for (int i = 0; i < n; ++i) node_theta_[i] = theta_weights(i * dphi);
  const RingEstimatorGeometry& geo = ring_model.geometry();
  const double dz = (geo.bore_z_bottom_m - geo.bore_z_top_m) / cells_;
  row_z_.resize(static_cast<std::size_t>(cells_));
  for (int k = 0; k < cells_; ++k) row_z_[k] = z_weights(geo.bore_z_top_m + (k + 0.5) * dz);
}

CylinderEstimator::GridWeights CylinderEstimator::theta_weights(double theta_rad) const noexcept {
  const std::span<const double> th = c_.grid_theta_rad;
  const auto na = static_cast<int>(th.size());
  GridWeights g;
  if (na <= 1) return g;
  double th_w = std::fmod(theta_rad, kTwoPi);
  if (th_w < 0.0) th_w += kTwoPi;
  // Periodic in θ: between the last node and the first + 2π.
  if (th_w >= th[0] && th_w < th[na - 1]) {
    bracket(th, th_w, g.lo, g.w);
    g.hi = g.lo + 1;
  } else {
    const double span = th[0] + kTwoPi - th[na - 1];
    const double d = th_w >= th[na - 1] ? th_w - th[na - 1] : th_w + kTwoPi - th[na - 1];
    g.lo = na - 1;
    g.hi = 0;
    g.w = d / span;
  }
  return g;
}

CylinderEstimator::GridWeights CylinderEstimator::z_weights(double z_m) const noexcept {
  GridWeights g;
  bracket(c_.grid_z_m, z_m, g.lo, g.w);
  g.hi = c_.grid_z_m.size() > 1 ? g.lo + 1 : g.lo;
  return g;
}

double CylinderEstimator::bore_temperature_K(const GridWeights& a,
                                             const GridWeights& b) const noexcept {
  const auto t_nodes = thermal_.node_temperatures_K();
  const auto na = c_.grid_theta_rad.size();
  auto t = [&](int ia, int ib) {
    return t_nodes[static_cast<std::size_t>(
        c_.grid_node[static_cast<std::size_t>(ib) * na + static_cast<std::size_t>(ia)])];
  };
  const double lo = t(a.lo, b.lo) + a.w * (t(a.hi, b.lo) - t(a.lo, b.lo));
  const double hi = t(a.lo, b.hi) + a.w * (t(a.hi, b.hi) - t(a.lo, b.hi));
  return lo + b.w * (hi - lo);
}

double CylinderEstimator::bore_temperature_K(double theta_rad, double z_m) const noexcept {
  if (thermal_.node_temperatures_K().empty() || c_.grid_theta_rad.empty()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return bore_temperature_K(theta_weights(theta_rad), z_weights(z_m));
}

CylinderStatus CylinderEstimator::step(const CylinderEstimatorInputs& in) noexcept {
  CylinderStatus out = last_;
  out.thermal_committed = false;
  out.correction_begun = false;
  if (!ok() || n_ == 0 || !(in.ring.time_step_s > 0.0 && in.ring.time_step_s <= 0.1) ||
      !std::isfinite(in.ring.crank_deg) || !std::isfinite(in.ring.speed_rpm) ||
      (!in.measured_film_temperature_K.empty() &&
       in.measured_film_temperature_K.size() != static_cast<std::size_t>(n_)) ||
      in.camera_K.size() != in.camera_valid.size() ||
      (!in.camera_K.empty() && in.camera_K.size() != cam_k_.size())) {
    out.ring = EstimatorStatus::kInvalidInput;
    return out;
  }
  const RingEstimatorGeometry& geo = ring_model_.geometry();
  const auto nn = static_cast<std::size_t>(n_);
  // 1. Temperatures for the ring at its position this step (the kinematics of step()).
  const PistonMotion pm =
      piston_motion(geo.crank, in.ring.crank_deg, rpm_to_rad_per_s(in.ring.speed_rpm));
  const double z = geo.top_ring_tdc_z_m + pm.position_m;
  const double b = geo.ring_width_m;
  if (in.measured_film_temperature_K.empty()) {
    const GridWeights zw = z_weights(z + 0.5 * b);
    for (int i = 0; i < n_; ++i) film_t_[i] = bore_temperature_K(node_theta_[i], zw);
  } else {
    std::copy(in.measured_film_temperature_K.begin(), in.measured_film_temperature_K.end(),
              film_t_.begin());
  }
  const int rows = std::min(ring_model_.settings().evaporation_rows_per_step, cells_);
  for (int r = 0; r < rows; ++r) {
    const int k = (ring_.next_evaporation_row() + r) % cells_;
    for (int i = 0; i < n_; ++i) {
      bore_t_[static_cast<std::size_t>(i) * cells_ + k] =
          bore_temperature_K(node_theta_[i], row_z_[static_cast<std::size_t>(k)]);
    }
  }
  if (!in.camera_K.empty()) {  // hold the newest frame for the next thermal step
    std::copy(in.camera_K.begin(), in.camera_K.end(), cam_k_.begin());
    std::copy(in.camera_valid.begin(), in.camera_valid.end(), cam_valid_.begin());
    cam_held_ = true;
  }
  RingEstimatorInputs ring_in = in.ring;
  ring_in.film_temperature_K = film_t_;
  ring_in.bore_temperature_K = bore_t_;
  // 2. The ring.
  out.ring = ring_.step(ring_in);
  if (out.ring == EstimatorStatus::kInvalidInput) return out;  // nothing advanced
  // 3. Friction heat into the zones: Σ_k q_k Δt_k.
  const double dt = in.ring.time_step_s;
  const std::span<const double> p = ring_.friction_power_W_per_m();
  const double scale = c_.friction_to_bore_fraction * c_.zone_columns / static_cast<double>(n_);
  std::fill(column_sum_.begin(), column_sum_.end(), 0.0);
  for (std::size_t i = 0; i < nn; ++i) {
    const double q = std::abs(p[i]) * scale;  // W per m of circumference, per arc share
    column_sum_[static_cast<std::size_t>(col_a_[i])] += q * share_a_[i];
    column_sum_[static_cast<std::size_t>(col_b_[i])] += q * share_b_[i];
  }
  const double dz_row = (c_.zone_z_bottom_m - c_.zone_z_top_m) / c_.zone_rows;
  const double zr = ring_.ring_z_m();
  const int j_lo = std::max(0, static_cast<int>(std::floor((zr - c_.zone_z_top_m) / dz_row)));
  const int j_hi =
      std::min(c_.zone_rows - 1, static_cast<int>(std::floor((zr + b - c_.zone_z_top_m) / dz_row)));
  for (int j = j_lo; j <= j_hi; ++j) {
    const double r0 = c_.zone_z_top_m + j * dz_row;
    const double f = overlap(zr, zr + b, r0, r0 + dz_row) / (b * dz_row) * dt;  // 1/m · s
    if (!(f > 0.0)) continue;
    for (int col = 0; col < c_.zone_columns; ++col) {
      heat_[static_cast<std::size_t>(j) * c_.zone_columns + col] += column_sum_[col] * f;
    }
  }
  interval_s_ += dt;
  // 4. The thermal step in progress: one phase per loop step.
  if (thermal_.phased_step_pending()) {
    SapphireStatus st = SapphireStatus::kOk;
    if (thermal_.advance_phased_step(st)) {
      out.thermal = st;
      out.thermal_committed = true;
    }
  }
  if (++in_interval_ >= substeps_) {  // the sub-interval closes: its mean flux starts a step
    for (int q = 0; q < zones_; ++q) {
      const auto qq = static_cast<std::size_t>(q);
      const double fixed =
          c_.fixed_zone_flux_W_per_m2.empty() ? 0.0 : c_.fixed_zone_flux_W_per_m2[qq];
      flux_[qq] = heat_[qq] / interval_s_ + fixed;
      heat_[qq] = 0.0;
    }
    in_interval_ = 0;
    interval_s_ = 0.0;
    SapphireStatus st = SapphireStatus::kOk;
    if (cam_held_ && steps_since_correction_ + 1 >= c_.camera_period_steps) {
      st = thermal_.begin_phased_step(flux_, substeps_, cam_k_, cam_valid_);
      out.correction_begun = true;
      out.correction = thermal_.last_correction_status();
      cam_held_ = false;
      steps_since_correction_ = 0;
    } else {
      st = thermal_.begin_phased_step(flux_, substeps_);
      ++steps_since_correction_;
    }
    if (st != SapphireStatus::kOk) out.thermal = st;
  }
  last_ = out;
  return out;
}

}  // namespace ringguard::models
