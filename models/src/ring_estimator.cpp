#include "ringguard/models/ring_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace ringguard::models {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kStiffnessFloor = 1e-3;  // × F_R/h: a node carrying nothing still has a pivot
constexpr double kMaxLogStep = 0.7;       // a local Newton step changes h by at most ×2
constexpr double kAttachedLimit = 1.0 - 1e-3;  // x₁/b beyond which no film is attached
constexpr double kStarvedLimit = 1e-3;         // x₁/b above which the section is starved
constexpr double kPinnedStiffness = 1e6;       // × F_R/h: a node held at its detachment limit
constexpr double kBracketClosed = 1e-7;        // relative bracket width that locates a load jump
constexpr double kAcross = 1e-9;               // relative step past a located regime boundary
constexpr double kOvershoot = 1.01;            // … and past the boundary tangent's estimate
// An evaluation is moved along its tangents instead of repeated within a relative film change
// of kLinearBand if its outputs move along theirs by at most kOutputBand (relative; x₁/b
// absolute): in_linear_band().
constexpr double kLinearBand = 1e-3;
constexpr double kOutputBand = 1e-2;
constexpr float kCgResidual = 1e-2f;  // CG residual (relative) that ends the iterations

// The section at film h0 + dh from its evaluation s at h0, every quantity moved along its
// tangent (first-order exact; in_linear_band() bounds what that leaves).
double moved_asperity(const ReducedSection& s, double dh) noexcept {
  return std::max(s.load_asperity_N_per_m + s.d_asperity_d_h * dh, 0.0);
}
double moved_hydro(const ReducedSection& s, double dh) noexcept {
  return std::max(s.load_hydro_N_per_m + (s.d_load_d_h - s.d_asperity_d_h) * dh, 0.0);
}
ReducedSection extrapolated(const ReducedSection& s, double dh) noexcept {
  ReducedSection out = s;
  if (dh == 0.0) return out;
  out.load_asperity_N_per_m = moved_asperity(s, dh);
  out.load_hydro_N_per_m = moved_hydro(s, dh);
  out.friction_viscous_N_per_m = std::max(s.friction_viscous_N_per_m + s.d_friction_d_h * dh, 0.0);
  out.x1_over_b = std::clamp(s.x1_over_b + s.d_x1_d_h * dh, 0.0, 1.0);
  out.film_left_m = std::max(s.film_left_m + s.d_film_left_d_h * dh, 0.0);
  return out;
}

// F_h + F_a of extrapolated(s, dh), without forming the rest.
double extrapolated_load(const ReducedSection& s, double dh) noexcept {
  if (dh == 0.0) return s.load_hydro_N_per_m + s.load_asperity_N_per_m;
  return moved_hydro(s, dh) + moved_asperity(s, dh);
}

// Whether film h is within the linear band of the evaluation s at h0: on the same side of σ
// (the section changes branch there), the film moved by at most kLinearBand relative, a finite
// load slope, and along their tangents friction and the film left move by at most kOutputBand
// of their values, x₁/b by at most kOutputBand. Moving s there is accurate to second order, and
// where the step crosses a table cell's edge (a kink of the multilinear tables) to a fraction
// of the change itself. On a starved film η changes ~10²× faster than h, and the output gates
// are the ones that bind. The floors (friction 10⁻³ of the load, film left 10⁻³ h) keep a
// vanishing output from closing the band. A NaN fails every comparison: evaluated.
[[gnu::always_inline]] inline bool in_linear_band(const ReducedSection& s, double h, double h0,
                                                  double sigma) noexcept {
  const double dh = std::abs(h - h0);
  const double load = s.load_hydro_N_per_m + s.load_asperity_N_per_m;
  return h0 > 0.0 && (h > sigma) == (h0 > sigma) && dh <= kLinearBand * h0 &&
         std::isfinite(s.d_load_d_h) &&
         std::abs(s.d_friction_d_h) * dh <=
             kOutputBand * (std::abs(s.friction_viscous_N_per_m) + 1e-3 * load) &&
         std::abs(s.d_film_left_d_h) * dh <= kOutputBand * (s.film_left_m + 1e-3 * h0) &&
         std::abs(s.d_x1_d_h) * dh <= kOutputBand;
}

// A Newton step h → hn of the load balance that would cross a supply-regime boundary of the
// evaluation s at h (ring_tables.hpp ReducedSection: the flooded→starved kink w = 1 and the
// detachment jump pd·w = 1, both smooth in h) stops just across the nearest one, located on
// the boundary function's tangent: the load curve's slope on one side says nothing about the
// other, while the boundary itself is found quadratically. Returns hn when no boundary is
// crossed (or s is not supply-limited).
double across_boundary(const ReducedSection& s, double h, double hn) noexcept {
  if (!s.supply_limited) return hn;
  const double dh = hn - h;
  double x_best = dh;
  auto consider = [&](double b, double db) noexcept {
    if (!(db != 0.0) || !std::isfinite(db)) return;
    const double x = -b / db;
    if (x * dh > 0.0 && std::abs(x) < std::abs(x_best)) x_best = x;
  };
  const double w = s.supply_w, dw = s.d_supply_w_d_h;
  consider(w - 1.0, dw);  // flooded ↔ starved
  const double pw = s.detach_psi * w;
  if (w > 1.0 && pw > 0.0) {  // starved or detached: the detachment boundary, as
    // √(pd·w) = 1 — pd and w both vanish near where the flooded intake does, so pd·w is
    // nearly quadratic there and its own tangent would converge only linearly
    const double root = std::sqrt(pw);
    consider(root - 1.0, (s.d_detach_psi_d_h * w + s.detach_psi * dw) / (2.0 * root));
  }
  if (x_best == dh) return hn;
  // 1 % past the tangent's estimate: the estimate from a film away from the boundary falls
  // short by its second-order error, and a landing short costs an evaluation.
  const double hb = h + kOvershoot * x_best;
  return hb + std::copysign(kAcross * hb, dh);
}

bool finite_positive(double x) noexcept { return std::isfinite(x) && x > 0.0; }

// The thinnest film of the hydrodynamic branch (just above σ), and where a local solve starts.
double film_floor(double sigma) noexcept { return sigma * (1.0 + 1e-6); }
double start_film(double h_start, double sigma) noexcept {
  return std::clamp(std::isfinite(h_start) ? h_start : 2.0 * sigma, film_floor(sigma), kMaxFilm_m);
}

