// Online sapphire thermal risk: see sapphire_risk.hpp.
#include "ringguard/models/sapphire_risk.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace ringguard::models {
namespace {

// y (+)= A x for a column-major rows × cols matrix. Register-blocked: 8 rows at a time are
// accumulated in a fixed-size Eigen vector (explicit SIMD) over all columns, then the
// remaining rows one by one. No temporaries on any path — Eigen's general matrix–vector
// kernel may take a scratch buffer for its right-hand side — and a fixed summation order,
// so results are bit-reproducible. Measured within ≈ 20 % of that kernel at 282 × 160.
void mat_vec(std::span<const double> a, std::size_t rows, std::span<const double> x, double* y,
             bool accumulate) noexcept {
  constexpr std::size_t kBlock = 8;
  using Block = Eigen::Matrix<double, static_cast<int>(kBlock), 1>;
  std::size_t i0 = 0;
  for (; i0 + kBlock <= rows; i0 += kBlock) {
    Block acc = Block::Zero();
    for (std::size_t j = 0; j < x.size(); ++j) {
      acc += x[j] * Eigen::Map<const Block>(a.data() + j * rows + i0);
    }
    Eigen::Map<Block> out(y + i0);
    if (accumulate) {
      out += acc;
    } else {
      out = acc;
    }
  }
  for (std::size_t i = i0; i < rows; ++i) {
    double sum = 0.0;
    for (std::size_t j = 0; j < x.size(); ++j) sum += a[j * rows + i] * x[j];
    y[i] = accumulate ? y[i] + sum : sum;
  }
}

// y += Σ_{j0 ≤ j < j1} x_j A(:, j): columns [j0, j1) of mat_vec, carrying the running sums
// in y. Started from y = 0 and run over consecutive column ranges it performs mat_vec's
// additions in mat_vec's order (8-row blocks, then single rows, j ascending), so the result
// is bit-identical to mat_vec(…, accumulate = false): the phased step (sapphire_risk.hpp)
// equals step() exactly.
void mat_vec_columns(std::span<const double> a, std::size_t rows, std::span<const double> x,
                     std::size_t j0, std::size_t j1, double* y) noexcept {
  constexpr std::size_t kBlock = 8;
  using Block = Eigen::Matrix<double, static_cast<int>(kBlock), 1>;
  std::size_t i0 = 0;
  for (; i0 + kBlock <= rows; i0 += kBlock) {
    Eigen::Map<Block> out(y + i0);
    Block acc = out;
    for (std::size_t j = j0; j < j1; ++j) {
      acc += x[j] * Eigen::Map<const Block>(a.data() + j * rows + i0);
    }
    out = acc;
  }
  for (std::size_t i = i0; i < rows; ++i) {
    double sum = y[i];
    for (std::size_t j = j0; j < j1; ++j) sum += a[j * rows + i] * x[j];
    y[i] = sum;
  }
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool all_finite(std::span<const double> v) noexcept {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

bool increasing(std::span<const double> v) noexcept {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1])) return false;
  }
  return true;
}

bool indices_in(std::span<const int> idx, int n) noexcept {
  return std::all_of(idx.begin(), idx.end(), [n](int i) { return i >= 0 && i < n; });
}

std::size_t sz(int n) noexcept { return static_cast<std::size_t>(n); }

// Linear interpolation on a uniform grid x0 + i·dx; linear extrapolation with the end
// segment outside, in_range cleared there (and for NaN).
double uniform_table(double x0, double dx, std::span<const double> table, double x,
                     bool& in_range) noexcept {
  const double s = (x - x0) / dx;
  const auto last = static_cast<double>(table.size() - 1);
  if (!(s >= 0.0 && s <= last)) in_range = false;
  double i_d = std::floor(s);
  if (!(i_d >= 0.0)) i_d = 0.0;  // also NaN
  if (i_d > last - 1.0) i_d = last - 1.0;
  const auto i = static_cast<std::size_t>(i_d);
  return table[i] + (s - i_d) * (table[i + 1] - table[i]);
}

}  // namespace

const char* to_string(SapphireStatus s) noexcept {
  switch (s) {
    case SapphireStatus::kOk:
      return "ok";
    case SapphireStatus::kInvalidView:
      return "invalid_view";
    case SapphireStatus::kSizeMismatch:
      return "size_mismatch";
    case SapphireStatus::kNonFiniteInput:
      return "non_finite_input";
    case SapphireStatus::kNoMeasurement:
      return "no_measurement";
    case SapphireStatus::kOutOfTableRange:
      return "out_of_table_range";
    case SapphireStatus::kNonFiniteState:
      return "non_finite_state";
  }
  return "unknown";
}

