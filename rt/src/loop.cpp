// The fixed-step real-time loop (loop.hpp).
#include "ringguard/rt/loop.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <span>

#include "ringguard/models/cylinder_pressure.hpp"

namespace ringguard::rt {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kModelStepDeg = 0.25;  // grid of the modelled cylinder pressure table
constexpr double kMaxStepS = 0.1;       // the estimator's largest Δt (RingEstimatorInputs)

bool thermal_failed(models::SapphireStatus s) noexcept {
  return s == models::SapphireStatus::kInvalidView ||
         s == models::SapphireStatus::kNonFiniteInput ||
         s == models::SapphireStatus::kNonFiniteState || s == models::SapphireStatus::kSizeMismatch;
}

std::uint64_t steps_of(double period_s, double step_s) noexcept {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(period_s / step_s)));
}
}  // namespace

const char* loop_state_name(LoopState s) noexcept {
  switch (s) {
    case LoopState::kUnconfigured:
      return "unconfigured";
    case LoopState::kConfigured:
      return "configured";
    case LoopState::kActive:
      return "active";
    case LoopState::kError:
      return "error";
  }
  return "?";
}

const char* pressure_source_name(PressureSource s) noexcept {
  return s == PressureSource::kMeasured ? "measured" : "modelled";
}

const char* estimate_status_name(EstimateStatus s) noexcept {
  switch (s) {
    case EstimateStatus::kOk:
      return "ok";
    case EstimateStatus::kOutOfTableRange:
      return "out_of_table_range";
    case EstimateStatus::kNotConverged:
      return "not_converged";
    case EstimateStatus::kHeld:
      return "held";
    case EstimateStatus::kEstimatorError:
      return "estimator_error";
  }
  return "?";
}

Loop::Loop(Clock& clock, LoopQueueSizes sizes) : clock_(clock), sizes_(sizes) {}
Loop::~Loop() = default;

void Loop::fail(const std::string& why) {
  state_ = LoopState::kError;
  error_ = why;
}

