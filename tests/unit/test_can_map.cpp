// rt/can_map.hpp: the loop's records onto the DBC's messages and the test cell's CAN inputs
// into the mailbox. Checked through the bus codec (encode → frame → decode: what the test
// cell's controller would read) and through the loop's own InputReader (what the RT thread
// would see), against values set by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ringguard/bus/can_codec.hpp"
#include "ringguard/rt/can_map.hpp"

namespace {
namespace rt = ringguard::rt;
namespace bus = ringguard::bus;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class Msg>
Msg through_the_wire(const Msg& m) {
  bus::CanFrame f;
  EXPECT_TRUE(bus::is_accepted(bus::encode(m, f)));
  Msg out{};
  EXPECT_TRUE(bus::is_accepted(bus::decode(f, out)));
  return out;
}

TEST(CanMap, GuardStateNamesTheFirstHighestQuantityAndItsReason) {
  rt::GuardStatus s;
  s.overall = rt::GuardLevel::kShutdown;
  s.level[2] = rt::GuardLevel::kAlarm;
  s.level[5] = rt::GuardLevel::kShutdown;
  s.level[9] = rt::GuardLevel::kShutdown;  // the same level later: not the worst
  s.latched[5] = true;
  s.changed = true;
  s.last_reset = rt::ResetStatus::kCausePersists;
  s.last_command_sequence = 0x1234;
  std::array<rt::GuardReason, rt::kQuantityCount> why{};
  why[5] = rt::GuardReason::kInvalidValue;
  const bus::GuardStateMsg m = through_the_wire(rt::guard_state_message(s, why));
  EXPECT_EQ(m.overall, bus::CanLevel::kShutdown);
  EXPECT_TRUE(m.latched);
  EXPECT_TRUE(m.changed);
  EXPECT_EQ(m.level[2], bus::CanLevel::kAlarm);
  EXPECT_EQ(m.level[5], bus::CanLevel::kShutdown);
  EXPECT_EQ(m.level[0], bus::CanLevel::kOk);
  EXPECT_EQ(m.worst_quantity, 5);
  EXPECT_EQ(m.worst_reason, static_cast<std::uint8_t>(rt::GuardReason::kInvalidValue));
  EXPECT_EQ(m.last_reset, bus::CanResetStatus::kCausePersists);
  EXPECT_EQ(m.command_sequence_lsb, 0x34);
  const bus::GuardStateMsg ok = rt::guard_state_message(rt::GuardStatus{}, why);
  EXPECT_EQ(ok.worst_quantity, bus::kNoQuantity);
  EXPECT_EQ(ok.last_reset, bus::CanResetStatus::kNone);  // no command yet
}

TEST(CanMap, TelemetryFramesCarryTheRecordAndNothingWhileHeld) {
  rt::Telemetry t;
  t.estimate = rt::EstimateStatus::kOk;
  t.nodes = 4;
  t.h_min_m = {0.9e-6, 0.4e-6, 0.7e-6, 1.1e-6};
  t.regime = {1, 3, 1, 1};
  t.film_ratio_min = 1.34;
  t.film_ratio_node = 1;
  t.asperity_share = 0.25;
  t.friction_power_W = 123.0;
  t.risk_index = 0.5;
  t.risk_node = 77;
  t.surface_temperature_max_K = 420.0;
  t.through_wall_delta_K = 12.5;
  t.stress_ratio = 0.3;
  t.wear_rate_max_m_per_s = 2e-12;
  t.bore_wear_max_m = 3e-9;
  const bus::FilmSummaryMsg f = through_the_wire(rt::film_summary_message(t));
  EXPECT_NEAR(f.film_min_m, 0.4e-6, 0.01e-6);  // resolution 0.02 µm
  EXPECT_NEAR(f.film_ratio_min, 1.34, 0.01);
  EXPECT_EQ(f.film_ratio_node, 1);
  EXPECT_EQ(f.regime, 3);
  EXPECT_NEAR(f.asperity_share, 0.25, 0.005);
  EXPECT_NEAR(f.friction_power_W, 123.0, 0.5);
  const bus::SapphireRiskMsg r = through_the_wire(rt::sapphire_risk_message(t));
  EXPECT_NEAR(r.risk_index, 0.5, 1e-4);
  EXPECT_EQ(r.risk_node, 77);
  const bus::SapphireThermalMsg th = through_the_wire(rt::sapphire_thermal_message(t));
  EXPECT_NEAR(th.surface_temperature_max_K, 420.0, 0.01);
  EXPECT_NEAR(th.through_wall_delta_K, 12.5, 0.005);
  const bus::WearMsg w = through_the_wire(rt::wear_message(t, kNaN));
  EXPECT_NEAR(w.bore_wear_rate_max_m_per_s, 2e-12, 5e-15);
  EXPECT_NEAR(w.bore_wear_max_m, 3e-9, 0.1e-9);
  EXPECT_TRUE(std::isnan(w.ring_wear_m));
  t.estimate = rt::EstimateStatus::kHeld;
  const bus::FilmSummaryMsg held = through_the_wire(rt::film_summary_message(t));
  EXPECT_TRUE(std::isnan(held.film_ratio_min));
  EXPECT_TRUE(std::isnan(held.film_min_m));
  EXPECT_TRUE(std::isnan(held.asperity_share));
  EXPECT_TRUE(std::isnan(through_the_wire(rt::wear_message(t, kNaN)).bore_wear_rate_max_m_per_s));
}

TEST(CanMap, HeartbeatFromTheHealthRecord) {
  rt::HealthRecord h;
  h.escalated = true;
  h.loop.overruns = 42;
  h.latency_p99_ns = 31'000;
  const bus::HeartbeatMsg m = through_the_wire(
      rt::heartbeat_message(rt::LoopState::kActive, h, bus::ControllerState::kErrorPassive));
  EXPECT_EQ(m.loop_state, bus::CanLoopState::kActive);
  EXPECT_TRUE(m.escalated);
  EXPECT_EQ(m.overruns, 42U);
  EXPECT_NEAR(m.latency_p99_s, 31e-6, 1e-6);
  EXPECT_EQ(m.can_state, bus::ControllerState::kErrorPassive);
}

ringguard::models::InputsConfig inputs() {
  ringguard::models::InputsConfig c;
  using ringguard::models::InputMode;
  c.speed = {InputMode::kRequired, 0.0, 3000.0, 0.0, 0.020};
  c.oil_temperature = {InputMode::kRequired, 253.15, 453.15, 0.0, 1.0};
  c.coolant_temperature = {InputMode::kOptional, 253.15, 393.15, 0.0, 1.0};
  c.cylinder_pressure = {InputMode::kOptional, 1e3, 2e7, 0.0, 0.010};
  c.ir_zones = {InputMode::kOptional, 253.15, 773.15, 0.0, 0.5};
  c.supplied_film = {InputMode::kOptional, 0.0, 1e-4, 0.0, 0.5};
  c.crank_angle.stale_after_s = 0.02;
  return c;
}

TEST(CanMap, InputsReachTheLoopsReader) {
  rt::InputMailbox mb;
  rt::InputReader reader(mb, inputs(), 5);
  rt::InputSnapshot snap;
  rt::CanInputMapper map(5);
  const std::int64_t t = 1'000'000'000;
  // A pressure before any crank angle has no angle to go with: nothing published.
  EXPECT_EQ(map.pressures({0, 2.5e6, 1.2e5, 1.0e6}, t, mb).samples, 0);
  EXPECT_EQ(map.engine_state({0, 123.45, 1500.25}, t, mb).samples, 2);
  EXPECT_EQ(map.pressures({0, 2.5e6, 1.2e5, 1.0e6}, t + 1000, mb).samples, 1);
  bus::TemperaturesMsg fluids;
  fluids.group = bus::TemperatureGroup::kFluids;
  fluids.oil_K = 353.15;
  fluids.coolant_K = kNaN;  // the sender's invalid value
  EXPECT_EQ(map.temperatures(fluids, t + 2000, mb).samples, 2);
  // IR: 5 zones in two frames (3 + 2); a frame starting elsewhere restarts the assembly.
  bus::TemperaturesMsg ir;
  ir.group = bus::TemperatureGroup::kIrZones;
  ir.first_index = 3;
  EXPECT_EQ(map.temperatures(ir, t, mb).samples, 0);  // no zone 0 yet
  ir.first_index = 0;
  ir.zone_K = {350.0, 351.0, 352.0};
  EXPECT_EQ(map.temperatures(ir, t + 3000, mb).samples, 0);
  ir.first_index = 3;
  ir.zone_K = {353.0, 354.0, kNaN};
  EXPECT_EQ(map.temperatures(ir, t + 4000, mb).samples, 1);
  EXPECT_EQ(map.ir_frames(), 1U);
  EXPECT_EQ(map.command({0, bus::OperatorCommandCode::kReset, 7}, t + 5000, mb).samples, 1);
  // The LIF film (TC_OilFilm) decoded from a frame: the supplied-film channel.
  bus::CanFrame film_frame;
  ASSERT_EQ(bus::encode(bus::OilFilmMsg{3, 0.25e-6}, film_frame), bus::CanStatus::kOk);
  bus::OilFilmMsg film;
  ASSERT_EQ(bus::decode(film_frame, film), bus::CanStatus::kOk);
  EXPECT_EQ(map.oil_film(film, t + 6000, mb).samples, 1);
  EXPECT_EQ(map.last_film().time_ns, t + 6000);

  reader.read(t + 10'000, snap);
  EXPECT_EQ(snap.of(rt::Channel::kCrankAngle), rt::ChannelStatus::kValid);
  EXPECT_DOUBLE_EQ(snap.encoder.angle_deg, 123.45);
  EXPECT_EQ(snap.of(rt::Channel::kSpeed), rt::ChannelStatus::kValid);
  EXPECT_DOUBLE_EQ(snap.speed_rpm.value, 1500.25);
  EXPECT_EQ(snap.of(rt::Channel::kCylinderPressure), rt::ChannelStatus::kValid);
  EXPECT_EQ(snap.cylinder_pressure.count, 1U);
  EXPECT_DOUBLE_EQ(snap.cylinder_pressure.crank_deg[0], 123.45);
  EXPECT_DOUBLE_EQ(snap.cylinder_pressure.pressure_Pa[0], 2.5e6);
  EXPECT_EQ(snap.of(rt::Channel::kOilTemperature), rt::ChannelStatus::kValid);
  EXPECT_EQ(snap.of(rt::Channel::kCoolantTemperature), rt::ChannelStatus::kNotFinite);
  EXPECT_EQ(snap.of(rt::Channel::kIrZones), rt::ChannelStatus::kValid);
  EXPECT_EQ(snap.ir.count, 5U);
  EXPECT_DOUBLE_EQ(snap.ir.zone_K[4], 354.0);
  EXPECT_EQ(snap.of(rt::Channel::kSuppliedFilm), rt::ChannelStatus::kValid);
  EXPECT_NEAR(snap.supplied_film_m.value, 0.25e-6, 0.5e-9);  // 1 nm resolution on the bus
  EXPECT_TRUE(snap.command_new);
  EXPECT_EQ(snap.command.sequence, 7U);
  EXPECT_EQ(snap.command.code, rt::CommandCode::kResetGuard);
  // An acknowledgement is not a reset.
  map.command({1, bus::OperatorCommandCode::kAckAlarm, 8}, t + 20'000, mb);
  reader.read(t + 30'000, snap);
  EXPECT_EQ(snap.command.sequence, 8U);
  EXPECT_EQ(snap.command.code, rt::CommandCode::kNone);
}

}  // namespace