const char* to_string(RiskCriterion c) noexcept {
  switch (c) {
    case RiskCriterion::kSurfaceTemperature:
      return "surface_temperature";
    case RiskCriterion::kThermalStress:
      return "thermal_stress";
    case RiskCriterion::kWallTemperatureDifference:
      return "wall_temperature_difference";
    case RiskCriterion::kHeatingRate:
      return "heating_rate";
    case RiskCriterion::kNone:
      return "none";
  }
  return "unknown";
}

SapphireStatus validate(const SapphireRomView& v) noexcept {
  const auto bad = SapphireStatus::kInvalidView;
  if (v.order < 1 || v.zone_count < 1 || v.node_count < 1 || v.camera_count < 0 ||
      v.stress_point_count < 0) {
    return bad;
  }
  if (!std::isfinite(v.step_s) || v.step_s <= 0.0 || !std::isfinite(v.reference_temp_K) ||
      v.reference_temp_K <= 0.0) {
    return bad;
  }
  const std::size_t r = sz(v.order), n_in = sz(v.zone_count + kSapphireAmbientInputs);
  const std::size_t n_node = sz(v.node_count), n_cam = sz(v.camera_count);
  const std::size_t n_st = 3 * sz(v.stress_point_count);
  if (v.transition.size() != r * r || v.input.size() != r * n_in || v.uniform_coords.size() != r ||
      v.node_output.size() != n_node * r || v.node_fe_index.size() != n_node ||
      v.camera_output.size() != n_cam * r || v.kalman_gain.size() != r * n_cam ||
      v.stress_output.size() != n_st * r || v.stress_offset_Pa.size() != n_st ||
      v.stress_corr_row_begin.size() != n_st + 1 ||
      v.stress_corr_node.size() != v.stress_corr_Pa_per_K.size() ||
      v.stress_temperature_node.size() != sz(v.stress_point_count)) {
    return bad;
  }
  if (v.surface_nodes.empty() || !indices_in(v.surface_nodes, v.node_count) ||
      v.wall_inner_nodes.size() != v.wall_outer_nodes.size() ||
      !indices_in(v.wall_inner_nodes, v.node_count) ||
      !indices_in(v.wall_outer_nodes, v.node_count) ||
      !indices_in(v.stress_corr_node, v.node_count) ||
      !indices_in(v.stress_temperature_node, v.node_count)) {
    return bad;
  }
  if (v.stress_corr_row_begin.front() != 0 ||
      static_cast<std::size_t>(v.stress_corr_row_begin.back()) != v.stress_corr_node.size()) {
    return bad;
  }
  for (std::size_t i = 1; i < v.stress_corr_row_begin.size(); ++i) {
    if (v.stress_corr_row_begin[i] < v.stress_corr_row_begin[i - 1]) return bad;
  }
  for (const auto m :
       {v.transition, v.input, v.uniform_coords, v.node_output, v.camera_output, v.kalman_gain,
        v.stress_output, v.stress_offset_Pa, v.stress_corr_Pa_per_K}) {
    if (!all_finite(m)) return bad;
  }
  if (!std::isfinite(v.transform_t0_K) || !std::isfinite(v.transform_dt_K) ||
      v.transform_dt_K <= 0.0 || v.transform_V_K.size() < 2 || !all_finite(v.transform_V_K) ||
      !increasing(v.transform_V_K) || !std::isfinite(v.inverse_v0_K) ||
      !std::isfinite(v.inverse_dv_K) || v.inverse_dv_K <= 0.0 || v.inverse_T_K.size() < 2 ||
      !all_finite(v.inverse_T_K) || !increasing(v.inverse_T_K)) {
    return bad;
  }
  for (double a : v.ambient_K) {
    if (!std::isfinite(a) || a <= 0.0) return bad;
  }
  for (double w : v.film_wall_K) {
    if (!std::isfinite(w) || w < 0.0) return bad;
  }
  const SapphireRiskLimits& l = v.limits;
  if (!std::isfinite(l.surface_temp_limit_K) || !std::isfinite(l.temp_ratio_base_K) ||
      !(l.surface_temp_limit_K > l.temp_ratio_base_K) || !std::isfinite(l.wall_dT_limit_K) ||
      l.wall_dT_limit_K <= 0.0 || !std::isfinite(l.heating_rate_limit_K_per_s) ||
      l.heating_rate_limit_K_per_s <= 0.0 || !std::isfinite(l.heating_rate_window_s) ||
      l.heating_rate_window_s <= 0.0 || !std::isfinite(l.safety_factor) || l.safety_factor < 1.0) {
    return bad;
  }
  if (l.strength_temps_K.size() < 2 || l.strength_Pa.size() != l.strength_temps_K.size() ||
      !all_finite(l.strength_temps_K) || !increasing(l.strength_temps_K) ||
      !all_finite(l.strength_Pa) ||
      !std::all_of(l.strength_Pa.begin(), l.strength_Pa.end(), [](double s) { return s > 0.0; })) {
    return bad;
  }
  return SapphireStatus::kOk;
}