bool Loop::configure(const models::EngineConfig& cfg, const std::string& config_hash,
                     const std::string& artefact_path) {
  if (state_ == LoopState::kActive) {
    error_ = "configure: the loop is active (deactivate first)";
    return false;
  }
  error_.clear();
  const auto issues = models::validate(cfg);
  if (!issues.empty()) {
    fail(models::issues_text(issues));
    return false;
  }
  if (!cfg.sapphire.enabled) {
    fail(
        "the real-time loop guards a sapphire cylinder: [sapphire] enabled = true is needed "
        "(the artefact carries its reduced thermal model)");
    return false;
  }
  if (cfg.numerics.nodes_around > static_cast<int>(kMaxRingNodes)) {
    fail("numerics.nodes_around = " + std::to_string(cfg.numerics.nodes_around) + " > " +
         std::to_string(kMaxRingNodes) + " (the most a telemetry record carries)");
    return false;
  }
  try {
    cfg_ = cfg;
    ArtefactLoadResult r = load_artefact(artefact_path, config_hash);
    if (!r.ok()) {
      fail("artefact refused (" + std::string(to_string(r.error)) + "): " + r.message);
      return false;
    }
    artefact_ = std::move(r.artefact);
    const Artefact& a = *artefact_;
    ring_model_ =
        std::make_unique<models::RingEstimatorModel>(a.ring_tables(), a.ring_estimator_data());
    if (!ring_model_->ok()) {
      fail("artefact " + artefact_path +
           ": the ring estimator refuses it: " + ring_model_->error());
      return false;
    }
    if (ring_model_->nodes() > static_cast<int>(kMaxRingNodes)) {
      fail("artefact " + artefact_path + ": " + std::to_string(ring_model_->nodes()) +
           " ring nodes > " + std::to_string(kMaxRingNodes));
      return false;
    }
    // The bore coupling from /sapphire/drive (mesh z → bore z).
    const models::SapphireDriveView& d = a.sapphire_drive();
    const models::SapphireRomView& v = a.sapphire();
    grid_z_m_.assign(d.bore_z_m.begin(), d.bore_z_m.end());
    for (double& z : grid_z_m_) z += d.mesh_z_offset_m;
    fixed_flux_.assign(static_cast<std::size_t>(v.zone_count), 0.0);
    if (d.pattern_input) fixed_flux_.back() = d.pattern_design_W_per_m2;
    est_ = std::make_unique<models::CylinderEstimator>(*ring_model_, v, coupling());
    if (!est_->ok()) {
      fail("artefact " + artefact_path + " with loop.step_period_s = " +
           std::to_string(cfg.loop.step_period_s) + " s: " + est_->error());
      return false;
    }
    // Modelled cylinder pressure, 0 … 720° (the model is a pure function of the config).
    const int np = static_cast<int>(std::lround(720.0 / kModelStepDeg));
    p_model_.resize(static_cast<std::size_t>(np) + 1);
    for (int i = 0; i <= np; ++i) {
      p_model_[static_cast<std::size_t>(i)] =
          models::modelled_cylinder_pressure_Pa(cfg, i * kModelStepDeg);
    }
    supplied_.assign(static_cast<std::size_t>(ring_model_->nodes()), 0.0);
    sigma_m_ = a.ring_tables().sigma_m;
    ring_width_m_ = ring_model_->geometry().ring_width_m;
    period_ns_ = std::llround(cfg.loop.step_period_s * 1e9);
    tel_every_ = steps_of(cfg.loop.telemetry_period_s, cfg.loop.step_period_s);
    status_every_ = steps_of(cfg.loop.status_period_s, cfg.loop.step_period_s);
    health_every_ = steps_of(cfg.loop.health_period_s, cfg.loop.step_period_s);
    event_q_ = std::make_unique<SpscQueue<GuardEvent>>(sizes_.events);
    telemetry_q_ = std::make_unique<SpscQueue<Telemetry>>(sizes_.telemetry);
    status_q_ = std::make_unique<SpscQueue<GuardStatus>>(sizes_.status);
    health_q_ = std::make_unique<SpscQueue<HealthRecord>>(sizes_.health);
    if (ir_zone_count() != 0 && ir_zone_count() != static_cast<std::size_t>(v.camera_count)) {
      fail("sapphire.ir_zones_around x ir_zones_axial = " + std::to_string(ir_zone_count()) +
           " IR zones, but the artefact's reduced model has " + std::to_string(v.camera_count) +
           " camera zones (regenerate the artefact, or set [inputs.ir_zones] mode = \"off\")");
      return false;
    }
    camera_valid_.assign(static_cast<std::size_t>(v.camera_count), 1);
    // The input reader, tracker, guard and statistics are run state: made by activate().
  } catch (const std::bad_alloc&) {
    fail("out of memory while configuring the loop");
    return false;
  } catch (const std::exception& e) {
    fail(std::string("configuring the loop: ") + e.what());
    return false;
  }
  state_ = LoopState::kConfigured;
  return true;
}

models::CylinderCouplingView Loop::coupling() const noexcept {
  const models::SapphireDriveView& d = artefact_->sapphire_drive();
  models::CylinderCouplingView c;
  c.zone_columns = d.zones_around;
  c.zone_rows = d.zones_axial;
  c.zone_theta0_rad = d.theta_start_rad;
  c.zone_z_top_m = d.mesh_z_offset_m + d.z_min_m;
  c.zone_z_bottom_m = d.mesh_z_offset_m + d.z_max_m;
  c.friction_to_bore_fraction = d.friction_to_bore_fraction;
  c.fixed_zone_flux_W_per_m2 = fixed_flux_;
  c.grid_theta_rad = d.bore_theta_rad;
  c.grid_z_m = grid_z_m_;
  c.grid_node = d.bore_node;
  c.loop_step_s = cfg_.loop.step_period_s;
  c.camera_period_steps = std::max(artefact_->sapphire_camera_period_steps(), 1);
  return c;
}

std::size_t Loop::ir_zone_count() const noexcept {
  if (cfg_.inputs.ir_zones.mode == models::InputMode::kOff) return 0;
  return static_cast<std::size_t>(cfg_.sapphire.ir_zones_around) *
         static_cast<std::size_t>(cfg_.sapphire.ir_zones_axial);
}