// The first problem of a face table, or empty.
std::string check_face(const FaceTableView& f, const char* name) {
  std::string err;
  auto require = [&](bool ok, const std::string& what) {
    if (!ok && err.empty()) err = "ring estimator: " + what;
  };
  const std::size_t n = f.film.nodes.size() * f.supply.nodes.size() * f.gas.nodes.size() *
                        f.squeeze.nodes.size() * kFaceQuantities;
  require(!f.film.nodes.empty() && !f.gas.nodes.empty() && !f.squeeze.nodes.empty() &&
              !f.supply.nodes.empty(),
          std::string(name) + ": empty axis");
  require(f.values.size() == n, std::string(name) + ": values hold " +
                                    std::to_string(f.values.size()) + ", axes need " +
                                    std::to_string(n));
  for (const AxisView* a : {&f.film, &f.supply, &f.gas, &f.squeeze}) {
    for (std::size_t i = 1; i < a->nodes.size(); ++i) {
      require(a->nodes[i] > a->nodes[i - 1],
              std::string(name) + ": axis " + a->name + " not strictly increasing");
    }
  }
  require(
      f.flooded_inlet.size() == f.film.nodes.size() * f.gas.nodes.size() * f.squeeze.nodes.size(),
      std::string(name) + ": flooded_inlet needs film × gas × squeeze values");
  for (const double v : f.values)
    require(std::isfinite(v), std::string(name) + ": non-finite value");
  require(f.detach_psi.size() == f.flooded_inlet.size(),
          std::string(name) + ": detach_psi needs film × gas × squeeze values");
  for (const double v : f.flooded_inlet) {
    require(std::isfinite(v), std::string(name) + ": non-finite flooded inlet flux");
  }
  for (const double v : f.detach_psi) {
    require(v >= 0.0 && v <= 1.0, std::string(name) + ": detach_psi outside [0, 1]");
  }
  return err;
}
}  // namespace