SapphireRiskModel::SapphireRiskModel(const SapphireRomView& view)
    : view_(view), status_(validate(view)) {
  risk_.index = kInf;
  if (status_ != SapphireStatus::kOk) return;
  const std::size_t r = sz(view_.order);
  z_.assign(r, 0.0);
  z_next_.assign(r, 0.0);
  u_.assign(sz(view_.zone_count + kSapphireAmbientInputs), 0.0);
  node_v_.assign(sz(view_.node_count), 0.0);
  node_t_.assign(sz(view_.node_count), kNaN);
  cam_t_.assign(sz(view_.camera_count), kNaN);
  stress_.assign(3 * sz(view_.stress_point_count), kNaN);
  sigma1_.assign(sz(view_.stress_point_count), kNaN);
  history_.assign(view_.surface_nodes.size(), 0.0);
  rate_.assign(view_.surface_nodes.size(), 0.0);
  phase_z_.assign(r, 0.0);
  phase_bu_.assign(r, 0.0);
  phase_node_v_.assign(sz(view_.node_count), 0.0);
  phase_node_t_.assign(sz(view_.node_count), 0.0);
  phase_sigma1_.assign(sz(view_.stress_point_count), 0.0);
  phase_cam_v_.assign(sz(view_.camera_count), 0.0);
  phase_stress_.assign(3 * sz(view_.stress_point_count), 0.0);
  phase_u_.assign(u_.size(), 0.0);
  corr_z_.assign(r, 0.0);
  corr_v_.assign(view_.surface_nodes.size(), 0.0);
  // Scratch: the camera zone means of V, the innovations, the pre-correction temperatures.
  innovation_.assign(2 * sz(view_.camera_count) + sz(view_.node_count), 0.0);
  // Exponentially weighted history L⁺ = L + β (T − L), β = 1 − e^(−Δt/τ); on a ramp of
  // slope R, T − L settles at (1 − β) R Δt / β, hence the rate gain β/((1 − β) Δt).
  history_beta_ = -std::expm1(-view_.step_s / view_.limits.heating_rate_window_s);
  rate_gain_per_s_ = history_beta_ / ((1.0 - history_beta_) * view_.step_s);
  const std::array<double, kSapphireAmbientInputs> ambient = view_.ambient_K;
  (void)set_ambient(ambient);
  (void)reset(view_.reference_temp_K);
}

double SapphireRiskModel::to_v(double temp_K, bool& in_range) const noexcept {
  return uniform_table(view_.transform_t0_K, view_.transform_dt_K, view_.transform_V_K, temp_K,
                       in_range);
}

double SapphireRiskModel::to_t(double v_K, bool& in_range) const noexcept {
  return uniform_table(view_.inverse_v0_K, view_.inverse_dv_K, view_.inverse_T_K, v_K, in_range);
}

double SapphireRiskModel::dv_dt(double temp_K) const noexcept {
  const auto& t = view_.transform_V_K;
  double s = std::floor((temp_K - view_.transform_t0_K) / view_.transform_dt_K);
  if (!(s >= 0.0)) s = 0.0;
  const auto last = static_cast<double>(t.size() - 2);
  if (s > last) s = last;
  const auto i = static_cast<std::size_t>(s);
  return (t[i + 1] - t[i]) / view_.transform_dt_K;
}

double SapphireRiskModel::strength_Pa(double temp_K, bool& in_range) const noexcept {
  const auto& tt = view_.limits.strength_temps_K;
  const auto& ss = view_.limits.strength_Pa;
  if (!(temp_K >= tt.front())) {
    in_range = false;
    return ss.front();
  }
  if (temp_K > tt.back()) {
    in_range = false;
    return ss.back();
  }
  std::size_t i = 0;
  while (i + 2 < tt.size() && temp_K > tt[i + 1]) ++i;
  const double w = (temp_K - tt[i]) / (tt[i + 1] - tt[i]);
  return ss[i] + w * (ss[i + 1] - ss[i]);
}

