// The bit layouts below are bus/dbc/ringguard.dbc restated; tests/integration/
// test_can_dbc_crosscheck.py decodes and encodes through canmatrix from the DBC itself, so the
// two cannot drift apart unnoticed.
#include "ringguard/bus/can_codec.hpp"

#include <array>
#include <cmath>
#include <cstring>

#include "ringguard/bus/e2e.hpp"

namespace ringguard::bus {

namespace {

// ---- bit packing: the 8 payload bytes as one little-endian 64-bit word (Intel order) ----

constexpr std::uint64_t ones(unsigned len) noexcept {
  return len >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << len) - 1U);
}

struct Payload {
  std::uint64_t word{0};

  void put(unsigned start, unsigned len, std::uint64_t raw) noexcept {
    word |= (raw & ones(len)) << start;
  }
  [[nodiscard]] std::uint64_t get(unsigned start, unsigned len) const noexcept {
    return (word >> start) & ones(len);
  }
  static Payload from(const CanFrame& f) noexcept {
    Payload p;
    for (unsigned i = 0; i < kCanMessageLen; ++i) {
      p.word |= static_cast<std::uint64_t>(f.data[i]) << (8U * i);
    }
    return p;
  }
};

// A scaled physical signal: raw = round((v − offset)/factor) in 0…max_valid; all ones is
// the invalid marker (NaN).
struct Phys {
  unsigned start;
  unsigned len;
  double factor;
  double offset;
  std::uint64_t max_valid;
};

// A code signal: raw in 0…max_valid; `invalid` the code an out-of-table value becomes.
struct Code {
  unsigned start;
  unsigned len;
  std::uint64_t max_valid;
  std::uint64_t invalid;
};

class Encoder {
 public:
  void phys(const Phys& s, double v) noexcept {
    std::uint64_t raw = 0;
    if (std::isnan(v)) {
      raw = ones(s.len);
    } else {
      const double r = std::round((v - s.offset) / s.factor);
      if (!(r >= 0.0)) {  // also −inf
        raw = 0;
        saturated_ = true;
      } else if (r > static_cast<double>(s.max_valid)) {  // also +inf
        raw = s.max_valid;
        saturated_ = true;
      } else {
        raw = static_cast<std::uint64_t>(r);
      }
    }
    p_.put(s.start, s.len, raw);
  }
  void code(const Code& s, std::uint64_t v) noexcept {
    if (v > s.max_valid && v != s.invalid) {
      v = s.invalid;
      saturated_ = true;
    }
    p_.put(s.start, s.len, v);
  }
  void count(unsigned start, unsigned len, std::uint64_t v) noexcept {
    if (v > ones(len)) {
      v = ones(len);
      saturated_ = true;
    }
    p_.put(start, len, v);
  }
  void bit(unsigned start, bool v) noexcept { p_.put(start, 1, v ? 1U : 0U); }
  void mark_saturated() noexcept { saturated_ = true; }

  CanStatus finish(std::uint32_t id, std::uint8_t counter, CanFrame& f) noexcept {
    p_.put(0, 4, counter & 0x0FU);
    f = CanFrame{};
    f.can_id = id;
    f.len = kCanMessageLen;
    for (unsigned i = 0; i < 7; ++i) f.data[i] = static_cast<std::uint8_t>(p_.word >> (8U * i));
    f.data[7] = e2e_crc(id, f.data.data());
    return saturated_ ? CanStatus::kSaturated : CanStatus::kOk;
  }

 private:
  Payload p_;
  bool saturated_{false};
};

class Decoder {
 public:
  explicit Decoder(const CanFrame& f) noexcept : p_(Payload::from(f)) {}

  [[nodiscard]] double phys(const Phys& s) noexcept {
    const std::uint64_t raw = p_.get(s.start, s.len);
    if (raw == ones(s.len)) return kNoValue;
    if (raw > s.max_valid) {
      out_of_range_ = true;
      return kNoValue;
    }
    return static_cast<double>(raw) * s.factor + s.offset;
  }
  /// The code, or s.invalid (flagged out of range) when it is neither valid nor s.invalid.
  [[nodiscard]] std::uint64_t code(const Code& s) noexcept {
    const std::uint64_t raw = p_.get(s.start, s.len);
    if (raw <= s.max_valid || raw == s.invalid) return raw;
    out_of_range_ = true;
    return s.invalid;
  }
  [[nodiscard]] std::uint64_t raw(unsigned start, unsigned len) const noexcept {
    return p_.get(start, len);
  }
  [[nodiscard]] bool bit(unsigned start) const noexcept { return p_.get(start, 1) != 0; }
  void flag_out_of_range() noexcept { out_of_range_ = true; }
  [[nodiscard]] std::uint8_t counter() const noexcept {
    return static_cast<std::uint8_t>(p_.get(0, 4));
  }
  [[nodiscard]] CanStatus status() const noexcept {
    return out_of_range_ ? CanStatus::kOutOfRange : CanStatus::kOk;
  }