const char* to_string(EstimatorStatus s) noexcept {
  switch (s) {
    case EstimatorStatus::kOk:
      return "ok";
    case EstimatorStatus::kNotConverged:
      return "not converged";
    case EstimatorStatus::kOutOfTableRange:
      return "out of table range";
    case EstimatorStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

RingEstimatorModel::RingEstimatorModel(const RingTablesView& tables,
                                       const RingEstimatorDataView& data,
                                       const RingEstimatorSettings& settings)
    : tables_(tables), geo_(data.geometry), settings_(settings) {
  // Setup-time checks: the first problem is kept in error_ (models/ throws nothing).
  auto require = [&](bool ok, const std::string& what) {
    if (!ok && error_.empty()) error_ = "ring estimator: " + what;
  };
  const int n = geo_.nodes;
  require(n >= 12 && n <= 361, "geometry.nodes = " + std::to_string(n) + " (accepted 12 … 361)");
  require(is_valid(geo_.crank), "geometry.crank: invalid slider-crank");
  require(finite_positive(geo_.ring_width_m), "geometry.ring_width_m must be > 0");
  require(std::isfinite(geo_.elastic_pressure_Pa) && geo_.elastic_pressure_Pa >= 0.0,
          "geometry.elastic_pressure_Pa must be ≥ 0");
  require(finite_positive(geo_.ambient_pressure_Pa), "geometry.ambient_pressure_Pa must be > 0");
  require(geo_.bore_axial_nodes >= 2, "geometry.bore_axial_nodes must be ≥ 2");
  require(geo_.bore_z_bottom_m > geo_.bore_z_top_m, "geometry.bore_z: bottom must exceed top");
  require(finite_positive(geo_.bore_m), "geometry.bore_m must be > 0");
  require(is_valid(geo_.ring_wear) && is_valid(geo_.bore_wear), "geometry: invalid wear material");
  require(finite_positive(tables_.sigma_m), "tables.sigma_m must be > 0 (the film axis is h/σ)");
  require(finite_positive(tables_.width_m) &&
              std::abs(tables_.width_m - geo_.ring_width_m) <= 1e-12 * geo_.ring_width_m,
          "tables.width_m differs from geometry.ring_width_m");
  require(finite_positive(tables_.curvature_per_m), "tables.curvature_per_m must be > 0");
  if (error_.empty()) error_ = check_face(tables_.upstroke, "tables.upstroke");
  if (error_.empty()) error_ = check_face(tables_.downstroke, "tables.downstroke");
  if (error_.empty()) {  // the axes' divisions and searches once, here, instead of per lookup
    AxisView* axes[8] = {&tables_.upstroke.film,   &tables_.upstroke.supply,
                         &tables_.upstroke.gas,    &tables_.upstroke.squeeze,
                         &tables_.downstroke.film, &tables_.downstroke.supply,
                         &tables_.downstroke.gas,  &tables_.downstroke.squeeze};
    lookups_.reserve(8);
    for (AxisView* a : axes) lookups_.emplace_back(*a).attach(*a);
  }
  for (const UniformTableView* t : {&tables_.asperity, &tables_.viscosity, &tables_.evaporation}) {
    require(t->values.size() >= 2 && finite_positive(t->dx), "a 1-D table is empty or unordered");
    for (const double v : t->values)
      require(std::isfinite(v), "a 1-D table has a non-finite value");
  }
  require(settings_.tolerance > 0.0 && settings_.tolerance < 0.1, "settings.tolerance (0, 0.1)");
  require(settings_.coupling_tolerance > 0.0, "settings.coupling_tolerance must be > 0");
  require(
      settings_.max_coupling_iterations >= 1,
      "settings.max_coupling_iterations = " + std::to_string(settings_.max_coupling_iterations) +
          " (accepted ≥ 1: the carried ring reaction needs a restoring coupled iteration)");
  require(settings_.max_local_iterations >= 1 && settings_.cg_iterations >= 1 &&
              settings_.evaporation_rows_per_step >= 0,
          "settings: iteration counts");
  const std::size_t nn = static_cast<std::size_t>(n);
  require(data.compliance_m_per_N_per_m.size() == nn * nn,
          "compliance has " + std::to_string(data.compliance_m_per_N_per_m.size()) +
              " values, needs N² = " + std::to_string(nn * nn));
  require(data.dry_fit_clearance_m.empty() || data.dry_fit_clearance_m.size() == nn,
          "dry_fit_clearance_m needs N values");
  require(data.distortion_m.empty() ||
              data.distortion_m.size() == nn * static_cast<std::size_t>(geo_.bore_axial_nodes),
          "distortion_m needs N × M values");
  if (!error_.empty()) return;
  dry_fit_ = data.dry_fit_clearance_m;
  distortion_ = data.distortion_m;

  Eigen::MatrixXd basis(n, 3);  // the rigid modes 1, cos φ, sin φ
  for (int i = 0; i < n; ++i) {
    const double phi = kTwoPi * i / n;
    basis(i, 0) = 1.0;
    basis(i, 1) = std::cos(phi);
    basis(i, 2) = std::sin(phi);
  }
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c(i, j) = data.compliance_m_per_N_per_m[nn * i + j];
  }
  require(c.allFinite(), "compliance has non-finite values");
  if (!error_.empty()) return;
  c = 0.5 * (c + c.transpose()).eval();
  // S = C⁺ on the bending modes: (C + q̄Q)⁻¹ − Q/q̄ with Q the rigid-mode projector; q̄ (the
  // mean bending compliance) keeps C + q̄Q well scaled.
  const Eigen::MatrixXd q = basis * (basis.transpose() * basis).inverse() * basis.transpose();
  const double q_bar = c.trace() / (n - 3);
  require(q_bar > 0.0, "compliance has no positive bending compliance");
  if (!error_.empty()) return;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c + q_bar * q);
  require(es.info() == Eigen::Success, "compliance eigen-decomposition failed");
  if (!error_.empty()) return;
  require(es.eigenvalues().minCoeff() > 1e-14 * es.eigenvalues().maxCoeff(),
          "compliance is not positive definite on the bending modes");
  if (!error_.empty()) return;
  stiff_ = es.eigenvectors() * es.eigenvalues().cwiseInverse().asDiagonal() *
               es.eigenvectors().transpose() -
           q / q_bar;
  stiff_ = 0.5 * (stiff_ + stiff_.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ks(stiff_);
  require(ks.info() == Eigen::Success, "stiffness eigen-decomposition failed");
  if (!error_.empty()) return;
  modes_f_ = ks.eigenvectors().cast<float>();
  mode_k_f_ = ks.eigenvalues().cwiseMax(0.0).cast<float>();
  stiff_f_ = stiff_.cast<float>();
}

RingEstimator::RingEstimator(const RingEstimatorModel& model)
    : m_(model),
      n_(model.geo_.nodes),
      m_cells_(model.geo_.bore_axial_nodes),
      dz_((model.geo_.bore_z_bottom_m - model.geo_.bore_z_top_m) / model.geo_.bore_axial_nodes),
      cell_area_(std::numbers::pi * model.geo_.bore_m / model.geo_.nodes *
                 (model.geo_.bore_z_bottom_m - model.geo_.bore_z_top_m) /
                 model.geo_.bore_axial_nodes) {
  if (!model.ok()) n_ = 0;  // an invalid model: every step returns kInvalidInput
  const std::size_t n = static_cast<std::size_t>(n_);
  limit_.assign(static_cast<std::size_t>(n_), 0);
  lo_.assign(static_cast<std::size_t>(n_), -1.0);
  hi_.assign(static_cast<std::size_t>(n_), -1.0);
  lo_eval_.assign(static_cast<std::size_t>(n_), ReducedSection{});
  active_.assign(static_cast<std::size_t>(n_), 0);
  all_nodes_.resize(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) all_nodes_[static_cast<std::size_t>(i)] = i;
  visc_oor_.assign(static_cast<std::size_t>(n_), 0);
  visc_T_.assign(n, std::numeric_limits<double>::quiet_NaN());  // never equal: first lookup
  visc_mu_.assign(n, 0.0);
  for (auto* v : {&reaction_,  &h_,      &h_prev_, &h_older_,   &h_oldest_, &h_pred_,   &target_,
                  &k_,         &d_,      &f_l_,    &f_hyd_,     &f_asp_,    &fric_,     &power_,
                  &film_left_, &supply_, &x1_,     &wear_rate_, &deposit_,  &ring_wear_}) {
    v->assign(n, 0.0);
  }
  cond_.assign(n, NodeConditions{});
  last_.assign(n, ReducedSection{});
  last_h_.assign(n, -1.0);
  regime_.assign(n, Regime::kFullyFloodedHydrodynamic);
  const std::size_t cells = n * static_cast<std::size_t>(m_cells_);
  cell_film_.assign(cells, 0.0);
  cell_time_.assign(cells, 0.0);
  cell_rate_.assign(cells, 0.0);
  cell_T_.assign(cells, std::numeric_limits<double>::quiet_NaN());  // no rate set yet
  bore_wear_.assign(cells, 0.0);
  for (auto* v : {&x_, &r_, &q_, &y_, &dh_, &tmp_, &y_x_}) v->setZero(n_);
  for (auto* v : {&kf_, &zf_, &pf_, &qf_, &yf_, &tf_, &dhf_, &syf_, &sdhf_}) v->setZero(n_);
  z_ring_ = model.geo_.top_ring_tdc_z_m;
}

double RingEstimator::film_now(std::size_t cell) const noexcept {
  const double f = cell_film_[cell] - cell_rate_[cell] * (time_s_ - cell_time_[cell]);
  return f > 0.0 ? f : 0.0;
}

double RingEstimator::bore_film_m(int i, int k) const noexcept {
  if (i < 0 || i >= n_ || k < 0 || k >= m_cells_) return 0.0;
  return film_now(static_cast<std::size_t>(i) * m_cells_ + k);
}

// As BoreFilm::move_ring (bore_film.hpp): cells whose centre the top edge crosses change state.
void RingEstimator::move_ring(double z_new) noexcept {
  const double z_old = z_ring_;
  z_ring_ = z_new;
  if (z_new == z_old) return;
  const double z_top = m_.geo_.bore_z_top_m;
  const double lo = std::min(z_old, z_new);
  const double hi = std::max(z_old, z_new);
  const int k0 = std::max(0, static_cast<int>(std::ceil((lo - z_top) / dz_ - 0.5)));
  const int k1 = std::min(m_cells_ - 1, static_cast<int>(std::floor((hi - z_top) / dz_ - 0.5)));
  const bool down = z_new > z_old;
  for (int k = k0; k <= k1; ++k) {
    const double zc = z_top + (k + 0.5) * dz_;
    if (!(zc >= lo && zc < hi)) continue;
    for (int i = 0; i < n_; ++i) {
      const std::size_t c = static_cast<std::size_t>(i) * m_cells_ + k;
      // Down: the uncovered cell receives the film left behind (adding to what it holds);
      // up: the covered cell's oil is picked up.
      cell_film_[c] = down ? film_now(c) + std::max(deposit_[i], 0.0) : 0.0;
      cell_time_[c] = time_s_;
    }
  }
}

double RingEstimator::cell_supply(int i) const noexcept {
  const int k = static_cast<int>(std::ceil((z_ring_ - m_.geo_.bore_z_top_m) / dz_ - 0.5)) - 1;
  if (k < 0) return 0.0;
  return film_now(static_cast<std::size_t>(i) * m_cells_ + std::min(k, m_cells_ - 1));
}

void RingEstimator::refresh_rates(std::span<const double> t_K) noexcept {
  const int rows = std::min(m_.settings_.evaporation_rows_per_step, m_cells_);
  for (int r = 0; r < rows; ++r) {
    const int k = rate_row_;
    rate_row_ = (rate_row_ + 1) % m_cells_;
    for (int i = 0; i < n_; ++i) {
      const std::size_t c = static_cast<std::size_t>(i) * m_cells_ + k;
      // The rate is a function of the temperature alone: an unchanged temperature (the
      // thermal model updates every 10 ms, the rows cycle every 12 steps) keeps the cell as
      // it is — the same rate without its table lookup (an exponential), and its lazy film not
      // rebased (the same film, rounded once instead of at every rebase).
      if (t_K[c] == cell_T_[c]) continue;
      cell_T_[c] = t_K[c];
      cell_film_[c] = film_now(c);  // the old rate up to now, the new one from now on
      cell_time_[c] = time_s_;
      const double rate = sample_uniform(m_.tables_.evaporation, t_K[c]).value;
      cell_rate_[c] = std::isfinite(rate) ? rate : 0.0;
    }
  }
}

bool RingEstimator::set_bore_temperature(std::span<const double> t_K) noexcept {
  if (t_K.size() != static_cast<std::size_t>(n_) * m_cells_) return false;
  for (const double t : t_K) {
    if (!finite_positive(t)) return false;
  }
  for (std::size_t c = 0; c < t_K.size(); ++c) {
    cell_T_[c] = t_K[c];
    cell_film_[c] = film_now(c);
    cell_time_[c] = time_s_;
    const double rate = sample_uniform(m_.tables_.evaporation, t_K[c]).value;
    cell_rate_[c] = std::isfinite(rate) ? rate : 0.0;
  }
  return true;
}

void RingEstimator::reset_wear() noexcept {
  std::fill(bore_wear_.begin(), bore_wear_.end(), 0.0);
  std::fill(ring_wear_.begin(), ring_wear_.end(), 0.0);
}

bool RingEstimator::set_wear(std::span<const double> bore_wear_m,
                             std::span<const double> ring_wear_m) noexcept {
  if (bore_wear_m.size() != bore_wear_.size() || ring_wear_m.size() != ring_wear_.size()) {
    return false;
  }
  const auto good = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!std::all_of(bore_wear_m.begin(), bore_wear_m.end(), good) ||
      !std::all_of(ring_wear_m.begin(), ring_wear_m.end(), good)) {
    return false;
  }
  std::copy(bore_wear_m.begin(), bore_wear_m.end(), bore_wear_.begin());
  std::copy(ring_wear_m.begin(), ring_wear_m.end(), ring_wear_.begin());
  return true;
}