SapphireStatus SapphireRiskModel::reset(double temp_K) noexcept {
  if (status_ != SapphireStatus::kOk) return status_;
  if (!std::isfinite(temp_K) || temp_K <= 0.0) return SapphireStatus::kNonFiniteInput;
  bool in_range = true;
  const double dv = to_v(temp_K, in_range) - view_.reference_temp_K;
  for (std::size_t j = 0; j < z_.size(); ++j) z_[j] = dv * view_.uniform_coords[j];
  in_range = update_outputs() && in_range;
  for (std::size_t i = 0; i < history_.size(); ++i) {
    history_[i] = node_t_[sz(view_.surface_nodes[i])];
    rate_[i] = 0.0;
  }
  return update_risk(in_range) ? SapphireStatus::kOk : SapphireStatus::kOutOfTableRange;
}

SapphireStatus SapphireRiskModel::set_state(std::span<const double> state) noexcept {
  if (status_ != SapphireStatus::kOk) return status_;
  if (state.size() != z_.size()) return SapphireStatus::kSizeMismatch;
  for (double x : state) {
    if (!std::isfinite(x)) return SapphireStatus::kNonFiniteInput;
  }
  for (std::size_t j = 0; j < z_.size(); ++j) z_[j] = state[j];
  const bool in_range = update_outputs();
  for (std::size_t i = 0; i < history_.size(); ++i) {
    history_[i] = node_t_[sz(view_.surface_nodes[i])];
    rate_[i] = 0.0;
  }
  return update_risk(in_range) ? SapphireStatus::kOk : SapphireStatus::kOutOfTableRange;
}

SapphireStatus SapphireRiskModel::set_ambient(std::span<const double> ambient_K) noexcept {
  if (status_ != SapphireStatus::kOk) return status_;
  if (ambient_K.size() != sz(kSapphireAmbientInputs)) return SapphireStatus::kSizeMismatch;
  for (double a : ambient_K) {
    if (!std::isfinite(a) || a <= 0.0) return SapphireStatus::kNonFiniteInput;
  }
  bool in_range = true;
  const std::size_t z0 = sz(view_.zone_count);
  for (std::size_t s = 0; s < ambient_K.size(); ++s) {
    const double tw = view_.film_wall_K[s] > 0.0 ? view_.film_wall_K[s] : ambient_K[s];
    u_[z0 + s] = to_v(tw, in_range) + dv_dt(tw) * (ambient_K[s] - tw) - view_.reference_temp_K;
  }
  return in_range ? SapphireStatus::kOk : SapphireStatus::kOutOfTableRange;
}

SapphireStatus SapphireRiskModel::step(std::span<const double> zone_flux_W_per_m2) noexcept {
  if (status_ != SapphireStatus::kOk) return status_;
  if (zone_flux_W_per_m2.size() != sz(view_.zone_count)) return SapphireStatus::kSizeMismatch;
  if (!all_finite(zone_flux_W_per_m2)) return SapphireStatus::kNonFiniteInput;
  std::copy(zone_flux_W_per_m2.begin(), zone_flux_W_per_m2.end(), u_.begin());
  mat_vec(view_.transition, z_.size(), z_, z_next_.data(), false);
  mat_vec(view_.input, z_.size(), u_, z_next_.data(), true);
  if (!all_finite(z_next_)) return SapphireStatus::kNonFiniteState;
  z_.swap(z_next_);
  return finish_step(update_outputs());
}

SapphireStatus SapphireRiskModel::finish_step(bool in_range) noexcept {
  for (std::size_t i = 0; i < history_.size(); ++i) {
    const double t = node_t_[sz(view_.surface_nodes[i])];
    history_[i] += history_beta_ * (t - history_[i]);
    rate_[i] = (t - history_[i]) * rate_gain_per_s_;
  }
  return update_risk(in_range) ? SapphireStatus::kOk : SapphireStatus::kOutOfTableRange;
}