 private:
  Payload p_;
  bool out_of_range_{false};
};

CanStatus check_frame(const CanFrame& f, std::uint32_t id) noexcept {
  if (!f.standard_data() || f.id() != id) return CanStatus::kWrongId;
  if (f.len != kCanMessageLen) return CanStatus::kWrongLength;
  if (f.data[7] != e2e_crc(id, f.data.data())) return CanStatus::kCrcMismatch;
  return CanStatus::kOk;
}

// ---- layouts (start bit | length, factor, offset, largest valid raw) ----

// RG_GuardState
constexpr Code kGsLevel{4, 2, 3, 3};
constexpr unsigned kGsLatched = 6, kGsChanged = 7, kGsLevelsStart = 8;
constexpr Code kGsWorstQuantity{38, 4, 14, kNoQuantity};
constexpr Code kGsWorstReason{42, 4, 9, kNoReason};
constexpr Code kGsResetStatus{46, 2, 3, 3};
constexpr unsigned kGsCommandSeqStart = 48, kGsCommandSeqLen = 8;
// RG_Heartbeat
constexpr Code kHbLoopState{4, 2, 3, 3};
constexpr unsigned kHbEscalated = 6;
constexpr unsigned kHbOverrunsStart = 8, kHbOverrunsLen = 16;
constexpr Phys kHbLatencyP99{24, 16, 1e-6, 0.0, 65534};
constexpr Phys kHbComputeP99{40, 12, 1e-6, 0.0, 4094};
constexpr Code kHbCanState{52, 2, 3, 3};
// RG_FilmSummary
constexpr Code kFsRegime{4, 3, 5, kRegimeInvalid};
constexpr Code kFsFilmNode{7, 7, 90, kNodeInvalid};
constexpr Phys kFsFilmRatioMin{14, 10, 0.02, 0.0, 1022};
constexpr Phys kFsFilmMin{24, 12, 2e-8, 0.0, 4094};
constexpr Phys kFsAsperityShare{36, 9, 0.002, 0.0, 500};
constexpr Phys kFsFrictionPower{45, 11, 1.0, 0.0, 2046};
// RG_SapphireRisk
constexpr Code kSrCriterion{4, 3, 4, kCriterionInvalid};
constexpr Phys kSrRiskIndex{8, 16, 1e-4, 0.0, 65534};
constexpr unsigned kSrRiskNodeStart = 24, kSrRiskNodeLen = 16;
constexpr std::uint64_t kSrRiskNodeNone = 65535;
constexpr Phys kSrHeatingRate{40, 16, 1e-3, 0.0, 65534};
// RG_SapphireThermal
constexpr Code kStThermalStatus{4, 4, 14, kThermalStatusInvalid};
constexpr Phys kStSurfaceTempMax{8, 16, 0.02, 0.0, 65534};
constexpr Phys kStThroughWallDelta{24, 16, 0.01, 0.0, 65534};
constexpr Phys kStStressRatio{40, 16, 1e-4, 0.0, 65534};
// RG_Wear
constexpr Phys kWrBoreWearRateMax{8, 16, 5e-15, 0.0, 65534};
constexpr Phys kWrBoreWearMax{24, 16, 1e-10, 0.0, 65534};
constexpr Phys kWrRingWear{40, 16, 1e-9, 0.0, 65534};
// TC_EngineState
constexpr Phys kEsCrankAngle{8, 17, 0.01, 0.0, 71999};
constexpr Phys kEsSpeed{25, 16, 0.25, 0.0, 65534};
// TC_Pressures
constexpr Phys kPrCylinder{8, 16, 500.0, 0.0, 65534};
constexpr Phys kPrIntake{24, 16, 10.0, 0.0, 65534};
constexpr Phys kPrRingBack{40, 16, 500.0, 0.0, 65534};
// TC_OilFilm
constexpr Phys kOfSuppliedFilm{8, 16, 1e-9, 0.0, 65534};
// TC_Temperatures (multiplexed by TT_Group)
constexpr unsigned kTtGroupStart = 4, kTtGroupLen = 4;
constexpr Phys kTtOil{8, 16, 0.01, 0.0, 65534};
constexpr Phys kTtCoolant{24, 16, 0.01, 0.0, 65534};
constexpr Phys kTtIntakeAir{40, 16, 0.01, 0.0, 65534};
constexpr unsigned kTtFirstStart = 8, kTtFirstLen = 7;
constexpr std::array<Phys, kTemperaturesPerFrame> kTtZone{
    Phys{15, 13, 0.1, 0.0, 8190}, Phys{28, 13, 0.1, 0.0, 8190}, Phys{41, 13, 0.1, 0.0, 8190}};