void RingEstimator::reset_film() noexcept {
  steps_done_ = 0;
  std::fill(reaction_.begin(), reaction_.end(), 0.0);
}

bool RingEstimator::set_film(std::span<const double> h_m) noexcept {
  if (h_m.size() != static_cast<std::size_t>(n_)) return false;
  for (const double h : h_m) {
    if (!finite_positive(h)) return false;
  }
  for (int i = 0; i < n_; ++i) h_[i] = h_prev_[i] = h_older_[i] = h_oldest_[i] = h_m[i];
  steps_done_ = 1;  // a history without a trend: the predictor holds h
  return true;
}

double RingEstimator::distortion(int i, double z) const noexcept {
  if (m_.distortion_.empty()) return 0.0;
  const double s = (z - m_.geo_.bore_z_top_m) / dz_ - 0.5;
  const double* row = m_.distortion_.data() + static_cast<std::size_t>(i) * m_cells_;
  if (!(s > 0.0)) return row[0];
  if (!(s < m_cells_ - 1)) return row[m_cells_ - 1];
  const int k = static_cast<int>(s);
  const double w = s - k;
  return row[k] + w * (row[k + 1] - row[k]);
}

// The local solve starts from the quadratic through the last three films, within ×[1/2, 2] of
// the last (after a start or reset_film: the last film on the second step — the first is the
// uncoupled start —, the line on the third, the quadratic from the fourth; after set_film the
// last film, then the line, then the quadratic). It only chooses where the Newton starts: the
// balance it converges to is the same within its tolerance. Over the benchmark's cycle (5 cycles,
// bench checksum tool) the quadratic took the evaluations 532 077 → 517 244 and the coupled median
// step 11.9 → 11.1 µs against the line (films within 1.5·10⁻⁴, cycle-mean friction power within
// 0.06 %); a cubic did worse (536 263 evaluations, p99 +7 %): its error constant grows and it
// amplifies the local solves' residuals. From a cold start the quadratic costs more coupled
// iterations over the first two cycles, while the bore film settles (151 and 207 per 800-step cycle
// against 1 and 110), none in one step more than one; from the third cycle on 203–274 against
// 263–281.
double predicted_film_m(double h_prev_m, double h_older_m, double h_oldest_m,
                        int history) noexcept {
  double pred = h_prev_m;
  if (history >= 3) {
    pred = 3.0 * (h_prev_m - h_older_m) + h_oldest_m;
  } else if (history >= 2) {
    pred = 2.0 * h_prev_m - h_older_m;
  }
  return std::clamp(pred, 0.5 * h_prev_m, 2.0 * h_prev_m);
}

// Eq. (15) for node i: F_h(h) + F_a(h) = target, bracketed Newton in ln h. The hydrodynamic
// branch (h > σ) is taken whenever the film just above σ carries the target — the section's
// own choice (ring_section.hpp; cycle.hpp's σ barrier); otherwise the asperities alone carry
// it below σ (full boundary, §3.5.1).
//
// A Newton step that would cross a supply-regime boundary of the evaluation — the
// flooded→starved kink (w = 1/ψ = 1) or the detachment jump (ψ_det·w = 1) — stops just across
// it, located on the boundary's own smooth function (across_boundary()). Where the flooded
// inlet flux nearly vanishes the whole starved range lies within ~10⁻⁴ of h and F falls by
// thousands of N/m across it: the slope on one side says nothing about the other, and the
// geometric bisection this replaces needed ~22 evaluations to find the balance in that band
// (measured over the benchmark's cycle; now ≤ 8). Bisection remains the fallback when a step
// leaves the bracket.
//
// The last Newton step is not evaluated when it is small: a step within the evaluation's
// linear band (in_linear_band(): the film by ≤ kLinearBand relative, the outputs along their
// tangents by ≤ kOutputBand) is closed along the tangents (the error that leaves is second
// order), never across a regime boundary. The evaluation the film rests on stays in
// last_/last_h_ for the coupling and the outputs, which extrapolate from it the same way
// (extrapolated()). The output gates are what let a starved film close here: with its outputs
// held, as they once were, one had to close within 10⁻⁵ (2–3 evaluations per node on the
// starved upstroke of the benchmark's cycle instead of 1–2).
void RingEstimator::start_node(int i, double h_start) noexcept {
  last_h_[i] = start_film(h_start, m_.tables_.sigma_m);  // evaluated by the caller
  lo_[i] = -1.0;                                         // no bracket yet
  hi_[i] = -1.0;
  limit_[i] = 0;
}