// Phased step. Work segments in order, each done unit range by unit range: first
// matrix–vector products, a unit a column (work: its rows) — the corrected surface-node rows
// (only with a folded correction), A_d z, B_d u (into their own sums, added as step() adds
// them), then the node, camera and stress rows at the new state; then update_outputs' per-row
// work on those products, into phase buffers — the node temperatures (a unit a node, work
// kConvertWork: a table lookup against a multiply–add), and per stress point (a unit) its
// three rows' nonlinearity corrections (work kCorrectionWork per coefficient: a gathered
// multiply–add) and its principal stress. The last phase commits: the node and stress
// outputs copied, the camera temperatures converted, finish_step(). Measured on the optical
// engine's model (order 200, 28 773 correction coefficients, 100 phases): the commit took
// ~20 µs, the corrections ~15 of them, before they were phased; the weights keep the phases
// within ~1 µs of each other.
namespace {
constexpr int kPhaseSegments = 8;
constexpr int kSegNewState = 3;    // the first segment at z⁺ (z⁺ is formed on entering it)
constexpr int kSegNodeTemps = 6;   // node temperatures from the node rows (after segment 3)
constexpr int kSegStressCorr = 7;  // stress corrections (after segments 5 and 6)
constexpr std::size_t kConvertWork = 16;
constexpr std::size_t kCorrectionWork = 6;
}  // namespace

std::size_t SapphireRiskModel::segment_rows(int seg) const noexcept {
  switch (seg) {
    case 0:
      return corr_pending_ ? corr_v_.size() : 0;
    case 1:
    case 2:
      return z_.size();
    case 3:
      return node_v_.size();
    case 4:
      return cam_t_.size();
    case 5:
      return stress_.size();
    case kSegNodeTemps:
      return kConvertWork;
    default:  // per stress point: its coefficients (the mean count) and the principal stress
      return sigma1_.empty()
                 ? 0
                 : kConvertWork + kCorrectionWork * view_.stress_corr_node.size() / sigma1_.size();
  }
}

std::size_t SapphireRiskModel::segment_cols(int seg) const noexcept {
  switch (seg) {
    case 2:
      return u_.size();
    case kSegNodeTemps:
      return node_v_.size();
    case kSegStressCorr:
      return sigma1_.size();
    default:
      return z_.size();
  }
}

SapphireStatus SapphireRiskModel::begin_phased_step(
    std::span<const double> zone_flux_W_per_m2, int phases, std::span<const double> camera_temps_K,
    std::span<const std::uint8_t> camera_valid) noexcept {
  if (status_ != SapphireStatus::kOk) return status_;
  if (zone_flux_W_per_m2.size() != sz(view_.zone_count)) return SapphireStatus::kSizeMismatch;
  if (!all_finite(zone_flux_W_per_m2)) return SapphireStatus::kNonFiniteInput;
  const std::size_t n_cam = sz(view_.camera_count);
  const bool with_camera = !camera_temps_K.empty() || !camera_valid.empty();
  if (with_camera && (camera_temps_K.size() != n_cam || camera_valid.size() != n_cam)) {
    return SapphireStatus::kSizeMismatch;
  }
  // The correction of correct(), on a copy of the state: ν from the current camera outputs.
  corr_pending_ = false;
  corr_status_ = SapphireStatus::kOk;
  if (with_camera) {
    double* nu = innovation_.data() + n_cam;
    bool non_finite = false;
    const int used = form_innovation(camera_temps_K, camera_valid, nu, non_finite);
    if (used == 0) {
      corr_status_ = non_finite ? SapphireStatus::kNonFiniteInput : SapphireStatus::kNoMeasurement;
    } else {
      std::copy(z_.begin(), z_.end(), corr_z_.begin());
      mat_vec(view_.kalman_gain, z_.size(), std::span<const double>(nu, n_cam), corr_z_.data(),
              true);
      if (!all_finite(corr_z_)) {
        corr_status_ = SapphireStatus::kNonFiniteState;
      } else {
        corr_pending_ = true;
        corr_status_ = non_finite ? SapphireStatus::kNonFiniteInput : SapphireStatus::kOk;
      }
    }
  }
  std::fill(corr_v_.begin(), corr_v_.end(), 0.0);
  std::copy(u_.begin(), u_.end(), phase_u_.begin());  // the ambient inputs as of now
  std::copy(zone_flux_W_per_m2.begin(), zone_flux_W_per_m2.end(), phase_u_.begin());
  std::fill(phase_z_.begin(), phase_z_.end(), 0.0);
  std::fill(phase_bu_.begin(), phase_bu_.end(), 0.0);
  std::fill(phase_node_v_.begin(), phase_node_v_.end(), 0.0);
  std::fill(phase_cam_v_.begin(), phase_cam_v_.end(), 0.0);
  std::fill(phase_stress_.begin(), phase_stress_.end(), 0.0);
  phase_in_range_ = true;
  phase_work_total_ = 0;
  for (int seg = 0; seg < kPhaseSegments; ++seg) {
    phase_work_total_ += segment_rows(seg) * segment_cols(seg);
  }
  phases_ = std::max(phases, 1);
  phase_ = 0;
  phase_seg_ = 0;
  phase_col_ = 0;
  phase_work_done_ = 0;
  phase_pending_ = true;
  return SapphireStatus::kOk;
}