// TC_OperatorCommand
constexpr unsigned kOcCommandStart = 8, kOcCommandLen = 8;
constexpr unsigned kOcSequenceStart = 16, kOcSequenceLen = 32;

template <class E>
constexpr std::uint64_t u(E e) noexcept {
  return static_cast<std::uint64_t>(e);
}

}  // namespace

std::uint8_t e2e_crc(std::uint32_t id, const std::uint8_t* data) noexcept {
  std::array<std::uint8_t, 9> buf{};
  buf[0] = static_cast<std::uint8_t>(id & 0xFFU);
  buf[1] = static_cast<std::uint8_t>((id >> 8) & 0xFFU);
  std::memcpy(buf.data() + 2, data, 7);
  return crc8_sae_j1850(buf);
}

const char* can_status_name(CanStatus s) noexcept {
  switch (s) {
    case CanStatus::kOk:
      return "ok";
    case CanStatus::kSaturated:
      return "saturated";
    case CanStatus::kWrongId:
      return "wrong_id";
    case CanStatus::kWrongLength:
      return "wrong_length";
    case CanStatus::kCrcMismatch:
      return "crc_mismatch";
    case CanStatus::kOutOfRange:
      return "out_of_range";
    case CanStatus::kCounterRepeated:
      return "counter_repeated";
    case CanStatus::kCounterSkipped:
      return "counter_skipped";
    case CanStatus::kFramesLost:
      return "frames_lost";
  }
  return "unknown";
}

const char* can_message_name(std::uint32_t id) noexcept {
  switch (id) {
    case kIdGuardState:
      return "RG_GuardState";
    case kIdHeartbeat:
      return "RG_Heartbeat";
    case kIdOperatorCommand:
      return "TC_OperatorCommand";
    case kIdEngineState:
      return "TC_EngineState";
    case kIdPressures:
      return "TC_Pressures";
    case kIdOilFilm:
      return "TC_OilFilm";
    case kIdTemperatures:
      return "TC_Temperatures";
    case kIdFilmSummary:
      return "RG_FilmSummary";
    case kIdSapphireRisk:
      return "RG_SapphireRisk";
    case kIdSapphireThermal:
      return "RG_SapphireThermal";
    case kIdWear:
      return "RG_Wear";
    default:
      return nullptr;
  }
}

// ---- RG_GuardState ----

CanStatus encode(const GuardStateMsg& m, CanFrame& f) noexcept {
  Encoder e;
  e.code(kGsLevel, u(m.overall));
  e.bit(kGsLatched, m.latched);
  e.bit(kGsChanged, m.changed);
  for (unsigned i = 0; i < kCanQuantityCount; ++i) {
    e.code(Code{kGsLevelsStart + 2 * i, 2, 3, 3}, u(m.level[i]));
  }
  e.code(kGsWorstQuantity, m.worst_quantity);
  e.code(kGsWorstReason, m.worst_reason);
  e.code(kGsResetStatus, u(m.last_reset));
  e.count(kGsCommandSeqStart, kGsCommandSeqLen, m.command_sequence_lsb);
  return e.finish(kIdGuardState, m.counter, f);
}