bool Loop::activate() {
  if (state_ != LoopState::kConfigured) return false;
  try {
    // Fresh state: rebuilt, so that nothing of a previous run (film, wear, thermal state,
    // tracker anchor, latches, histograms) carries over.
    est_ = std::make_unique<models::CylinderEstimator>(*ring_model_, artefact_->sapphire(),
                                                       coupling());
    reader_ = std::make_unique<InputReader>(mailbox_, cfg_.inputs, ir_zone_count());
    tracker_ = std::make_unique<CrankTracker>(cfg_.inputs.crank_angle);
    guard_ = std::make_unique<Guard>(cfg_, *event_q_);
    stats_ = std::make_unique<LoopStats>(cfg_.loop);
  } catch (const std::exception& e) {
    fail(std::string("activating the loop: ") + e.what());
    return false;
  }
  snap_ = InputSnapshot{};
  gin_ = GuardInputs{};
  film_env_.reset();
  share_env_.reset();
  wear_env_.reset();
  tel_ = Telemetry{};
  status_ = GuardStatus{};
  health_ = HealthRecord{};
  counters_ = LoopOutputCounters{};
  have_prev_wake_ = false;
  was_held_ = true;
  step_ = 0;
  last_reset_ = ResetStatus::kNothingLatched;
  last_command_seq_ = 0;
  running_s_ = 0.0;
  wear_copy_at_ = 0;
  cycles_done_.store(0, std::memory_order_relaxed);
  if (keep_wear_snapshots_) {
    try {
      const std::size_t nodes = est_->ring().ring_wear_m().size();
      wear_snapshots_.resize(nodes,
                             est_->ring().bore_wear_m().size() / std::max<std::size_t>(nodes, 1));
    } catch (const std::exception& e) {
      fail(std::string("activating the loop: ") + e.what());
      return false;
    }
  }
  deadline_ns_ = clock_.now_ns() + period_ns_;
  state_ = LoopState::kActive;
  return true;
}

bool Loop::restore_wear(const WearState& s, std::string& error) {
  if (state_ != LoopState::kActive || step_ != 0) {
    error = "wear can be restored only into an active loop before its first step";
    return false;
  }
  if (!(std::isfinite(s.running_s) && s.running_s >= 0.0) ||
      !est_->ring().set_wear(s.bore_wear_m, s.ring_wear_m)) {
    error = "the wear state (" + std::to_string(s.ring_wear_m.size()) + " nodes, " +
            std::to_string(s.bore_wear_m.size()) + " bore values) does not fit this estimator (" +
            std::to_string(est_->ring().ring_wear_m().size()) + " nodes, " +
            std::to_string(est_->ring().bore_wear_m().size()) + " bore values)";
    return false;
  }
  running_s_ = s.running_s;
  return true;
}

bool Loop::deactivate() noexcept {
  if (state_ != LoopState::kActive) return false;
  state_ = LoopState::kConfigured;
  return true;
}

double Loop::measured_pressure_Pa(double crank_deg, bool& ok) const noexcept {
  const PressureBlock& b = snap_.cylinder_pressure;
  ok = b.count >= 1 && b.count <= kMaxPressureSamples;
  if (!ok) return kNaN;
  // Nearest pair in crank angle (720-periodic distance); interpolated with its neighbour on
  // the other side of θ when the two bracket θ within 5°.
  const auto dist = [](double a, double b2) {
    const double d = std::fmod(std::abs(a - b2), 720.0);
    return std::min(d, 720.0 - d);
  };
  std::uint32_t best = 0;
  for (std::uint32_t k = 1; k < b.count; ++k) {
    if (dist(b.crank_deg[k], crank_deg) < dist(b.crank_deg[best], crank_deg)) best = k;
  }
  const auto signed_off = [](double a, double th) {  // a − θ in (−360, 360]
    double d = std::fmod(a - th, 720.0);
    if (d > 360.0) d -= 720.0;
    if (d <= -360.0) d += 720.0;
    return d;
  };
  const double d0 = signed_off(b.crank_deg[best], crank_deg);
  for (std::uint32_t k = 0; k < b.count; ++k) {
    if (k == best) continue;
    const double d1 = signed_off(b.crank_deg[k], crank_deg);
    if ((d0 <= 0.0 && d1 > 0.0 && d1 - d0 <= 5.0) || (d0 >= 0.0 && d1 < 0.0 && d0 - d1 <= 5.0)) {
      const double w = -d0 / (d1 - d0);
      return b.pressure_Pa[best] + w * (b.pressure_Pa[k] - b.pressure_Pa[best]);
    }
  }
  return b.pressure_Pa[best];
}