bool SapphireRiskModel::advance_phased_step(SapphireStatus& result) noexcept {
  if (!phase_pending_) return false;
  ++phase_;
  const std::size_t target =
      phase_ >= phases_ ? phase_work_total_ : phase_work_total_ * sz(phase_) / sz(phases_);
  while (phase_seg_ < kPhaseSegments && phase_work_done_ < target) {
    const std::size_t rows = segment_rows(phase_seg_);
    const std::size_t cols = segment_cols(phase_seg_);
    if (rows == 0 || phase_col_ >= cols) {
      ++phase_seg_;
      phase_col_ = 0;
      if (phase_seg_ == kSegNewState) {  // the new state z⁺ = A_d z + B_d u, as step() forms it
        for (std::size_t j = 0; j < phase_z_.size(); ++j) phase_z_[j] += phase_bu_[j];
        if (!all_finite(phase_z_)) {  // as step(): nothing changes
          phase_pending_ = false;
          result = SapphireStatus::kNonFiniteState;
          return true;
        }
      }
      continue;
    }
    const std::size_t want = (target - phase_work_done_ + rows - 1) / rows;
    const std::size_t j1 = std::min(cols, phase_col_ + std::max<std::size_t>(want, 1));
    switch (phase_seg_) {
      case 0: {  // corrected V at the surface nodes: their rows of node_output · z_c
        const auto n_rows = sz(view_.node_count);
        for (std::size_t i = 0; i < rows; ++i) {
          const auto k = sz(view_.surface_nodes[i]);
          double sum = corr_v_[i];
          for (std::size_t j = phase_col_; j < j1; ++j) {
            sum += corr_z_[j] * view_.node_output[j * n_rows + k];
          }
          corr_v_[i] = sum;
        }
        break;
      }
      case 1:
        mat_vec_columns(view_.transition, rows, corr_pending_ ? corr_z_ : z_, phase_col_, j1,
                        phase_z_.data());
        break;
      case 2:
        mat_vec_columns(view_.input, rows, phase_u_, phase_col_, j1, phase_bu_.data());
        break;
      case 3:
        mat_vec_columns(view_.node_output, rows, phase_z_, phase_col_, j1, phase_node_v_.data());
        break;
      case 4:
        mat_vec_columns(view_.camera_output, rows, phase_z_, phase_col_, j1, phase_cam_v_.data());
        break;
      case 5:
        mat_vec_columns(view_.stress_output, rows, phase_z_, phase_col_, j1, phase_stress_.data());
        break;
      case kSegNodeTemps:
        for (std::size_t i = phase_col_; i < j1; ++i) {
          phase_node_t_[i] = to_t(view_.reference_temp_K + phase_node_v_[i], phase_in_range_);
        }
        break;
      default:
        correct_stress_rows(phase_node_t_, phase_node_v_, 3 * phase_col_, 3 * j1,
                            phase_stress_.data());
        principal_stresses(phase_stress_, phase_col_, j1, phase_sigma1_.data());
        break;
    }
    phase_work_done_ += (j1 - phase_col_) * rows;
    phase_col_ = j1;
  }
  if (phase_ < phases_) return false;
  // Last phase: commit. The products are complete (the segments ran to their ends).
  while (phase_seg_ < kSegNewState) {  // order-0 corner cases: a segment without work
    ++phase_seg_;
    if (phase_seg_ == kSegNewState) {
      for (std::size_t j = 0; j < phase_z_.size(); ++j) phase_z_[j] += phase_bu_[j];
      if (!all_finite(phase_z_)) {
        phase_pending_ = false;
        result = SapphireStatus::kNonFiniteState;
        return true;
      }
    }
  }
  phase_pending_ = false;
  if (corr_pending_) {
    // correct(): the heating-rate history moves with the correction's temperature change.
    bool unused = true;
    for (std::size_t i = 0; i < history_.size(); ++i) {
      const auto k = sz(view_.surface_nodes[i]);
      history_[i] += to_t(view_.reference_temp_K + corr_v_[i], unused) - node_t_[k];
    }
    corr_pending_ = false;
  }
  z_.swap(phase_z_);
  std::copy(phase_u_.begin(), phase_u_.begin() + view_.zone_count, u_.begin());  // as step()
  // update_outputs()' results, its node and stress work done by the segments.
  bool in_range = phase_in_range_;
  std::copy(phase_node_v_.begin(), phase_node_v_.end(), node_v_.begin());
  std::copy(phase_node_t_.begin(), phase_node_t_.end(), node_t_.begin());
  const double t_ref = view_.reference_temp_K;
  for (std::size_t i = 0; i < cam_t_.size(); ++i) {
    cam_t_[i] = to_t(t_ref + phase_cam_v_[i], in_range);
  }
  if (!stress_.empty()) {
    std::copy(phase_stress_.begin(), phase_stress_.end(), stress_.begin());
    std::copy(phase_sigma1_.begin(), phase_sigma1_.end(), sigma1_.begin());
  }
  result = finish_step(in_range);
  return true;
}