CanStatus decode(const CanFrame& f, GuardStateMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdGuardState); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  m.overall = static_cast<CanLevel>(d.code(kGsLevel));
  m.latched = d.bit(kGsLatched);
  m.changed = d.bit(kGsChanged);
  for (unsigned i = 0; i < kCanQuantityCount; ++i) {
    m.level[i] = static_cast<CanLevel>(d.code(Code{kGsLevelsStart + 2 * i, 2, 3, 3}));
  }
  m.worst_quantity = static_cast<std::uint8_t>(d.code(kGsWorstQuantity));
  m.worst_reason = static_cast<std::uint8_t>(d.code(kGsWorstReason));
  m.last_reset = static_cast<CanResetStatus>(d.code(kGsResetStatus));
  m.command_sequence_lsb = static_cast<std::uint8_t>(d.raw(kGsCommandSeqStart, kGsCommandSeqLen));
  return d.status();
}

// ---- RG_Heartbeat ----

CanStatus encode(const HeartbeatMsg& m, CanFrame& f) noexcept {
  Encoder e;
  e.code(kHbLoopState, u(m.loop_state));
  e.bit(kHbEscalated, m.escalated);
  e.count(kHbOverrunsStart, kHbOverrunsLen, m.overruns);
  e.phys(kHbLatencyP99, m.latency_p99_s);
  e.phys(kHbComputeP99, m.compute_p99_s);
  e.code(kHbCanState, u(m.can_state));
  return e.finish(kIdHeartbeat, m.counter, f);
}

CanStatus decode(const CanFrame& f, HeartbeatMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdHeartbeat); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  m.loop_state = static_cast<CanLoopState>(d.code(kHbLoopState));
  m.escalated = d.bit(kHbEscalated);
  m.overruns = d.raw(kHbOverrunsStart, kHbOverrunsLen);
  m.latency_p99_s = d.phys(kHbLatencyP99);
  m.compute_p99_s = d.phys(kHbComputeP99);
  m.can_state = static_cast<ControllerState>(d.code(kHbCanState));
  return d.status();
}

// ---- RG_FilmSummary ----

CanStatus encode(const FilmSummaryMsg& m, CanFrame& f) noexcept {
  Encoder e;
  e.code(kFsRegime, m.regime);
  e.code(kFsFilmNode, m.film_ratio_node);
  e.phys(kFsFilmRatioMin, m.film_ratio_min);
  e.phys(kFsFilmMin, m.film_min_m);
  e.phys(kFsAsperityShare, m.asperity_share);
  e.phys(kFsFrictionPower, m.friction_power_W);
  return e.finish(kIdFilmSummary, m.counter, f);
}

CanStatus decode(const CanFrame& f, FilmSummaryMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdFilmSummary); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  m.regime = static_cast<std::uint8_t>(d.code(kFsRegime));
  m.film_ratio_node = static_cast<std::uint8_t>(d.code(kFsFilmNode));
  m.film_ratio_min = d.phys(kFsFilmRatioMin);
  m.film_min_m = d.phys(kFsFilmMin);
  m.asperity_share = d.phys(kFsAsperityShare);
  m.friction_power_W = d.phys(kFsFrictionPower);
  return d.status();
}

// ---- RG_SapphireRisk ----

CanStatus encode(const SapphireRiskMsg& m, CanFrame& f) noexcept {
  Encoder e;
  e.code(kSrCriterion, m.criterion);
  e.phys(kSrRiskIndex, m.risk_index);
  // -1 (no node) is the "none" code; any other negative or too large node becomes it too.
  std::uint64_t node = kSrRiskNodeNone;
  if (m.risk_node >= 0 && static_cast<std::uint64_t>(m.risk_node) < kSrRiskNodeNone) {
    node = static_cast<std::uint64_t>(m.risk_node);
  } else if (m.risk_node != -1) {
    e.mark_saturated();
  }
  e.count(kSrRiskNodeStart, kSrRiskNodeLen, node);
  e.phys(kSrHeatingRate, m.heating_rate_K_per_s);
  return e.finish(kIdSapphireRisk, m.counter, f);
}

CanStatus decode(const CanFrame& f, SapphireRiskMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdSapphireRisk); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  m.criterion = static_cast<std::uint8_t>(d.code(kSrCriterion));
  m.risk_index = d.phys(kSrRiskIndex);
  const std::uint64_t node = d.raw(kSrRiskNodeStart, kSrRiskNodeLen);
  m.risk_node = node == kSrRiskNodeNone ? -1 : static_cast<std::int32_t>(node);
  m.heating_rate_K_per_s = d.phys(kSrHeatingRate);
  return d.status();
}