void Loop::step_at(std::int64_t now_ns) noexcept {
  ++step_;
  ++counters_.steps;
  // 1. Inputs.
  reader_->read(now_ns, snap_);
  // 2. Crank angle.
  const ChannelStatus enc = snap_.of(Channel::kCrankAngle);
  const bool speed_valid = snap_.of(Channel::kSpeed) == ChannelStatus::kValid;
  const CrankEstimate ce = tracker_->update(
      now_ns,
      snap_.fresh[static_cast<std::size_t>(Channel::kCrankAngle)] ? &snap_.encoder : nullptr, enc,
      snap_.speed_rpm.value, speed_valid);
  gin_.channel = snap_.status;
  if (!ce.valid && !is_invalid(enc)) {
    gin_.channel[static_cast<std::size_t>(Channel::kCrankAngle)] = ChannelStatus::kTrackerInvalid;
  }
  // 3. Operator command.
  if (snap_.command_new) {
    last_command_seq_ = snap_.command.sequence;
    if (snap_.command.code == CommandCode::kResetGuard) {
      const ResetResult r = guard_->reset(now_ns, ce.angle_deg);
      last_reset_ = r.status;
      if (r.status == ResetStatus::kAccepted) ++counters_.resets_accepted;
      if (r.status == ResetStatus::kCausePersists) ++counters_.resets_refused;
    }
  }
  // 4. The estimator.
  double dt_s = have_prev_wake_ ? static_cast<double>(now_ns - prev_wake_ns_) * 1e-9
                                : cfg_.loop.step_period_s;
  have_prev_wake_ = true;
  prev_wake_ns_ = now_ns;
  if (dt_s > kMaxStepS) {
    dt_s = kMaxStepS;
    ++counters_.dt_clamped;
  }
  if (!(dt_s > 0.0)) dt_s = cfg_.loop.step_period_s;  // a clock that did not move
  EstimateStatus est_status = EstimateStatus::kHeld;
  PressureSource source = PressureSource::kModelled;
  double p_cyl = kNaN;
  if (ce.valid) {
    if (was_held_) est_->ring().reset_film();
    was_held_ = false;
    bool ok = false;
    if (snap_.of(Channel::kCylinderPressure) == ChannelStatus::kValid) {
      p_cyl = measured_pressure_Pa(ce.angle_deg, ok);
    }
    if (ok && p_cyl > 0.0) {
      source = PressureSource::kMeasured;
    } else {
      const double x = ce.angle_deg / kModelStepDeg;
      const auto i = std::min(static_cast<std::size_t>(std::max(x, 0.0)), p_model_.size() - 2);
      const double w = std::clamp(x - static_cast<double>(i), 0.0, 1.0);
      p_cyl = p_model_[i] + w * (p_model_[i + 1] - p_model_[i]);
      ++counters_.modelled_pressure_steps;
    }
    models::CylinderEstimatorInputs in;
    in.ring.time_step_s = dt_s;
    in.ring.crank_deg = ce.angle_deg;
    in.ring.speed_rpm = std::max(ce.speed_rpm(), 0.0);
    in.ring.cylinder_pressure_Pa = p_cyl;
    in.ring.back_pressure_Pa = models::ring_back_pressure_Pa(cfg_.operating, p_cyl, ce.angle_deg);
    if (snap_.of(Channel::kSuppliedFilm) == ChannelStatus::kValid) {
      std::fill(supplied_.begin(), supplied_.end(), snap_.supplied_film_m.value);
      in.ring.supplied_film_m = supplied_;
    }
    const auto ir = static_cast<std::size_t>(Channel::kIrZones);
    if (snap_.status[ir] == ChannelStatus::kValid && snap_.fresh[ir] &&
        snap_.ir.count == camera_valid_.size()) {  // a new frame: held for the next thermal step
      in.camera_K = std::span<const double>(snap_.ir.zone_K.data(), snap_.ir.count);
      in.camera_valid = camera_valid_;
      ++counters_.ir_frames;
    }
    const models::CylinderStatus st = est_->step(in);
    if (st.correction_begun) {
      ++counters_.ir_corrections;
      last_correction_ = st.correction;
    }
    switch (st.ring) {
      case models::EstimatorStatus::kOk:
        est_status = EstimateStatus::kOk;
        break;
      case models::EstimatorStatus::kOutOfTableRange:
        est_status = EstimateStatus::kOutOfTableRange;
        ++counters_.out_of_table_steps;
        break;
      case models::EstimatorStatus::kNotConverged:
        est_status = EstimateStatus::kNotConverged;
        ++counters_.not_converged_steps;
        break;
      case models::EstimatorStatus::kInvalidInput:
        est_status = EstimateStatus::kEstimatorError;
        ++counters_.estimator_errors;
        break;
    }
    ++counters_.estimator_steps;
    if (ce.speed_rpm() >= kRunningRpm) running_s_ += dt_s;
  } else {
    was_held_ = true;
    ++counters_.held_steps;
  }
  if (keep_wear_snapshots_) copy_wear_piece(now_ns);
  // 5. Guard quantities.
  const models::RingEstimator& ring = est_->ring();
  const bool ring_valid = est_status == EstimateStatus::kOk ||
                          est_status == EstimateStatus::kOutOfTableRange ||
                          est_status == EstimateStatus::kNotConverged;
  const auto h = ring.h_min_m();
  const auto fh = ring.load_hydro_N_per_m();
  const auto fa = ring.load_asperity_N_per_m();
  const auto wr = ring.bore_wear_rate_m2_per_s();
  double h_lo = std::numeric_limits<double>::infinity(), w_hi = 0.0, sum_a = 0.0, sum_t = 0.0;
  std::size_t h_at = 0, w_at = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (h[i] < h_lo) h_lo = h[i], h_at = i;
    if (wr[i] > w_hi) w_hi = wr[i], w_at = i;
    sum_a += fa[i];
    sum_t += fa[i] + fh[i];
  }
  const double film_ratio = ring_valid ? h_lo / sigma_m_ : kNaN;
  const double share = ring_valid ? (sum_t > 0.0 ? sum_a / sum_t : 0.0) : kNaN;
  const double wear = ring_valid ? w_hi / ring_width_m_ : kNaN;
  // The guard judges the worst of the last cycle (cycle_envelope.hpp: the film quantities
  // alternate stroke by stroke, a stroke being shorter than the on-delays).
  gin_.at(AnalogQuantity::kFilmRatio) = film_env_.update(ce.angle_deg, film_ratio);
  gin_.at(AnalogQuantity::kAsperityShare) = share_env_.update(ce.angle_deg, share);
  gin_.at(AnalogQuantity::kWearRate) = wear_env_.update(ce.angle_deg, wear);
  const models::SapphireRiskModel& th = est_->thermal();
  const models::SapphireRisk& risk = th.risk();
  const bool th_ok = !thermal_failed(th.status());
  const auto term = [&](models::RiskCriterion c) -> const models::RiskTerm& {
    return risk.terms[static_cast<std::size_t>(c)];
  };
  gin_.at(AnalogQuantity::kSurfaceTemperature) =
      th_ok ? term(models::RiskCriterion::kSurfaceTemperature).value : kNaN;
  gin_.at(AnalogQuantity::kThroughWallDelta) =
      th_ok ? std::abs(term(models::RiskCriterion::kWallTemperatureDifference).value) : kNaN;
  gin_.at(AnalogQuantity::kStressRatio) =
      th_ok ? term(models::RiskCriterion::kThermalStress).ratio : kNaN;
  gin_.at(AnalogQuantity::kHeatingRate) =
      th_ok ? std::abs(term(models::RiskCriterion::kHeatingRate).value) : kNaN;
  gin_.loop_escalated = stats_->escalated();
  gin_.bus_state = mailbox_.bus_state();
  const GuardLevel level = guard_->step(gin_, now_ns, ce.angle_deg);

  // 6. Outputs.
  if (step_ % tel_every_ == 0) {
    tel_.step = step_;
    tel_.time_ns = now_ns;
    tel_.crank_deg = ce.angle_deg;
    tel_.speed_rpm = ce.speed_rpm();
    tel_.tracker = ce.status;
    tel_.estimate = est_status;
    tel_.pressure_source = source;
    tel_.cylinder_pressure_Pa = p_cyl;
    tel_.nodes = static_cast<std::uint16_t>(h.size());
    const auto reg = ring.regime();
    for (std::size_t i = 0; i < h.size(); ++i) {
      tel_.h_min_m[i] = h[i];
      tel_.regime[i] = static_cast<std::uint8_t>(reg[i]);
    }
    tel_.film_ratio_min = film_ratio;
    tel_.film_ratio_node = static_cast<std::uint16_t>(h_at);
    tel_.asperity_share = share;
    tel_.friction_power_W = ring.total_friction_power_W();
    tel_.wear_rate_max_m_per_s = wear;
    tel_.wear_rate_node = static_cast<std::uint16_t>(w_at);
    double bw = 0.0;
    for (const double x : ring.bore_wear_m()) bw = std::max(bw, x);
    tel_.bore_wear_max_m = bw;
    tel_.surface_temperature_max_K = gin_.at(AnalogQuantity::kSurfaceTemperature);
    tel_.through_wall_delta_K = gin_.at(AnalogQuantity::kThroughWallDelta);
    tel_.stress_ratio = gin_.at(AnalogQuantity::kStressRatio);
    tel_.heating_rate_K_per_s = gin_.at(AnalogQuantity::kHeatingRate);
    tel_.risk_index = risk.index;
    tel_.risk_criterion = static_cast<std::uint8_t>(risk.criterion);
    tel_.risk_node = risk.fe_node;
    tel_.thermal = th.status();
    tel_.ir_corrections = counters_.ir_corrections;
    tel_.last_ir_correction = last_correction_;
    tel_.guard_level = level;
    if (!telemetry_q_->try_push(tel_)) ++counters_.telemetry_dropped;
  }
  bool changed = level != status_.overall || last_command_seq_ != status_.last_command_sequence;
  for (std::size_t q = 0; q < kQuantityCount && !changed; ++q) {
    changed = guard_->level(q) != status_.level[q] || guard_->latched(q) != status_.latched[q];
  }
  if (changed || step_ % status_every_ == 0 || step_ == 1) {
    status_.step = step_;
    status_.time_ns = now_ns;
    status_.crank_deg = ce.angle_deg;
    status_.overall = level;
    for (std::size_t q = 0; q < kQuantityCount; ++q) {
      status_.level[q] = guard_->level(q);
      status_.latched[q] = guard_->latched(q);
    }
    status_.value = gin_.value;
    status_.channel = gin_.channel;
    status_.changed = changed;
    status_.last_reset = last_reset_;
    status_.last_command_sequence = last_command_seq_;
    if (!status_q_->try_push(status_)) ++counters_.status_dropped;
  }
  if (step_ % health_every_ == 0) {
    const LoopStats& s = *stats_;
    health_.step = step_;
    health_.time_ns = now_ns;
    health_.loop = s.counters();
    health_.latency_p50_ns = s.wake_latency().percentile_ns(0.5);
    health_.latency_p99_ns = s.wake_latency().percentile_ns(0.99);
    health_.latency_max_ns = s.wake_latency().max_ns();
    health_.compute_p50_ns = s.compute_time().percentile_ns(0.5);
    health_.compute_p99_ns = s.compute_time().percentile_ns(0.99);
    health_.compute_max_ns = s.compute_time().max_ns();
    health_.telemetry_dropped = counters_.telemetry_dropped;
    health_.status_dropped = counters_.status_dropped;
    health_.health_dropped = counters_.health_dropped;
    health_.events_dropped = guard_->events_dropped();
    std::uint64_t rej = 0;
    for (const auto x : reader_->counters().rejected) rej += x;
    health_.inputs_rejected = rej;
    health_.commands_missed = reader_->counters().commands_missed;
    health_.escalated = s.escalated();
    if (!health_q_->try_push(health_)) ++counters_.health_dropped;
  }
}