int SapphireRiskModel::form_innovation(std::span<const double> camera_temps_K,
                                       std::span<const std::uint8_t> valid, double* nu,
                                       bool& non_finite) const noexcept {
  // ν_i = (y_i − ŷ_i)·V'(ŷ_i): the innovation in the transformed variable V of the model.
  int used = 0;
  non_finite = false;
  for (std::size_t i = 0; i < camera_temps_K.size(); ++i) {
    nu[i] = 0.0;
    if (valid[i] == 0) continue;
    if (!std::isfinite(camera_temps_K[i])) {
      non_finite = true;
      continue;
    }
    nu[i] = (camera_temps_K[i] - cam_t_[i]) * dv_dt(cam_t_[i]);
    ++used;
  }
  return used;
}

SapphireStatus SapphireRiskModel::correct(std::span<const double> camera_temps_K,
                                          std::span<const std::uint8_t> valid) noexcept {
  if (status_ != SapphireStatus::kOk) return status_;
  const std::size_t n_cam = sz(view_.camera_count);
  if (camera_temps_K.size() != n_cam || valid.size() != n_cam) {
    return SapphireStatus::kSizeMismatch;
  }
  double* nu = innovation_.data() + n_cam;
  double* t_before = innovation_.data() + 2 * n_cam;
  bool non_finite = false;
  const int used = form_innovation(camera_temps_K, valid, nu, non_finite);
  if (used == 0) {
    return non_finite ? SapphireStatus::kNonFiniteInput : SapphireStatus::kNoMeasurement;
  }
  std::copy(z_.begin(), z_.end(), z_next_.begin());
  mat_vec(view_.kalman_gain, z_.size(), std::span<const double>(nu, n_cam), z_next_.data(), true);
  if (!all_finite(z_next_)) return SapphireStatus::kNonFiniteState;
  z_.swap(z_next_);
  std::copy(node_t_.begin(), node_t_.end(), t_before);
  const bool in_range = update_outputs();
  // The correction moves the heating-rate history with the temperature: no rate from it.
  for (std::size_t i = 0; i < history_.size(); ++i) {
    const auto k = sz(view_.surface_nodes[i]);
    history_[i] += node_t_[k] - t_before[k];
  }
  const bool all_in_range = update_risk(in_range);
  if (non_finite) return SapphireStatus::kNonFiniteInput;
  return all_in_range ? SapphireStatus::kOk : SapphireStatus::kOutOfTableRange;
}

// The outputs at z_: the node, camera and stress rows, the temperatures converted, the stress
// rows corrected and the principal stresses (the phased step does the same work in segments).
bool SapphireRiskModel::update_outputs() noexcept {
  mat_vec(view_.node_output, node_v_.size(), z_, node_v_.data(), false);
  mat_vec(view_.camera_output, cam_t_.size(), z_, innovation_.data(), false);
  if (!stress_.empty()) mat_vec(view_.stress_output, stress_.size(), z_, stress_.data(), false);
  bool in_range = true;
  const double t_ref = view_.reference_temp_K;
  for (std::size_t i = 0; i < node_v_.size(); ++i) node_t_[i] = to_t(t_ref + node_v_[i], in_range);
  for (std::size_t i = 0; i < cam_t_.size(); ++i) {
    cam_t_[i] = to_t(t_ref + innovation_[i], in_range);
  }
  if (!stress_.empty()) {
    correct_stress_rows(node_t_, node_v_, 0, stress_.size(), stress_.data());
    principal_stresses(stress_, 0, sigma1_.size(), sigma1_.data());
  }
  return in_range;
}