// One iteration of node i's local solve on its evaluation last_[i] at last_h_[i]: kConverged
// (h_[i] the solution), kStopped (lift-off: h_[i] = kMaxFilm_m carries more than the target),
// kAsperity (the film just above σ carries too little: solve_asperity()) or kNext (h_[i] the
// next film to evaluate; the last iterate when the iterations end there).
RingEstimator::LocalStep RingEstimator::local_update(int i) noexcept {
  const double sigma = m_.tables_.sigma_m;
  const double target = target_[i];
  const double tol = m_.settings_.tolerance * target;
  const double h_floor = film_floor(sigma);
  const double h = last_h_[i];
  const ReducedSection& s = last_[i];
  double& lo = lo_[i];  // thinner film with surplus load …
  double& hi = hi_[i];  // … thicker with deficit (−1: none yet)
  ++evaluations_;
  const double r = s.load_hydro_N_per_m + s.load_asperity_N_per_m - target;
  k_[i] = -s.d_load_d_h;
  h_[i] = h;
  if (std::abs(r) <= tol) return LocalStep::kConverged;
  if (r > 0.0) {
    lo = h;
    lo_eval_[i] = s;  // the evaluation at lo (a node at its limit keeps it)
    // Lift-off: carries more than the target even at kMaxFilm_m.
    if (h >= kMaxFilm_m) return LocalStep::kStopped;
  } else {
    hi = h;
    // The film just above σ cannot carry it: asperities alone.
    if (h <= h_floor) return LocalStep::kAsperity;
  }
  const bool slope = s.d_load_d_h < 0.0 && std::isfinite(s.d_load_d_h);
  const bool bracketed = lo > 0.0 && hi > 0.0;
  if (slope) {  // a small last step: closed along the tangents, not evaluated
    const double hn = h - r / s.d_load_d_h;
    if (in_linear_band(s, hn, h, sigma) && hn > h_floor && hn < kMaxFilm_m &&
        (!bracketed || (hn > lo && hn < hi)) && across_boundary(s, h, hn) == hn) {
      h_[i] = hn;
      return LocalStep::kConverged;
    }
  }
  double step = slope ? -r / (h * s.d_load_d_h) : (r > 0.0 ? kMaxLogStep : -kMaxLogStep);
  step = std::clamp(step, -kMaxLogStep, kMaxLogStep);
  double hn = across_boundary(s, h, std::clamp(h * std::exp(step), h_floor, kMaxFilm_m));
  if (bracketed && !(hn > lo && hn < hi)) hn = std::sqrt(lo * hi);
  if (bracketed && hi - lo <= kBracketClosed * hi) {
    // The bracket closed on a jump of the load: the detachment limit (ring_tables.hpp,
    // ψ = ψ_det; the section's kDetachmentLimit). Every load between the two sides has
    // this film; the outputs are taken on the attached side, its pressure scaled to carry
    // the target (as the section does).
    limit_[i] = 1;
    last_[i] = lo_eval_[i];  // the attached side's evaluation, not the last (detached) one
    last_h_[i] = lo;
    h_[i] = lo;
    return LocalStep::kConverged;
  }
  h_[i] = hn;  // the film if the iterations end here
  return LocalStep::kNext;
}

bool RingEstimator::finish_local(int i, LocalStep r) noexcept {
  if (r == LocalStep::kConverged) return true;
  if (r == LocalStep::kAsperity) return solve_asperity(i);
  return false;  // kStopped, or kNext after the last iteration: h_[i] is the last iterate
}

// Full boundary: F_a(h) = target on (0, σ], F_a falling.
bool RingEstimator::solve_asperity(int i) noexcept {
  const RingTablesView& t = m_.tables_;
  const NodeConditions& c = cond_[i];
  const double sigma = t.sigma_m;
  const double target = target_[i];
  const double tol = m_.settings_.tolerance * target;
  double h = sigma;
  double lo = -1.0, hi = sigma;
  // The section at h ≤ σ is the asperity load alone (x₁ = 1): kept as the node's evaluation,
  // so that the coupling and the outputs move it, not the attached film's at h_floor.
  for (int it = 0; it < m_.settings_.max_local_iterations; ++it) {
    last_[i] = reduced_section(t, c, h);
    last_h_[i] = h;
    const ReducedSection& s = last_[i];
    ++evaluations_;
    const double r = s.load_asperity_N_per_m - target;
    const double slope = s.d_asperity_d_h;
    k_[i] = -slope;
    h_[i] = h;
    if (std::abs(r) <= tol) return true;
    if (r > 0.0) {
      lo = h;
    } else {
      hi = h;
    }
    double step = (slope < 0.0 && std::isfinite(slope)) ? -r / (h * slope)
                                                        : (r > 0.0 ? kMaxLogStep : -kMaxLogStep);
    step = std::clamp(step, -kMaxLogStep, kMaxLogStep);
    double hn = h * std::exp(step);
    if (lo > 0.0 && !(hn > lo && hn < hi)) hn = std::sqrt(lo * hi);
    if (lo < 0.0 && !(hn < hi)) hn = 0.5 * (h + hi);
    h = hn;
  }
  h_[i] = h;
  return false;
}

// Step (a) for every node, from the evaluations at start_node()'s films, in rounds: every
// unfinished node's evaluation together (reduced_sections), then every one's Newton update. A
// node's next film depends on its own evaluation only, so the evaluations of a round are
// independent and overlap in the pipeline, where a node's iterations one after the other are a
// chain of dependent evaluations (each node's sequence of films is the one it would take alone).
bool RingEstimator::solve_locals() noexcept {
  const RingTablesView& t = m_.tables_;
  bool all = true;
  int active = 0;
  for (int i = 0; i < n_; ++i) {
    const LocalStep r = local_update(i);
    if (r == LocalStep::kNext) {
      active_[active++] = i;
    } else {
      all = finish_local(i, r) && all;
    }
  }
  for (int it = 1; it < m_.settings_.max_local_iterations && active > 0; ++it) {
    for (int j = 0; j < active; ++j) last_h_[active_[j]] = h_[active_[j]];
    reduced_sections(t, cond_, h_, last_, std::span<const int>(active_.data(), active));
    int kept = 0;
    for (int j = 0; j < active; ++j) {
      const int i = active_[j];
      const LocalStep r = local_update(i);
      if (r == LocalStep::kNext) {
        active_[kept++] = i;
      } else {
        all = finish_local(i, r) && all;
      }
    }
    active = kept;
  }
  return all && active == 0;  // still active: the iteration limit, h_[i] the last iterate
}

