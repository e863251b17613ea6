// The CAN codec (bus/can_codec.hpp) against hand-computed frames from the DBC layout, an
// independent bit-at-a-time CRC-8 SAE J1850, and its own documented rules (round trip within
// half a resolution step, saturation, NaN as the invalid raw value, rejection of corrupted
// CRCs and of skipped / repeated counters). The DBC itself is checked against the codec by
// tests/integration/test_can_dbc_crosscheck.py (canmatrix).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "no_alloc.hpp"
#include "ringguard/bus/can_codec.hpp"
#include "ringguard/bus/e2e.hpp"
#include "rng.hpp"

namespace {

using namespace ringguard::bus;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Independent CRC-8 SAE J1850: bit by bit, MSB first, poly 0x1D, init 0xFF, xor-out 0xFF.
std::uint8_t crc_bitwise(const std::vector<std::uint8_t>& data) {
  unsigned crc = 0xFF;
  for (std::uint8_t byte : data) {
    for (int bit = 7; bit >= 0; --bit) {
      const unsigned in = (byte >> bit) & 1U;
      const unsigned top = (crc >> 7) & 1U;
      crc = (crc << 1) & 0xFFU;
      if ((top ^ in) != 0U) crc ^= 0x1DU;
    }
  }
  return static_cast<std::uint8_t>(crc ^ 0xFFU);
}

CanFrame frame_of(std::uint32_t id, std::array<std::uint8_t, 8> bytes) {
  CanFrame f;
  f.can_id = id;
  f.len = 8;
  for (std::size_t i = 0; i < 8; ++i) f.data[i] = bytes[i];
  return f;
}

// Re-seals a hand-edited payload with a correct E2E CRC (computed independently).
void reseal(CanFrame& f) {
  std::vector<std::uint8_t> d{static_cast<std::uint8_t>(f.can_id & 0xFF),
                              static_cast<std::uint8_t>(f.can_id >> 8)};
  for (int i = 0; i < 7; ++i) d.push_back(f.data[i]);
  f.data[7] = crc_bitwise(d);
}

// |a − e| ≤ step/2 (plus rounding of the step itself); NaN only matches NaN.
::testing::AssertionResult WithinHalfStep(double actual, double expected, double step) {
  if (std::isnan(expected)) {
    return std::isnan(actual) ? ::testing::AssertionSuccess()
                              : ::testing::AssertionFailure() << actual << " is not NaN";
  }
  if (std::fabs(actual - expected) <= 0.5 * step * (1 + 1e-9)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual << " vs " << expected << " (step " << step << ")";
}

TEST(CanE2e, Crc8CheckValueAndAutosarVectors) {
  // The published J1850 check value and the AUTOSAR SWS CRC Library examples.
  const std::vector<std::uint8_t> check{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc8_sae_j1850(check), 0x4B);
  EXPECT_EQ(crc_bitwise(check), 0x4B);  // the test's own reference agrees
  EXPECT_EQ(crc8_sae_j1850(std::vector<std::uint8_t>{0x00, 0x00, 0x00, 0x00}), 0x59);
  EXPECT_EQ(crc8_sae_j1850(std::vector<std::uint8_t>{0xF2, 0x01, 0x83}), 0x37);
  EXPECT_EQ(crc8_sae_j1850(std::vector<std::uint8_t>{0x0F, 0xAA, 0x00, 0x55}), 0x79);
  EXPECT_EQ(crc8_sae_j1850(std::vector<std::uint8_t>{0x00, 0xFF, 0x55, 0x11}), 0xB8);
  EXPECT_EQ(crc8_sae_j1850(std::vector<std::uint8_t>{0x92, 0x6B, 0x55}), 0x8C);
  EXPECT_EQ(crc8_sae_j1850(std::vector<std::uint8_t>{0xFF, 0xFF, 0xFF, 0xFF}), 0x74);
}

TEST(CanE2e, CrcCoversDataIdThenBytesZeroToSix) {
  auto rng = ringguard::test::test_rng();
  for (int n = 0; n < 200; ++n) {
    std::array<std::uint8_t, 8> d{};
    for (auto& b : d) b = static_cast<std::uint8_t>(rng());
    const std::uint32_t id = static_cast<std::uint32_t>(rng() % 0x800);
    std::vector<std::uint8_t> ref{static_cast<std::uint8_t>(id & 0xFF),
                                  static_cast<std::uint8_t>(id >> 8)};
    ref.insert(ref.end(), d.begin(), d.begin() + 7);
    ASSERT_EQ(e2e_crc(id, d.data()), crc_bitwise(ref)) << "id " << id;
  }
}

// TC_EngineState by hand from the DBC: counter 5 (bits 0-3), ES_CrankAngle 123.45° → raw
// 12345 at bit 8 (17 bits), ES_Speed 1500 rpm → raw 6000 at bit 25 (16 bits):
//   word = 5 | 12345 << 8 | 6000 << 25 → 05 39 30 E0 2E 00 00, CRC over 00 01 05 39 30 E0 2E 00 00
//   (data ID 0x100 low byte first) = 0x9A (bitwise CRC, computed outside this code base).
TEST(CanCodec, EngineStateMatchesHandComputedFrame) {
  EngineStateMsg m;
  m.counter = 5;
  m.crank_deg = 123.45;
  m.speed_rpm = 1500.0;
  CanFrame f;
  ASSERT_EQ(encode(m, f), CanStatus::kOk);
  EXPECT_EQ(f, frame_of(0x100, {0x05, 0x39, 0x30, 0xE0, 0x2E, 0x00, 0x00, 0x9A}));
  EngineStateMsg back;
  ASSERT_EQ(decode(f, back), CanStatus::kOk);
  EXPECT_EQ(back.counter, 5);
  EXPECT_NEAR(back.crank_deg, 123.45, 1e-9);
  EXPECT_EQ(back.speed_rpm, 1500.0);
}

// RG_GuardState by hand: counter 0xA, GS_Level ALARM (2) at bits 4-5, GS_Changed bit 7 →
// byte 0 = 0xAA; GS_L_FilmRatio ALARM (bits 8-9), GS_L_AsperityShare WARN (10-11) → byte 1 =
// 0x06; GS_ResetStatus "none" (3) at bits 46-47 → byte 5 = 0xC0; GS_CommandSeq 0x42 = byte 6;
// CRC over A0 00 AA 06 00 00 00 C0 42 = 0x95.
TEST(CanCodec, GuardStateMatchesHandComputedFrame) {
  GuardStateMsg m;
  m.counter = 0xA;
  m.overall = CanLevel::kAlarm;
  m.changed = true;
  m.level[0] = CanLevel::kAlarm;
  m.level[1] = CanLevel::kWarn;
  m.worst_quantity = 0;
  m.worst_reason = 0;
  m.command_sequence_lsb = 0x42;
  CanFrame f;
  ASSERT_EQ(encode(m, f), CanStatus::kOk);
  EXPECT_EQ(f, frame_of(0x0A0, {0xAA, 0x06, 0x00, 0x00, 0x00, 0xC0, 0x42, 0x95}));
}

template <class Msg>
Msg round_trip(const Msg& m, CanStatus expect = CanStatus::kOk) {
  CanFrame f;
  EXPECT_EQ(encode(m, f), expect);
  EXPECT_EQ(f.can_id, can_id_of<Msg>());
  EXPECT_EQ(f.len, 8);
  EXPECT_FALSE(f.fd);
  Msg back;
  EXPECT_EQ(decode(f, back), CanStatus::kOk);
  EXPECT_EQ(back.counter, m.counter);
  return back;
}

TEST(CanCodec, RoundTripEveryMessage) {
  {
    GuardStateMsg m;
    m.counter = 3;
    m.overall = CanLevel::kShutdown;
    m.latched = true;
    m.changed = false;
    for (std::size_t i = 0; i < kCanQuantityCount; ++i) m.level[i] = static_cast<CanLevel>(i % 4);
    m.worst_quantity = 14;
    m.worst_reason = 8;
    m.last_reset = CanResetStatus::kCausePersists;
    m.command_sequence_lsb = 0xFE;
    const auto b = round_trip(m);
    EXPECT_EQ(b.overall, m.overall);
    EXPECT_EQ(b.latched, m.latched);
    EXPECT_EQ(b.changed, m.changed);
    EXPECT_EQ(b.level, m.level);
    EXPECT_EQ(b.worst_quantity, m.worst_quantity);
    EXPECT_EQ(b.worst_reason, m.worst_reason);
    EXPECT_EQ(b.last_reset, m.last_reset);
    EXPECT_EQ(b.command_sequence_lsb, m.command_sequence_lsb);
  }
  {
    HeartbeatMsg m;
    m.counter = 15;
    m.loop_state = CanLoopState::kActive;
    m.escalated = true;
    m.overruns = 1234;
    m.latency_p99_s = 23.4e-6;
    m.compute_p99_s = 1.234e-3;
    m.can_state = ControllerState::kErrorPassive;
    const auto b = round_trip(m);
    EXPECT_EQ(b.loop_state, m.loop_state);
    EXPECT_EQ(b.escalated, m.escalated);
    EXPECT_EQ(b.overruns, m.overruns);
    EXPECT_TRUE(WithinHalfStep(b.latency_p99_s, m.latency_p99_s, 1e-6));
    EXPECT_TRUE(WithinHalfStep(b.compute_p99_s, m.compute_p99_s, 1e-6));
    EXPECT_EQ(b.can_state, m.can_state);
  }
  {
    FilmSummaryMsg m;
    m.counter = 7;
    m.regime = 4;
    m.film_ratio_node = 90;
    m.film_ratio_min = 1.234;
    m.film_min_m = 0.4567e-6;
    m.asperity_share = 0.3333;
    m.friction_power_W = 412.6;
    const auto b = round_trip(m);
    EXPECT_EQ(b.regime, 4);
    EXPECT_EQ(b.film_ratio_node, 90);
    EXPECT_TRUE(WithinHalfStep(b.film_ratio_min, m.film_ratio_min, 0.02));
    EXPECT_TRUE(WithinHalfStep(b.film_min_m, m.film_min_m, 2e-8));
    EXPECT_TRUE(WithinHalfStep(b.asperity_share, m.asperity_share, 0.002));
    EXPECT_TRUE(WithinHalfStep(b.friction_power_W, m.friction_power_W, 1.0));
  }
  {
    SapphireRiskMsg m;
    m.counter = 1;
    m.criterion = 2;
    m.risk_index = 0.77565;
    m.risk_node = 21959;
    m.heating_rate_K_per_s = 3.4567;
    const auto b = round_trip(m);
    EXPECT_EQ(b.criterion, 2);
    EXPECT_TRUE(WithinHalfStep(b.risk_index, m.risk_index, 1e-4));
    EXPECT_EQ(b.risk_node, 21959);
    EXPECT_TRUE(WithinHalfStep(b.heating_rate_K_per_s, m.heating_rate_K_per_s, 1e-3));
    m.risk_node = -1;  // no node
    EXPECT_EQ(round_trip(m).risk_node, -1);
  }
  {
    SapphireThermalMsg m;
    m.counter = 9;
    m.thermal_status = 5;
    m.surface_temperature_max_K = 413.15;
    m.through_wall_delta_K = 61.237;
    m.stress_ratio = 0.8765;
    const auto b = round_trip(m);
    EXPECT_EQ(b.thermal_status, 5);
    EXPECT_TRUE(WithinHalfStep(b.surface_temperature_max_K, m.surface_temperature_max_K, 0.02));
    EXPECT_TRUE(WithinHalfStep(b.through_wall_delta_K, m.through_wall_delta_K, 0.01));
    EXPECT_TRUE(WithinHalfStep(b.stress_ratio, m.stress_ratio, 1e-4));
  }
  {
    WearMsg m;
    m.counter = 2;
    m.bore_wear_rate_max_m_per_s = 2.5e-12;
    m.bore_wear_max_m = 0.123e-6;
    m.ring_wear_m = 12.3e-6;
    const auto b = round_trip(m);
    EXPECT_TRUE(WithinHalfStep(b.bore_wear_rate_max_m_per_s, 2.5e-12, 5e-15));
    EXPECT_TRUE(WithinHalfStep(b.bore_wear_max_m, 0.123e-6, 1e-10));
    EXPECT_TRUE(WithinHalfStep(b.ring_wear_m, 12.3e-6, 1e-9));
  }
  {
    EngineStateMsg m;
    m.counter = 0;
    m.crank_deg = 719.99;
    m.speed_rpm = 1499.87;
    const auto b = round_trip(m);
    EXPECT_TRUE(WithinHalfStep(b.crank_deg, 719.99, 0.01));
    EXPECT_TRUE(WithinHalfStep(b.speed_rpm, 1499.87, 0.25));
  }
  {
    PressuresMsg m;
    m.counter = 4;
    m.cylinder_pressure_Pa = 2.1234e6;
    m.intake_pressure_Pa = 101325.0;
    m.ring_back_pressure_Pa = 1.5e6;
    const auto b = round_trip(m);
    EXPECT_TRUE(WithinHalfStep(b.cylinder_pressure_Pa, m.cylinder_pressure_Pa, 500.0));
    EXPECT_TRUE(WithinHalfStep(b.intake_pressure_Pa, m.intake_pressure_Pa, 10.0));
    EXPECT_TRUE(WithinHalfStep(b.ring_back_pressure_Pa, m.ring_back_pressure_Pa, 500.0));
  }
  {
    OilFilmMsg m;
    m.counter = 5;
    m.supplied_film_m = 0.3e-6;  // raw 300 = 0x012C at bits 8…23 (1 nm per bit)
    CanFrame f;
    ASSERT_EQ(encode(m, f), CanStatus::kOk);
    EXPECT_EQ(f.can_id, 0x102U);
    const std::array<std::uint8_t, 7> want{0x05, 0x2C, 0x01, 0, 0, 0, 0};
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(f.data[i], want[i]) << "byte " << i;
    const auto b = round_trip(m);
    EXPECT_TRUE(WithinHalfStep(b.supplied_film_m, m.supplied_film_m, 1e-9));
    m.supplied_film_m = kNoValue;
    EXPECT_TRUE(std::isnan(round_trip(m).supplied_film_m));
  }
  {
    TemperaturesMsg m;
    m.counter = 11;
    m.group = TemperatureGroup::kFluids;
    m.oil_K = 353.15;
    m.coolant_K = 333.157;
    m.intake_air_K = 300.15;
    const auto b = round_trip(m);
    EXPECT_EQ(b.group, TemperatureGroup::kFluids);
    EXPECT_TRUE(WithinHalfStep(b.oil_K, m.oil_K, 0.01));
    EXPECT_TRUE(WithinHalfStep(b.coolant_K, m.coolant_K, 0.01));
    EXPECT_TRUE(WithinHalfStep(b.intake_air_K, m.intake_air_K, 0.01));
    for (const TemperatureGroup g : {TemperatureGroup::kIrZones, TemperatureGroup::kBore}) {
      TemperaturesMsg z;
      z.counter = 12;
      z.group = g;
      z.first_index = 78;
      z.zone_K = {400.04, 773.15, kNaN};  // the last slot past zone 79: invalid
      const auto c = round_trip(z);
      EXPECT_EQ(c.group, g);
      EXPECT_EQ(c.first_index, 78);
      EXPECT_TRUE(WithinHalfStep(c.zone_K[0], 400.04, 0.1));
      EXPECT_TRUE(WithinHalfStep(c.zone_K[1], 773.15, 0.1));
      EXPECT_TRUE(std::isnan(c.zone_K[2]));
      EXPECT_TRUE(std::isnan(c.oil_K));  // not in this group
    }
  }
  {
    OperatorCommandMsg m;
    m.counter = 6;
    m.command = OperatorCommandCode::kReset;
    m.sequence = 0xDEADBEEF;
    const auto b = round_trip(m);
    EXPECT_EQ(b.command, OperatorCommandCode::kReset);
    EXPECT_EQ(b.sequence, 0xDEADBEEFU);
  }
}

TEST(CanCodec, RandomValuesRoundTripWithinHalfAStep) {
  auto rng = ringguard::test::test_rng();
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    FilmSummaryMsg m;
    m.counter = static_cast<std::uint8_t>(n & 15);
    m.film_ratio_min = 20.44 * u01(rng);
    m.film_min_m = 81.88e-6 * u01(rng);
    m.asperity_share = u01(rng);
    m.friction_power_W = 2046.0 * u01(rng);
    const auto b = round_trip(m);
    ASSERT_TRUE(WithinHalfStep(b.film_ratio_min, m.film_ratio_min, 0.02));
    ASSERT_TRUE(WithinHalfStep(b.film_min_m, m.film_min_m, 2e-8));
    ASSERT_TRUE(WithinHalfStep(b.asperity_share, m.asperity_share, 0.002));
    ASSERT_TRUE(WithinHalfStep(b.friction_power_W, m.friction_power_W, 1.0));
    PressuresMsg p;
    p.cylinder_pressure_Pa = 32.767e6 * u01(rng);
    p.intake_pressure_Pa = 655.34e3 * u01(rng);
    p.ring_back_pressure_Pa = 32.767e6 * u01(rng);
    const auto q = round_trip(p);
    ASSERT_TRUE(WithinHalfStep(q.cylinder_pressure_Pa, p.cylinder_pressure_Pa, 500.0));
    ASSERT_TRUE(WithinHalfStep(q.intake_pressure_Pa, p.intake_pressure_Pa, 10.0));
    ASSERT_TRUE(WithinHalfStep(q.ring_back_pressure_Pa, p.ring_back_pressure_Pa, 500.0));
  }
}

TEST(CanCodec, OutOfRangeValuesSaturateOnEncode) {
  FilmSummaryMsg m;
  m.regime = 1;
  m.film_ratio_node = 3;
  m.film_ratio_min = 55.0;    // > 20.44
  m.film_min_m = -1e-6;       // < 0
  m.asperity_share = 1.5;     // > 1
  m.friction_power_W = kInf;  // > 2046
  const auto b = round_trip(m, CanStatus::kSaturated);
  EXPECT_DOUBLE_EQ(b.film_ratio_min, 1022 * 0.02);
  EXPECT_EQ(b.film_min_m, 0.0);
  EXPECT_DOUBLE_EQ(b.asperity_share, 1.0);
  EXPECT_DOUBLE_EQ(b.friction_power_W, 2046.0);

  // +inf risk index (the model's "invalid view" fails toward alarm) reads as the maximum.
  SapphireRiskMsg r;
  r.criterion = 0;
  r.risk_index = kInf;
  r.risk_node = 70000;  // beyond 65534: "no node", flagged
  r.heating_rate_K_per_s = 1e9;
  const auto rb = round_trip(r, CanStatus::kSaturated);
  EXPECT_DOUBLE_EQ(rb.risk_index, 6.5534);
  EXPECT_EQ(rb.risk_node, -1);
  EXPECT_DOUBLE_EQ(rb.heating_rate_K_per_s, 65.534);

  HeartbeatMsg h;
  h.overruns = 1'000'000;  // counts saturate at the field's maximum
  h.latency_p99_s = 0.5;
  h.compute_p99_s = 0.0;
  const auto hb = round_trip(h, CanStatus::kSaturated);
  EXPECT_EQ(hb.overruns, 65535U);
  EXPECT_DOUBLE_EQ(hb.latency_p99_s, 0.065534);

  // An out-of-table guard level encodes as SHUTDOWN (fail-safe), a bad regime as invalid.
  GuardStateMsg g;
  g.overall = static_cast<CanLevel>(9);
  EXPECT_EQ(round_trip(g, CanStatus::kSaturated).overall, CanLevel::kShutdown);
  FilmSummaryMsg bad_regime;
  bad_regime.regime = 6;
  bad_regime.film_ratio_node = 91;
  const auto br = round_trip(bad_regime, CanStatus::kSaturated);
  EXPECT_EQ(br.regime, kRegimeInvalid);
  EXPECT_EQ(br.film_ratio_node, kNodeInvalid);
}

TEST(CanCodec, NaNTravelsAsTheInvalidRawValue) {
  PressuresMsg p;  // defaults: all NaN
  CanFrame f;
  ASSERT_EQ(encode(p, f), CanStatus::kOk);
  // Each 16-bit pressure is all ones.
  EXPECT_EQ(f.data[1], 0xFF);
  EXPECT_EQ(f.data[2], 0xFF);
  EXPECT_EQ(f.data[3], 0xFF);
  EXPECT_EQ(f.data[4], 0xFF);
  EXPECT_EQ(f.data[5], 0xFF);
  EXPECT_EQ(f.data[6], 0xFF);
  PressuresMsg back;
  back.cylinder_pressure_Pa = 1.0;
  ASSERT_EQ(decode(f, back), CanStatus::kOk);
  EXPECT_TRUE(std::isnan(back.cylinder_pressure_Pa));
  EXPECT_TRUE(std::isnan(back.intake_pressure_Pa));
  EXPECT_TRUE(std::isnan(back.ring_back_pressure_Pa));

  EngineStateMsg e;
  e.crank_deg = kInf;  // no place on the circle: invalid, flagged
  e.speed_rpm = kNaN;
  ASSERT_EQ(encode(e, f), CanStatus::kSaturated);
  EngineStateMsg eb;
  ASSERT_EQ(decode(f, eb), CanStatus::kOk);
  EXPECT_TRUE(std::isnan(eb.crank_deg));
  EXPECT_TRUE(std::isnan(eb.speed_rpm));
}

TEST(CanCodec, CrankAngleWrapsModulo720) {
  EngineStateMsg e;
  e.speed_rpm = 0.0;
  for (const auto& [in, out] : std::vector<std::pair<double, double>>{
           {725.0, 5.0}, {-10.0, 710.0}, {1440.5, 0.5}, {719.996, 0.0}, {720.0, 0.0}}) {
    e.crank_deg = in;
    const auto b = round_trip(e);
    EXPECT_TRUE(WithinHalfStep(b.crank_deg, out, 0.01)) << "in " << in;
  }
}

TEST(CanCodec, DecodeRejectsWrongIdLengthAndFrameKind) {
  WearMsg w;
  w.bore_wear_max_m = 1e-7;
  CanFrame f;
  ASSERT_EQ(encode(w, f), CanStatus::kOk);
  FilmSummaryMsg other;
  EXPECT_EQ(decode(f, other), CanStatus::kWrongId);
  WearMsg out;
  CanFrame g = f;
  g.len = 7;
  EXPECT_EQ(decode(g, out), CanStatus::kWrongLength);
  g = f;
  g.can_id |= kCanEffFlag;
  EXPECT_EQ(decode(g, out), CanStatus::kWrongId);
  g = f;
  g.can_id |= kCanRtrFlag;
  EXPECT_EQ(decode(g, out), CanStatus::kWrongId);
  g = f;
  g.fd = true;
  EXPECT_EQ(decode(g, out), CanStatus::kWrongId);
  g = f;
  g.can_id = kCanErrFlag | kIdWear;
  EXPECT_EQ(decode(g, out), CanStatus::kWrongId);
}

TEST(CanCodec, EverySingleBitFlipFailsTheCrc) {
  SapphireThermalMsg m;
  m.thermal_status = 0;
  m.surface_temperature_max_K = 400.0;
  m.through_wall_delta_K = 12.0;
  m.stress_ratio = 0.5;
  CanFrame f;
  ASSERT_EQ(encode(m, f), CanStatus::kOk);
  for (int bit = 0; bit < 64; ++bit) {
    CanFrame g = f;
    g.data[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
    SapphireThermalMsg out;
    out.stress_ratio = -1.0;
    ASSERT_EQ(decode(g, out), CanStatus::kCrcMismatch) << "bit " << bit;
    ASSERT_EQ(out.stress_ratio, -1.0) << "outputs must stay untouched";
  }
}

TEST(CanCodec, SamePayloadUnderAnotherIdFailsTheCrc) {
  // The data ID in the CRC: a frame copied onto another identifier is not accepted.
  PressuresMsg p;
  p.cylinder_pressure_Pa = 1e6;
  p.intake_pressure_Pa = 1e5;
  p.ring_back_pressure_Pa = 2e5;
  CanFrame f;
  ASSERT_EQ(encode(p, f), CanStatus::kOk);
  f.can_id = kIdEngineState;
  EngineStateMsg e;
  EXPECT_EQ(decode(f, e), CanStatus::kCrcMismatch);
}

TEST(CanCodec, RawValuesOutsideTheRangeDecodeAsInvalid) {
  // Hand-made frames with a good CRC but raw values the DBC does not allow.
  // TC_EngineState crank raw 72000 (= 720.00°, outside [0, 720)).
  CanFrame f = frame_of(kIdEngineState, {0x00, 0, 0, 0, 0, 0, 0, 0});
  const std::uint64_t word = 72000ULL << 8 | 6000ULL << 25;
  for (int i = 0; i < 7; ++i) f.data[i] = static_cast<std::uint8_t>(word >> (8 * i));
  reseal(f);
  EngineStateMsg e;
  EXPECT_EQ(decode(f, e), CanStatus::kOutOfRange);
  EXPECT_TRUE(std::isnan(e.crank_deg));
  EXPECT_EQ(e.speed_rpm, 1500.0);  // the other field is still decoded

  // RG_FilmSummary regime raw 6 (not in VAL_) and asperity share raw 501 (> 1.0).
  CanFrame g = frame_of(kIdFilmSummary, {});
  const std::uint64_t w2 = 6ULL << 4 | 5ULL << 7 | 501ULL << 36;
  for (int i = 0; i < 7; ++i) g.data[i] = static_cast<std::uint8_t>(w2 >> (8 * i));
  reseal(g);
  FilmSummaryMsg fs;
  EXPECT_EQ(decode(g, fs), CanStatus::kOutOfRange);
  EXPECT_EQ(fs.regime, kRegimeInvalid);
  EXPECT_EQ(fs.film_ratio_node, 5);
  EXPECT_TRUE(std::isnan(fs.asperity_share));

  // An unknown command code never executes; an unknown temperature group is unusable.
  CanFrame c = frame_of(kIdOperatorCommand, {0x01, 0x07, 0x01, 0, 0, 0, 0, 0});
  reseal(c);
  OperatorCommandMsg oc;
  oc.command = OperatorCommandCode::kReset;
  EXPECT_EQ(decode(c, oc), CanStatus::kOutOfRange);
  EXPECT_EQ(oc.command, OperatorCommandCode::kNone);
  EXPECT_EQ(oc.sequence, 1U);
  CanFrame t = frame_of(kIdTemperatures, {0x30, 0x11, 0x22, 0, 0, 0, 0, 0});
  reseal(t);
  TemperaturesMsg tm;
  EXPECT_EQ(decode(t, tm), CanStatus::kOutOfRange);
  EXPECT_TRUE(std::isnan(tm.oil_K) && std::isnan(tm.zone_K[0]));

  // Encode refuses what it cannot represent at all (frame untouched).
  CanFrame untouched;
  TemperaturesMsg bad;
  bad.group = static_cast<TemperatureGroup>(5);
  EXPECT_EQ(encode(bad, untouched), CanStatus::kOutOfRange);
  bad.group = TemperatureGroup::kIrZones;
  bad.first_index = 128;
  EXPECT_EQ(encode(bad, untouched), CanStatus::kOutOfRange);
  OperatorCommandMsg bad_cmd;
  bad_cmd.command = static_cast<OperatorCommandCode>(4);
  EXPECT_EQ(encode(bad_cmd, untouched), CanStatus::kOutOfRange);
  EXPECT_EQ(untouched.len, 0);
}

TEST(CanCounter, MonitorAcceptsSequenceRejectsRepeatAndSkip) {
  CounterMonitor mon;                        // max_step 1
  EXPECT_EQ(mon.check(14), CanStatus::kOk);  // first frame: reference
  EXPECT_EQ(mon.check(15), CanStatus::kOk);
  EXPECT_EQ(mon.check(0), CanStatus::kOk);  // wraps
  EXPECT_EQ(mon.check(0), CanStatus::kCounterRepeated);
  EXPECT_EQ(mon.check(2), CanStatus::kCounterSkipped);  // 1 missing
  EXPECT_EQ(mon.check(3), CanStatus::kOk);              // resynchronised on 2
  EXPECT_EQ(mon.accepted(), 4U);
  EXPECT_EQ(mon.repeated(), 1U);
  EXPECT_EQ(mon.skipped(), 1U);

  CounterMonitor tolerant(3);
  EXPECT_EQ(tolerant.check(5), CanStatus::kOk);
  EXPECT_EQ(tolerant.check(7), CanStatus::kFramesLost);
  EXPECT_EQ(tolerant.lost(), 1U);
  EXPECT_EQ(tolerant.check(11), CanStatus::kCounterSkipped);  // +4 > 3
  tolerant.reset();
  EXPECT_EQ(tolerant.check(11), CanStatus::kOk);
}

TEST(CanCounter, DecodeCheckedRejectsCorruptSkippedAndRepeatedFrames) {
  CounterMonitor mon;
  EngineStateMsg m;
  m.crank_deg = 10.0;
  m.speed_rpm = 1000.0;
  const auto frame = [&](std::uint8_t counter) {
    m.counter = counter;
    CanFrame f;
    EXPECT_EQ(encode(m, f), CanStatus::kOk);
    return f;
  };
  EngineStateMsg out;
  EXPECT_EQ(decode_checked(frame(0), out, mon), CanStatus::kOk);
  EXPECT_EQ(decode_checked(frame(1), out, mon), CanStatus::kOk);
  EXPECT_EQ(decode_checked(frame(1), out, mon), CanStatus::kCounterRepeated);
  CanFrame corrupt = frame(2);
  corrupt.data[2] ^= 0x10;
  EXPECT_EQ(decode_checked(corrupt, out, mon), CanStatus::kCrcMismatch);
  // The corrupt frame did not advance the monitor: counter 2 is still the next in sequence.
  EXPECT_EQ(decode_checked(frame(2), out, mon), CanStatus::kOk);
  out.crank_deg = -1.0;
  EXPECT_EQ(decode_checked(frame(4), out, mon), CanStatus::kCounterSkipped);
  EXPECT_EQ(out.crank_deg, -1.0);  // rejected: output untouched
  EXPECT_EQ(decode_checked(frame(5), out, mon), CanStatus::kOk);
  EXPECT_EQ(out.counter, 5);
}

TEST(CanCodec, EncodeAndDecodeAllocateNothing) {
  GuardStateMsg g;
  FilmSummaryMsg fs;
  fs.film_ratio_min = 2.0;
  TemperaturesMsg t;
  t.group = TemperatureGroup::kIrZones;
  CanFrame f;
  CounterMonitor mon;
  {
    ringguard::test::NoAllocationScope guard("CAN encode/decode");
    for (int i = 0; i < 100; ++i) {
      g.counter = static_cast<std::uint8_t>(i & 15);
      (void)encode(g, f);
      (void)decode_checked(f, g, mon);
      (void)encode(fs, f);
      (void)decode(f, fs);
      (void)encode(t, f);
      (void)decode(f, t);
    }
  }
}

}  // namespace