// ---- RG_SapphireThermal ----

CanStatus encode(const SapphireThermalMsg& m, CanFrame& f) noexcept {
  Encoder e;
  e.code(kStThermalStatus, m.thermal_status);
  e.phys(kStSurfaceTempMax, m.surface_temperature_max_K);
  e.phys(kStThroughWallDelta, m.through_wall_delta_K);
  e.phys(kStStressRatio, m.stress_ratio);
  return e.finish(kIdSapphireThermal, m.counter, f);
}

CanStatus decode(const CanFrame& f, SapphireThermalMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdSapphireThermal); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  m.thermal_status = static_cast<std::uint8_t>(d.code(kStThermalStatus));
  m.surface_temperature_max_K = d.phys(kStSurfaceTempMax);
  m.through_wall_delta_K = d.phys(kStThroughWallDelta);
  m.stress_ratio = d.phys(kStStressRatio);
  return d.status();
}

// ---- RG_Wear ----

CanStatus encode(const WearMsg& m, CanFrame& f) noexcept {
  Encoder e;
  e.phys(kWrBoreWearRateMax, m.bore_wear_rate_max_m_per_s);
  e.phys(kWrBoreWearMax, m.bore_wear_max_m);
  e.phys(kWrRingWear, m.ring_wear_m);
  return e.finish(kIdWear, m.counter, f);
}

CanStatus decode(const CanFrame& f, WearMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdWear); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  m.bore_wear_rate_max_m_per_s = d.phys(kWrBoreWearRateMax);
  m.bore_wear_max_m = d.phys(kWrBoreWearMax);
  m.ring_wear_m = d.phys(kWrRingWear);
  return d.status();
}

// ---- TC_EngineState ----

CanStatus encode(const EngineStateMsg& m, CanFrame& f) noexcept {
  Encoder e;
  double crank = m.crank_deg;
  if (std::isfinite(crank)) {
    // Periodic: wrap into [0, 720), and a value that rounds up to 720.00 is 0.
    crank = std::fmod(crank, 720.0);
    if (crank < 0.0) crank += 720.0;
    if (std::round(crank / kEsCrankAngle.factor) > static_cast<double>(kEsCrankAngle.max_valid)) {
      crank = 0.0;
    }
  } else if (!std::isnan(crank)) {
    crank = kNoValue;  // ±inf has no place on a circle: invalid, flagged as saturation
    e.mark_saturated();
  }
  e.phys(kEsCrankAngle, crank);
  e.phys(kEsSpeed, m.speed_rpm);
  return e.finish(kIdEngineState, m.counter, f);
}

CanStatus decode(const CanFrame& f, EngineStateMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdEngineState); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  m.crank_deg = d.phys(kEsCrankAngle);
  m.speed_rpm = d.phys(kEsSpeed);
  return d.status();
}

// ---- TC_Pressures ----

CanStatus encode(const PressuresMsg& m, CanFrame& f) noexcept {
  Encoder e;
  e.phys(kPrCylinder, m.cylinder_pressure_Pa);
  e.phys(kPrIntake, m.intake_pressure_Pa);
  e.phys(kPrRingBack, m.ring_back_pressure_Pa);
  return e.finish(kIdPressures, m.counter, f);
}

CanStatus decode(const CanFrame& f, PressuresMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdPressures); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  m.cylinder_pressure_Pa = d.phys(kPrCylinder);
  m.intake_pressure_Pa = d.phys(kPrIntake);
  m.ring_back_pressure_Pa = d.phys(kPrRingBack);
  return d.status();
}

// ---- TC_OilFilm ----

CanStatus encode(const OilFilmMsg& m, CanFrame& f) noexcept {
  Encoder e;
  e.phys(kOfSuppliedFilm, m.supplied_film_m);
  return e.finish(kIdOilFilm, m.counter, f);
}

CanStatus decode(const CanFrame& f, OilFilmMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdOilFilm); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  m.supplied_film_m = d.phys(kOfSuppliedFilm);
  return d.status();
}

// ---- TC_Temperatures ----