EstimatorStatus RingEstimator::step(const RingEstimatorInputs& in) noexcept {
  const RingEstimatorGeometry& geo = m_.geo_;
  const RingTablesView& t = m_.tables_;
  const RingEstimatorSettings& set = m_.settings_;
  const std::size_t n = static_cast<std::size_t>(n_);
  // Inputs (nothing advances on a bad one).
  bool ok = m_.ok() && std::isfinite(in.time_step_s) && in.time_step_s > 0.0 &&
            in.time_step_s <= 0.1 && std::isfinite(in.crank_deg) && std::isfinite(in.speed_rpm) &&
            in.speed_rpm >= 0.0 && finite_positive(in.cylinder_pressure_Pa) &&
            finite_positive(in.back_pressure_Pa) && in.film_temperature_K.size() == n &&
            (in.bore_temperature_K.empty() ||
             in.bore_temperature_K.size() == n * static_cast<std::size_t>(m_cells_)) &&
            (in.supplied_film_m.empty() || in.supplied_film_m.size() == n);
  for (std::size_t i = 0; ok && i < n; ++i) ok = finite_positive(in.film_temperature_K[i]);
  if (!in.bore_temperature_K.empty()) {  // only the rows refreshed this step are read
    const int rows = std::min(set.evaporation_rows_per_step, m_cells_);
    for (int r = 0; ok && r < rows; ++r) {
      const int k = (rate_row_ + r) % m_cells_;
      for (std::size_t i = 0; ok && i < n; ++i) {
        ok = finite_positive(in.bore_temperature_K[i * static_cast<std::size_t>(m_cells_) + k]);
      }
    }
  }
  for (std::size_t i = 0; ok && i < in.supplied_film_m.size(); ++i) {
    ok = in.supplied_film_m[i] >= 0.0;  // +inf: flooded; NaN fails
  }
  if (!ok) return EstimatorStatus::kInvalidInput;

  const double dt = in.time_step_s;
  bool out_of_range = false, all_converged = true;
  evaluations_ = 0;
  coupling_its_ = 0;

  // 1. Kinematics and loads (eq. 16).
  const PistonMotion pm = piston_motion(geo.crank, in.crank_deg, rpm_to_rad_per_s(in.speed_rpm));
  const double v = pm.velocity_m_per_s;
  const double z = geo.top_ring_tdc_z_m + pm.position_m;
  v_ = v;
  const double gauge = std::max(in.cylinder_pressure_Pa - geo.ambient_pressure_Pa, 0.0);
  const double back = std::max(in.back_pressure_Pa - geo.ambient_pressure_Pa, 0.0);
  const double b = geo.ring_width_m;
  const double f_r = (back + geo.elastic_pressure_Pa) * b;
  f_r_ = f_r;

  // 2. Bore film: the ring moves (deposition down, pick-up up); evaporation rates.
  if (!in.bore_temperature_K.empty()) refresh_rates(in.bore_temperature_K);
  move_ring(z);

  // Node conditions.
  for (int i = 0; i < n_; ++i) {
    NodeConditions& c = cond_[i];
    // The viscosity table is a function of the temperature alone: looked up again only when
    // the node's film temperature changed (the thermal model updates far less often).
    if (in.film_temperature_K[i] != visc_T_[i]) {
      const TableValue mu = sample_uniform(t.viscosity, in.film_temperature_K[i]);
      visc_T_[i] = in.film_temperature_K[i];
      visc_mu_[i] = mu.value;
      visc_oor_[i] = mu.out_of_range ? 1 : 0;
    }
    out_of_range = out_of_range || visc_oor_[i] != 0;
    c.ring_velocity_m_per_s = v;
    c.viscosity_Pa_s = visc_mu_[i];
    c.pressure_top_Pa = gauge;
    double supply = 0.0;
    if (v < 0.0) {  // upstroke: the bore film ahead of the top edge is the supply (§4.3.2)
      supply = in.supplied_film_m.empty() ? cell_supply(i) : in.supplied_film_m[i];
      supply = std::max(supply, 1e-12);  // a dry bore means starvation, not flooding
    }
    c.supplied_film_m = supply;
    supply_[i] = supply;
    d_[i] = distortion(i, z + 0.5 * b);
  }

  // 3. Films. First step: each node by its own load balance without squeeze.
  if (steps_done_ == 0) {
    for (int i = 0; i < n_; ++i) {
      cond_[i].time_step_s = 0.0;
      cond_[i].squeeze_rate_m_per_s = 0.0;
      target_[i] = f_r;
      start_node(i, 2.0 * t.sigma_m);
    }
    reduced_sections(t, cond_, last_h_, last_, all_nodes_);
    (void)solve_locals();
    for (int i = 0; i < n_; ++i) h_prev_[i] = h_[i];
  }
  for (int i = 0; i < n_; ++i) {
    cond_[i].time_step_s = dt;
    cond_[i].previous_h_min_m = h_prev_[i];
    h_pred_[i] = predicted_film_m(h_prev_[i], h_older_[i], h_oldest_[i], steps_done_);
  }
  // (a) local balances with the ring's elastic reaction of the last step frozen (0 on the first
  // step): the load each node carried at the end of it, F_L − F_R = S(h_prev − d) + G, which is
  // S(h_prev − d) within the coupling tolerance. Not S(h_prev − d) of the local films alone: on
  // the ring's stiff bending modes (eigenvalues ~250× the film stiffness of a node, 91 nodes)
  // any film error there — the CG's inexactness, the squeeze's memory of h_prev — returns as a
  // reaction ~250× larger the next step, so every other step needed a coupled iteration (0.47
  // per step over the benchmark's cycle); the carried load is fed back unchanged, and the
  // coupled residual grows only with the films' drift and the local solves' residuals (0.30
  // per step with the face tree in double, 0.36 in single precision, ring_tables.cpp). It has
  // no restoring term of its own: the coupled iterations keep |G| within the tolerance
  // (max_coupling_iterations ≥ 1), so R stays within it of S(h_prev − d).
  // Every node's first evaluation (at its predicted film) in one pass, then the solves from
  // them in rounds (solve_locals): the independent evaluations together overlap in the
  // pipeline better than with a Newton's branches between them (bench: the one pass took the
  // uncoupled median 10.71 → 10.55 µs; the rounds the coupled p99 / p99.9 77 / 95 → 68 / 85
  // µs, with the same films and evaluation counts), and better still phase by phase
  // (reduced_sections; the pass ~7.5 → ~6.2 µs, rdtsc, non-band steps).
  for (int i = 0; i < n_; ++i) {
    start_node(i, h_pred_[i]);
    target_[i] = set.coupled ? std::max(f_r + reaction_[i], 1e-3 * std::max(f_r, 1.0)) : f_r;
  }
  reduced_sections(t, cond_, last_h_, last_, all_nodes_);
  all_converged = solve_locals() && all_converged;
  // (b) coupled Newton on G(h) = F_L(h) − F_R − S(h − d) = 0, globalised: a step is taken
  // only if it lowers the merit max|G_i|/F_R (halved up to 4 times) — the load curve has a
  // kink at ḣ = 0 (the squeeze film carries on approach only), where a Newton step from the
  // approach side overshoots into separation.
  residual_ = 0.0;
  if (set.coupled) {
    const double scale = std::max(f_r, 1.0);
    const double sigma = t.sigma_m;
    // F_L, stiffness and G at the films `hh` (into f_l_, k_, r_); returns the merit. The
    // elastic reaction y_ = S(hh − d) is formed here (`form_y`: N² in double) or set by the
    // caller.
    auto evaluate = [&](const Eigen::VectorXd& hh, bool form_y) noexcept {
      // The node's last evaluation (every node is evaluated in (a) this step, so it is this
      // step's): its loads moved along their tangents within its linear band (in_linear_band:
      // the film and output gates), else a new evaluation at the trial film (the nodes that need
      // one listed in active_, evaluated together). A node held at its detachment limit keeps
      // the attached side's evaluation (its film is pinned; any load in the jump is an
      // equilibrium): a trial a hair thicker would evaluate the detached side.
      int fresh = 0;
      for (int i = 0; i < n_; ++i) {
        if (limit_[i] == 0 && !in_linear_band(last_[i], hh[i], last_h_[i], sigma)) {
          active_[fresh++] = i;
          last_h_[i] = hh[i];
        }
      }
      reduced_sections(t, cond_, std::span<const double>(hh.data(), n), last_,
                       std::span<const int>(active_.data(), fresh));
      evaluations_ += fresh;
      for (int i = 0; i < n_; ++i) {
        f_l_[i] = extrapolated_load(last_[i], hh[i] - last_h_[i]);
        k_[i] = std::max(-last_[i].d_load_d_h, kStiffnessFloor * scale / hh[i]);
      }
      if (form_y) {
        for (int i = 0; i < n_; ++i) tmp_[i] = hh[i] - d_[i];
        y_.noalias() = m_.stiff_ * tmp_;
      }
      double merit = 0.0;
      for (int i = 0; i < n_; ++i) {
        r_[i] = f_l_[i] - f_r - y_[i];
        if (limit_[i] != 0) {  // at the detachment limit: any load in the jump, film pinned
          r_[i] = 0.0;
          k_[i] = kPinnedStiffness * scale / hh[i];
          continue;
        }
        merit = std::max(merit, std::abs(r_[i]) / scale);
      }
      return merit;
    };
    for (int i = 0; i < n_; ++i) x_[i] = h_[i];
    double merit = evaluate(x_, true);
    bool coupled_ok = merit <= set.coupling_tolerance;
    for (int it = 0; it < set.max_coupling_iterations && !coupled_ok; ++it) {
      ++coupling_its_;
      double k_mean = 0.0;
      for (int i = 0; i < n_; ++i) k_mean += (limit_[i] != 0 ? 0.0 : k_[i]) / n_;
      k_mean = std::max(k_mean, kStiffnessFloor * scale / x_.mean());
      // (K + S) δ = G by preconditioned CG, M⁻¹ = V diag(1/(k̄ + s_n)) Vᵀ, in single
      // precision: the CG only chooses the direction (two iterations leave it inexact at
      // ~10⁻² anyway), the line search below judges it on the merit in double (its trial
      // reactions moved by the CG's Sδ, below), and its N² products cost 0.53 µs each
      // instead of 0.90 (91 nodes, this host).
      const float k_mean_f = static_cast<float>(k_mean);
      for (int i = 0; i < n_; ++i) kf_[i] = static_cast<float>(k_[i]);
      auto precondition = [&](const Eigen::VectorXf& src, Eigen::VectorXf& dst) noexcept {
        qf_.noalias() = m_.modes_f_.transpose() * src;
        for (int j = 0; j < n_; ++j) qf_[j] /= (k_mean_f + m_.mode_k_f_[j]);
        dst.noalias() = m_.modes_f_ * qf_;
      };
      dhf_.setZero();
      sdhf_.setZero();
      for (int i = 0; i < n_; ++i) zf_[i] = static_cast<float>(r_[i]);  // CG residual
      precondition(zf_, pf_);
      float rz = zf_.dot(pf_);
      const float r0_sq = zf_.squaredNorm();
      yf_ = pf_;  // search direction
      for (int cg = 0; cg < set.cg_iterations; ++cg) {
        syf_.noalias() = m_.stiff_f_ * yf_;
        tf_ = syf_ + kf_.cwiseProduct(yf_);
        const float pap = yf_.dot(tf_);
        if (!(pap > 0.0f) || !std::isfinite(pap)) break;
        const float a = rz / pap;
        dhf_ += a * yf_;
        sdhf_ += a * syf_;  // S δ alongside δ: the trials' reactions without an N² product
        if (cg + 1 == set.cg_iterations) break;
        zf_ -= a * tf_;
        // Solved to the accuracy two iterations give (~10⁻²) already: the preconditioner is
        // exact for a uniform film stiffness, and a near-uniform ring needs no second one.
        if (zf_.squaredNorm() <= kCgResidual * kCgResidual * r0_sq) break;
        precondition(zf_, pf_);
        const float rz_new = zf_.dot(pf_);
        yf_ = pf_ + (rz_new / rz) * yf_;
        rz = rz_new;
      }
      for (int i = 0; i < n_; ++i) dh_[i] = static_cast<double>(dhf_[i]);
      // The trials' elastic reactions S(x + αδ − d) = y(x) + α Sδ: Sδ from the CG's own products
      // in single precision, one N² product in double less per trial. Their rounding scales
      // with Σ|S_ij||δ_j| (S has no stiffness on a rigid δ); measured over the bench's cycle
      // (965 coupled steps) y is within 4·10⁻⁹ F_R of S(x − d) at the end of the coupling
      // (mean 3·10⁻¹¹), against the 10⁻⁴ tolerance. Each step's first merit is formed in full;
      // the carried reaction y + r = F_L − F_R of a free node does not depend on y, and the
      // nodes at a detachment limit (which carry y itself) get their rows formed in double
      // after the coupling.
      y_x_ = y_;
      // A film at most halves or doubles per iteration; a film above σ does not jump it
      // (at most half way there) — the local solve has chosen the branch.
      double alpha = 1.0;
      for (int i = 0; i < n_; ++i) {
        const double st = dh_[i];
        const double h = x_[i];
        if (st < -0.5 * h) alpha = std::min(alpha, 0.5 * h / -st);
        if (st > h) alpha = std::min(alpha, h / st);
        if (h > sigma && st < 0.0 && h + st < sigma + 0.5 * (h - sigma)) {
          alpha = std::min(alpha, 0.5 * (h - sigma) / -st);
        }
      }
      if (!std::isfinite(alpha) || !dh_.allFinite()) break;  // the state is still x_'s
      bool moved = false;
      for (int ls = 0; ls < 5 && !moved; ++ls, alpha *= 0.5) {
        q_ = x_ + alpha * dh_;
        y_ = y_x_ + alpha * sdhf_.cast<double>();
        const double m_try = evaluate(q_, false);
        if (m_try < merit) {
          x_ = q_;
          merit = m_try;
          moved = true;
        }
      }
      if (!moved) {  // restore the state of x_ in f_l_, k_, y_, r_
        y_ = y_x_;
        merit = evaluate(x_, false);
        break;
      }
      coupled_ok = merit <= set.coupling_tolerance;
    }
    residual_ = merit;
    if (coupling_its_ > 0) {  // the rows the limit nodes carry and output, formed in double
      for (int i = 0; i < n_; ++i) tmp_[i] = x_[i] - d_[i];
      for (int i = 0; i < n_; ++i) {
        if (limit_[i] != 0) y_[i] = m_.stiff_.col(i).dot(tmp_);  // S symmetric: row = column
      }
    }
    for (int i = 0; i < n_; ++i) h_[i] = x_[i];
    all_converged = all_converged && coupled_ok;
  }

  // 4. Outputs at the films: loads, friction, regime, wear; deposition for the next move.
  const double u = std::abs(v);
  const double z_top = geo.bore_z_top_m;
  const double thr = t.regime_share;
  total_power_ = 0.0;
  const double arc_m = kTwoPi * 0.5 * geo.bore_m / n_;  // bore circumference per node
  for (int i = 0; i < n_; ++i) {
    // At the detachment limit the outputs are the attached side's evaluation (local_update), its
    // hydrodynamic load scaled below to carry the target, as the section does.
    ReducedSection s = limit_[i] != 0 ? last_[i]
                       : in_linear_band(last_[i], h_[i], last_h_[i], t.sigma_m)
                           ? extrapolated(last_[i], h_[i] - last_h_[i])
                           : reduced_section(t, cond_[i], h_[i]);
    if (limit_[i] != 0 && s.load_hydro_N_per_m > 0.0) {
      const double want = (set.coupled ? f_r + y_[i] : f_r) - s.load_asperity_N_per_m;
      s.load_hydro_N_per_m = std::clamp(want, 0.0, s.load_hydro_N_per_m);
    }
    out_of_range = out_of_range || s.out_of_range;
    f_hyd_[i] = s.load_hydro_N_per_m;
    f_asp_[i] = s.load_asperity_N_per_m;
    fric_[i] = s.friction_viscous_N_per_m + t.boundary_friction * s.load_asperity_N_per_m;
    power_[i] = fric_[i] * u;
    total_power_ += power_[i] * arc_m;
    film_left_[i] = s.film_left_m;
    x1_[i] = s.x1_over_b;
    // Regime (§3.4), as the section classifies it.
    const double total = s.load_hydro_N_per_m + s.load_asperity_N_per_m;
    const bool film = s.x1_over_b < kAttachedLimit && h_[i] > t.sigma_m;
    const bool starved = s.x1_over_b > kStarvedLimit;
    const double share_a = total > 0.0 ? s.load_asperity_N_per_m / total : 0.0;
    const double share_h = total > 0.0 ? s.load_hydro_N_per_m / total : 0.0;
    if (!film || (total > 0.0 && share_h < thr)) {
      regime_[i] = Regime::kFullBoundary;
    } else if (share_a < thr) {
      regime_[i] =
          starved ? Regime::kPartiallyFloodedHydrodynamic : Regime::kFullyFloodedHydrodynamic;
    } else {
      regime_[i] = starved ? Regime::kPartiallyFloodedMixed : Regime::kFullyFloodedMixed;
    }
    // Archard, eq. (1), on the asperity load: bore volume per unit circumference spread over
    // the cells under the face [z, z + b]; ring face depth = volume / b.
    // No asperity load: no wear (eq. 1 gives exactly 0; the bookings are skipped).
    wear_rate_[i] = 0.0;
    if (s.load_asperity_N_per_m != 0.0) {
      wear_rate_[i] = archard_volume_rate_m2_per_s(geo.bore_wear, s.load_asperity_N_per_m, u);
      const double vol = wear_rate_[i] * dt;
      const int k_lo = std::max(0, static_cast<int>((z - z_top) / dz_) - 1);
      const int k_hi = std::min(m_cells_ - 1, static_cast<int>((z + b - z_top) / dz_) + 1);
      for (int k = k_lo; k <= k_hi; ++k) {
        const double c0 = z_top + k * dz_;
        const double overlap = std::max(0.0, std::min(c0 + dz_, z + b) - std::max(c0, z));
        bore_wear_[static_cast<std::size_t>(i) * m_cells_ + k] += vol / b * overlap / dz_;
      }
      ring_wear_[i] +=
          archard_volume_rate_m2_per_s(geo.ring_wear, s.load_asperity_N_per_m, u) * dt / b;
    }
    deposit_[i] = v > 0.0 ? film_left_[i] : 0.0;  // left only behind a descending ring
  }
  for (int i = 0; i < n_; ++i) {
    h_oldest_[i] = h_older_[i];
    h_older_[i] = h_prev_[i];
    h_prev_[i] = h_[i];
    reaction_[i] = set.coupled ? y_[i] + r_[i] : 0.0;  // F_L − F_R carried: see (a)
  }
  ++steps_done_;
  time_s_ += dt;
  if (!all_converged) return EstimatorStatus::kNotConverged;
  return out_of_range ? EstimatorStatus::kOutOfTableRange : EstimatorStatus::kOk;
}

}  // namespace ringguard::models