bool Loop::cycle() noexcept {
  if (state_ != LoopState::kActive) return false;
  if (clock_.sleep_until(deadline_ns_) == SleepStatus::kError) ++counters_.sleep_errors;
  const std::int64_t wake = clock_.now_ns();
  step_at(wake);
  if (hook_ != nullptr) hook_(hook_context_, step_);
  const std::int64_t end = clock_.now_ns();
  const StepVerdict v = stats_->record_step(deadline_ns_, wake, end);
  deadline_ns_ = v.next_deadline_ns;
  cycles_done_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void Loop::copy_wear_piece(std::int64_t now_ns) noexcept {
  const auto bore = est_->ring().bore_wear_m();
  const auto ring = est_->ring().ring_wear_m();
  WearSnapshot& b = wear_snapshots_.back();
  if (b.bore_wear_m.size() != bore.size() || b.ring_wear_m.size() != ring.size()) return;
  const std::size_t total = bore.size() + ring.size();
  const std::size_t end = std::min(wear_copy_at_ + kWearCopyPerStep, total);
  for (std::size_t k = wear_copy_at_; k < end; ++k) {
    if (k < bore.size()) {
      b.bore_wear_m[k] = bore[k];
    } else {
      b.ring_wear_m[k - bore.size()] = ring[k - bore.size()];
    }
  }
  wear_copy_at_ = end;
  if (wear_copy_at_ == total) {  // complete: stamp and hand over
    b.step = step_;
    b.time_ns = now_ns;
    b.running_s = running_s_;
    wear_snapshots_.publish();
    wear_copy_at_ = 0;
  }
}

std::uint64_t Loop::run(const std::atomic<bool>& stop) noexcept {
  std::uint64_t n = 0;
  while (!stop.load(std::memory_order_relaxed) && cycle()) ++n;
  return n;
}

namespace {
// Touches `bytes` of stack below the caller so those pages are resident (and locked with
// mlockall) before the loop runs.
[[gnu::noinline]] void prefault_stack(std::size_t bytes) {
  auto* p = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) p[i] = 0;
  p[bytes - 1] = 0;
}
}  // namespace