// The stress rows [r0, r1) of the linear outputs corrected for the transform's nonlinearity:
// the offset plus Σ_e c_e (T_k − (T_ref + V_k)) over the row's sparse coefficients.
void SapphireRiskModel::correct_stress_rows(std::span<const double> node_t,
                                            std::span<const double> node_v, std::size_t r0,
                                            std::size_t r1, double* stress) const noexcept {
  const double t_ref = view_.reference_temp_K;
  for (std::size_t row = r0; row < r1; ++row) {
    double corr = 0.0;
    for (auto e = sz(view_.stress_corr_row_begin[row]);
         e < sz(view_.stress_corr_row_begin[row + 1]); ++e) {
      const auto k = sz(view_.stress_corr_node[e]);
      corr += view_.stress_corr_Pa_per_K[e] * (node_t[k] - (t_ref + node_v[k]));
    }
    stress[row] += view_.stress_offset_Pa[row] + corr;
  }
}

// σ₁ of the stress points [p0, p1) from their (σ_a, σ_b, τ_ab) rows.
void SapphireRiskModel::principal_stresses(std::span<const double> stress, std::size_t p0,
                                           std::size_t p1, double* sigma1) noexcept {
  for (std::size_t p = p0; p < p1; ++p) {
    const double a = stress[3 * p], b = stress[3 * p + 1], t = stress[3 * p + 2];
    sigma1[p] = 0.5 * (a + b) + std::hypot(0.5 * (a - b), t);
  }
}

bool SapphireRiskModel::update_risk(bool in_range) noexcept {
  const SapphireRiskLimits& l = view_.limits;
  SapphireRisk out;
  const auto set = [](RiskTerm& term, double ratio, int loc, int fe, double value, double limit) {
    if (term.location < 0 || ratio > term.ratio) term = RiskTerm{ratio, loc, fe, value, limit};
  };
  auto& temp = out.terms[static_cast<std::size_t>(RiskCriterion::kSurfaceTemperature)];
  auto& rate = out.terms[static_cast<std::size_t>(RiskCriterion::kHeatingRate)];
  for (std::size_t i = 0; i < view_.surface_nodes.size(); ++i) {
    const int k = view_.surface_nodes[i];
    const double t = node_t_[sz(k)];
    set(temp, (t - l.temp_ratio_base_K) / (l.surface_temp_limit_K - l.temp_ratio_base_K),
        static_cast<int>(i), view_.node_fe_index[sz(k)], t, l.surface_temp_limit_K);
    set(rate, std::abs(rate_[i]) / l.heating_rate_limit_K_per_s, static_cast<int>(i),
        view_.node_fe_index[sz(k)], rate_[i], l.heating_rate_limit_K_per_s);
  }
  auto& wall = out.terms[static_cast<std::size_t>(RiskCriterion::kWallTemperatureDifference)];
  for (std::size_t i = 0; i < view_.wall_inner_nodes.size(); ++i) {
    const int a = view_.wall_inner_nodes[i];
    const double dt = node_t_[sz(a)] - node_t_[sz(view_.wall_outer_nodes[i])];
    set(wall, std::abs(dt) / l.wall_dT_limit_K, static_cast<int>(i), view_.node_fe_index[sz(a)], dt,
        l.wall_dT_limit_K);
  }
  auto& stress = out.terms[static_cast<std::size_t>(RiskCriterion::kThermalStress)];
  for (std::size_t p = 0; p < sigma1_.size(); ++p) {
    const int k = view_.stress_temperature_node[p];
    const double allowable = strength_Pa(node_t_[sz(k)], in_range) / l.safety_factor;
    set(stress, std::max(sigma1_[p], 0.0) / allowable, static_cast<int>(p),
        view_.node_fe_index[sz(k)], sigma1_[p], allowable);
  }
  for (int c = 0; c < kRiskCriterionCount; ++c) {
    const RiskTerm& term = out.terms[sz(c)];
    if (term.location < 0) continue;  // criterion without places (no pairs / no points)
    if (out.criterion == RiskCriterion::kNone || term.ratio > out.index ||
        !std::isfinite(term.ratio)) {
      out.index = term.ratio;
      out.criterion = static_cast<RiskCriterion>(c);
      out.location = term.location;
      out.fe_node = term.fe_node;
      if (!std::isfinite(term.ratio)) break;
    }
  }
  risk_ = out;
  return in_range;
}

}  // namespace ringguard::models
