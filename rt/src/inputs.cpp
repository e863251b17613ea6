// The input channels' checks (inputs.hpp states the rules).
#include "ringguard/rt/inputs.hpp"

#include <cmath>

namespace ringguard::rt {

namespace {

constexpr double kCycle_deg = 720.0;
constexpr double kSecondsPerNs = 1e-9;

constexpr std::size_t idx(Channel c) noexcept { return static_cast<std::size_t>(c); }

std::int64_t to_ns(double s) noexcept { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

}  // namespace

const char* channel_name(Channel c) noexcept {
  switch (c) {
    case Channel::kCrankAngle:
      return "crank_angle";
    case Channel::kSpeed:
      return "speed";
    case Channel::kCylinderPressure:
      return "cylinder_pressure";
    case Channel::kOilTemperature:
      return "oil_temperature";
    case Channel::kCoolantTemperature:
      return "coolant_temperature";
    case Channel::kIrZones:
      return "ir_zones";
    case Channel::kSuppliedFilm:
      return "supplied_film";
  }
  return "?";
}

const char* channel_status_name(ChannelStatus s) noexcept {
  switch (s) {
    case ChannelStatus::kValid:
      return "valid";
    case ChannelStatus::kOff:
      return "off";
    case ChannelStatus::kAbsent:
      return "absent";
    case ChannelStatus::kNeverReceived:
      return "never_received";
    case ChannelStatus::kStale:
      return "stale";
    case ChannelStatus::kNotFinite:
      return "not_finite";
    case ChannelStatus::kOutOfRange:
      return "out_of_range";
    case ChannelStatus::kRateExceeded:
      return "rate_exceeded";
    case ChannelStatus::kBadTimestamp:
      return "bad_timestamp";
    case ChannelStatus::kBadCount:
      return "bad_count";
    case ChannelStatus::kTrackerInvalid:
      return "tracker_invalid";
  }
  return "?";
}

InputReader::InputReader(const InputMailbox& mailbox, const models::InputsConfig& cfg,
                         std::size_t ir_zones) noexcept
    : mailbox_(&mailbox), ir_zones_(ir_zones) {
  const auto set = [this](Channel c, const models::InputChannelConfig& k) {
    limits_[idx(c)] = {k.mode, k.min, k.max, true, k.max_rate_per_s, to_ns(k.stale_after_s)};
  };
  limits_[idx(Channel::kCrankAngle)] = {
      models::InputMode::kRequired,        0.0, kCycle_deg, false, 0.0,
      to_ns(cfg.crank_angle.stale_after_s)};
  set(Channel::kSpeed, cfg.speed);
  set(Channel::kCylinderPressure, cfg.cylinder_pressure);
  set(Channel::kOilTemperature, cfg.oil_temperature);
  set(Channel::kCoolantTemperature, cfg.coolant_temperature);
  set(Channel::kIrZones, cfg.ir_zones);
  set(Channel::kSuppliedFilm, cfg.supplied_film);
  limits_[idx(Channel::kCylinderPressure)].max_rate_per_s = 0.0;  // a pressure trace is not slow
}

ChannelStatus InputReader::check_value(const Limits& l, double v, bool have_prev, double prev,
                                       double dt_s) const noexcept {
  if (!std::isfinite(v)) return ChannelStatus::kNotFinite;
  const bool below_max = l.max_inclusive ? v <= l.max : v < l.max;
  if (!(v >= l.min && below_max)) return ChannelStatus::kOutOfRange;
  if (l.max_rate_per_s > 0.0 && have_prev && std::isfinite(prev) && dt_s > 0.0 &&
      std::abs(v - prev) > l.max_rate_per_s * dt_s) {
    return ChannelStatus::kRateExceeded;
  }
  return ChannelStatus::kValid;
}

ChannelStatus InputReader::check_time(const Limits& l, const Track& t, std::int64_t time_ns,
                                      std::int64_t now_ns) const noexcept {
  if (t.received && time_ns <= t.received_time_ns) return ChannelStatus::kBadTimestamp;
  if (time_ns > now_ns && time_ns - now_ns > l.stale_ns) return ChannelStatus::kBadTimestamp;
  return ChannelStatus::kValid;
}

ChannelStatus InputReader::status_of(Channel c, std::int64_t now_ns) const noexcept {
  const Limits& l = limits_[idx(c)];
  const Track& t = track_[idx(c)];
  if (l.mode == models::InputMode::kOff) return ChannelStatus::kOff;
  if (t.received && is_invalid(t.sample_status)) return t.sample_status;
  const bool required = l.mode == models::InputMode::kRequired;
  if (!t.accepted_any) return required ? ChannelStatus::kNeverReceived : ChannelStatus::kAbsent;
  if (now_ns - t.accepted_time_ns > l.stale_ns) {
    return required ? ChannelStatus::kStale : ChannelStatus::kAbsent;
  }
  return ChannelStatus::kValid;
}

template <class T, class Check>
void InputReader::read_channel(Channel c, const LatestValue<T>& slot, T& scratch, T& accepted,
                               std::int64_t now_ns, InputSnapshot& out, Check&& check) noexcept {
  const std::size_t i = idx(c);
  out.fresh[i] = false;
  if (limits_[i].mode == models::InputMode::kOff) {
    out.status[i] = ChannelStatus::kOff;
    return;
  }
  std::uint64_t version = 0;
  const ReadStatus rs = slot.read(scratch, version);
  Track& t = track_[i];
  if (rs == ReadStatus::kContended) {
    ++counters_.contended[i];
  } else if (rs == ReadStatus::kOk && version != t.version) {
    t.version = version;
    ChannelStatus st = check_time(limits_[i], t, scratch.time_ns, now_ns);
    if (st == ChannelStatus::kValid) {
      const double dt_s =
          t.received ? static_cast<double>(scratch.time_ns - t.received_time_ns) * kSecondsPerNs
                     : 0.0;
      st = check(scratch, t.received, dt_s);  // also records the sample as the rate reference
      t.received = true;
      t.received_time_ns = scratch.time_ns;
    } else if (!t.received) {
      t.received = true;  // a first sample with a bad time: the verdict still counts
      t.received_time_ns = scratch.time_ns;
    }
    t.sample_status = st;
    if (st == ChannelStatus::kValid) {
      accepted = scratch;
      t.accepted_any = true;
      t.accepted_time_ns = scratch.time_ns;
      out.fresh[i] = true;
      ++counters_.accepted[i];
    } else {
      ++counters_.rejected[i];
    }
  }
  out.status[i] = status_of(c, now_ns);
}

void InputReader::read(std::int64_t now_ns, InputSnapshot& out) noexcept {
  const InputMailbox& m = *mailbox_;
  const auto scalar = [this](Channel c, ScalarSample& last) {
    return [this, c, &last](const ScalarSample& s, bool have_prev, double dt_s) {
      const ChannelStatus st = check_value(limits_[idx(c)], s.value, have_prev, last.value, dt_s);
      last = s;
      return st;
    };
  };

  read_channel(Channel::kCrankAngle, m.encoder_, in_encoder_, out.encoder, now_ns, out,
               [this](const EncoderSample& s, bool, double) {
                 return check_value(limits_[idx(Channel::kCrankAngle)], s.angle_deg, false, 0.0,
                                    0.0);
               });
  read_channel(Channel::kSpeed, m.speed_, in_scalar_, out.speed_rpm, now_ns, out,
               scalar(Channel::kSpeed, last_speed_));
  read_channel(Channel::kCylinderPressure, m.pressure_, in_pressure_, out.cylinder_pressure, now_ns,
               out, [this](const PressureBlock& b, bool, double) {
                 if (b.count < 1 || b.count > kMaxPressureSamples) return ChannelStatus::kBadCount;
                 const Limits angle{models::InputMode::kRequired, 0.0, kCycle_deg, false, 0.0, 0};
                 for (std::size_t k = 0; k < b.count; ++k) {
                   ChannelStatus st = check_value(angle, b.crank_deg[k], false, 0.0, 0.0);
                   if (st == ChannelStatus::kValid) {
                     st = check_value(limits_[idx(Channel::kCylinderPressure)], b.pressure_Pa[k],
                                      false, 0.0, 0.0);
                   }
                   if (st != ChannelStatus::kValid) return st;
                 }
                 return ChannelStatus::kValid;
               });
  read_channel(Channel::kOilTemperature, m.oil_, in_scalar_, out.oil_temperature_K, now_ns, out,
               scalar(Channel::kOilTemperature, last_oil_));
  read_channel(Channel::kCoolantTemperature, m.coolant_, in_scalar_, out.coolant_temperature_K,
               now_ns, out, scalar(Channel::kCoolantTemperature, last_coolant_));
  read_channel(Channel::kIrZones, m.ir_, in_ir_, out.ir, now_ns, out,
               [this](const IrFrame& f, bool have_prev, double dt_s) {
                 ChannelStatus verdict = ChannelStatus::kValid;
                 if (f.count != ir_zones_ || f.count > kMaxIrZones) {
                   verdict = ChannelStatus::kBadCount;
                 } else {
                   const bool prev_ok = have_prev && last_ir_.count == f.count;
                   for (std::size_t k = 0; k < f.count && verdict == ChannelStatus::kValid; ++k) {
                     verdict = check_value(limits_[idx(Channel::kIrZones)], f.zone_K[k], prev_ok,
                                           last_ir_.zone_K[k], dt_s);
                   }
                 }
                 last_ir_ = f;
                 return verdict;
               });
  read_channel(Channel::kSuppliedFilm, m.film_, in_scalar_, out.supplied_film_m, now_ns, out,
               scalar(Channel::kSuppliedFilm, last_film_));

  // Operator commands: a new sequence number is a new command.
  out.command_new = false;
  out.commands_missed = 0;
  OperatorCommand cmd;
  std::uint64_t version = 0;
  if (m.command_.read(cmd, version) == ReadStatus::kOk && version != command_version_) {
    command_version_ = version;
    if (cmd.sequence != command_sequence_) {
      // A gap counts the commands overwritten before this read; a lower number means the
      // sender restarted its count (nothing known to be missed).
      if (command_sequence_ != 0 && cmd.sequence > command_sequence_ + 1) {
        out.commands_missed = cmd.sequence - command_sequence_ - 1;
      }
      command_sequence_ = cmd.sequence;
      out.command = cmd;
      out.command_new = true;
      ++counters_.commands;
      counters_.commands_missed += out.commands_missed;
    }
  }
}

}  // namespace ringguard::rt