RtThreadReport prepare_rt_thread(const models::LoopConfig& cfg, std::size_t stack_bytes) {
  RtThreadReport r;
  if (cfg.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memory_locked = true;
    } else {
      r.warnings.push_back(std::string("mlockall: ") + std::strerror(errno) +
                           " (needs CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK): pages may "
                           "fault in the step");
    }
  }
  if (cfg.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(cfg.cpu), &set);
    const int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (e == 0) {
      r.pinned = true;
    } else {
      r.warnings.push_back("CPU affinity to CPU " + std::to_string(cfg.cpu) + ": " +
                           std::strerror(e) + " (not in this process's CPU set?): not pinned");
    }
  }
  sched_param sp{};
  sp.sched_priority = cfg.rt_priority;
  const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (e == 0) {
    r.fifo = true;
  } else {
    r.warnings.push_back("SCHED_FIFO priority " + std::to_string(cfg.rt_priority) + ": " +
                         std::strerror(e) +
                         " (needs CAP_SYS_NICE or an RLIMIT_RTPRIO): running SCHED_OTHER");
  }
  if (cfg.cpu_dma_latency_us >= 0) {
    // PM QoS: the request holds while the file is open (kernel Documentation/power/pm_qos),
    // so the descriptor is kept for the process's life.
    static int qos_fd = -1;
    if (qos_fd < 0) qos_fd = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    const std::int32_t us = cfg.cpu_dma_latency_us;
    if (qos_fd >= 0 && ::write(qos_fd, &us, sizeof us) == static_cast<ssize_t>(sizeof us)) {
      r.cpu_latency_held = true;
    } else {
      r.warnings.push_back(std::string("/dev/cpu_dma_latency: ") + std::strerror(errno) +
                           ": CPUs may enter deep idle states (longer wake-up latency)");
    }
  }
  if (stack_bytes > 0) {
    prefault_stack(stack_bytes);
    r.stack_prefaulted = true;
  }
  return r;
}

}  // namespace ringguard::rt