CanStatus encode(const TemperaturesMsg& m, CanFrame& f) noexcept {
  Encoder e;
  switch (m.group) {
    case TemperatureGroup::kFluids:
      e.phys(kTtOil, m.oil_K);
      e.phys(kTtCoolant, m.coolant_K);
      e.phys(kTtIntakeAir, m.intake_air_K);
      break;
    case TemperatureGroup::kIrZones:
    case TemperatureGroup::kBore:
      if (m.first_index > ones(kTtFirstLen)) return CanStatus::kOutOfRange;
      e.count(kTtFirstStart, kTtFirstLen, m.first_index);
      for (std::size_t k = 0; k < kTemperaturesPerFrame; ++k) e.phys(kTtZone[k], m.zone_K[k]);
      break;
    default:
      return CanStatus::kOutOfRange;
  }
  e.count(kTtGroupStart, kTtGroupLen, u(m.group));
  return e.finish(kIdTemperatures, m.counter, f);
}

CanStatus decode(const CanFrame& f, TemperaturesMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdTemperatures); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  m.group = static_cast<TemperatureGroup>(d.raw(kTtGroupStart, kTtGroupLen));
  m.oil_K = m.coolant_K = m.intake_air_K = kNoValue;
  m.first_index = 0;
  m.zone_K = {kNoValue, kNoValue, kNoValue};
  switch (m.group) {
    case TemperatureGroup::kFluids:
      m.oil_K = d.phys(kTtOil);
      m.coolant_K = d.phys(kTtCoolant);
      m.intake_air_K = d.phys(kTtIntakeAir);
      break;
    case TemperatureGroup::kIrZones:
    case TemperatureGroup::kBore:
      m.first_index = static_cast<std::uint8_t>(d.raw(kTtFirstStart, kTtFirstLen));
      for (std::size_t k = 0; k < kTemperaturesPerFrame; ++k) m.zone_K[k] = d.phys(kTtZone[k]);
      break;
    default:
      d.flag_out_of_range();
      break;  // unknown group: nothing in it is usable
  }
  return d.status();
}

// ---- TC_OperatorCommand ----

CanStatus encode(const OperatorCommandMsg& m, CanFrame& f) noexcept {
  if (u(m.command) > u(OperatorCommandCode::kAckAlarm)) return CanStatus::kOutOfRange;
  Encoder e;
  e.count(kOcCommandStart, kOcCommandLen, u(m.command));
  e.count(kOcSequenceStart, kOcSequenceLen, m.sequence);
  return e.finish(kIdOperatorCommand, m.counter, f);
}

CanStatus decode(const CanFrame& f, OperatorCommandMsg& m) noexcept {
  if (const CanStatus s = check_frame(f, kIdOperatorCommand); s != CanStatus::kOk) return s;
  Decoder d(f);
  m.counter = d.counter();
  const std::uint64_t code = d.raw(kOcCommandStart, kOcCommandLen);
  if (code > u(OperatorCommandCode::kAckAlarm)) {
    d.flag_out_of_range();  // an unknown command never executes
    m.command = OperatorCommandCode::kNone;
  } else {
    m.command = static_cast<OperatorCommandCode>(code);
  }
  m.sequence = static_cast<std::uint32_t>(d.raw(kOcSequenceStart, kOcSequenceLen));
  return d.status();
}

// ---- counter check ----

CounterMonitor::CounterMonitor(std::uint8_t max_step) noexcept
    : max_step_(max_step < 1    ? std::uint8_t{1}
                : max_step > 14 ? std::uint8_t{14}
                                : max_step) {}

CanStatus CounterMonitor::check(std::uint8_t counter) noexcept {
  counter &= 0x0FU;
  if (!has_reference_) {
    has_reference_ = true;
    reference_ = counter;
    ++accepted_;
    return CanStatus::kOk;
  }
  const unsigned step = (static_cast<unsigned>(counter) - reference_) & 0x0FU;
  const CounterCheck c = check_alive_counter(reference_, counter, max_step_);
  switch (c) {
    case CounterCheck::kOk:
      reference_ = counter;
      ++accepted_;
      return CanStatus::kOk;
    case CounterCheck::kLost:
      reference_ = counter;
      ++accepted_;
      lost_ += step - 1U;
      return CanStatus::kFramesLost;
    case CounterCheck::kRepeated:
      ++repeated_;
      return CanStatus::kCounterRepeated;
    case CounterCheck::kJump:
      reference_ = counter;
      ++skipped_;
      return CanStatus::kCounterSkipped;
  }
  return CanStatus::kCounterSkipped;
}

}  // namespace ringguard::bus
