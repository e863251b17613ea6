// rt/dds_map.hpp: the loop's records onto the DDS topics and the DDS inputs into the mailbox.
// Every mapped sample must pass the IDL's own validate() (bus/dds_messages.hpp: the ranges a
// reader checks) once stamped with an engine id and version, and carry the record's values;
// inputs are read back through the loop's own InputReader.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ringguard/rt/dds_map.hpp"

namespace {
namespace rt = ringguard::rt;
namespace dds = ringguard::bus::dds;

template <class M>
bool valid_when_stamped(M m, std::uint16_t version) {
  m.engine_id = 1;
  m.version = version;
  return dds::validate(m);
}

rt::Telemetry telemetry() {
  rt::Telemetry t;
  t.step = 1234;
  t.time_ns = 5'000'000;
  t.crank_deg = 359.5;
  t.speed_rpm = 1500.0;
  t.estimate = rt::EstimateStatus::kOk;
  t.nodes = 31;
  for (std::size_t i = 0; i < 31; ++i) {
    t.h_min_m[i] = 1e-6 + 1e-8 * static_cast<double>(i);
    t.regime[i] = 1;
  }
  t.film_ratio_min = 2.5;
  t.film_ratio_node = 3;
  t.wear_rate_max_m_per_s = 1e-12;
  t.wear_rate_node = 4;
  t.risk_index = 0.4;
  t.risk_criterion = 1;
  t.risk_node = 12;
  t.surface_temperature_max_K = 400.0;
  t.guard_level = rt::GuardLevel::kWarn;
  return t;
}

TEST(DdsMap, TelemetryTopicsCarryTheRecordAndValidate) {
  const rt::Telemetry t = telemetry();
  dds::RingFilm f;
  rt::to_dds(t, f);
  EXPECT_TRUE(valid_when_stamped(f, dds::kRingFilmVersion));
  EXPECT_EQ(f.node_count, 31);
  EXPECT_EQ(f.h_min_m[30], t.h_min_m[30]);
  EXPECT_EQ(f.h_min_m[31], 0.0);
  EXPECT_EQ(f.sequence_number, 1234U);
  EXPECT_EQ(f.film_ratio_node, 3);
  EXPECT_EQ(f.guard_level, dds::GuardLevel::kWarn);
  dds::WearState w;
  rt::to_dds(t, w);
  EXPECT_TRUE(valid_when_stamped(w, dds::kWearStateVersion));
  EXPECT_EQ(w.wear_rate_node, 4);
  EXPECT_EQ(w.wear_rate_max_m_per_s, 1e-12);
  dds::SapphireRisk r;
  rt::to_dds(t, r);
  EXPECT_TRUE(valid_when_stamped(r, dds::kSapphireRiskVersion));
  EXPECT_EQ(r.criterion, dds::RiskCriterion::kThermalStress);
  EXPECT_EQ(r.risk_node, 12);
  // More nodes than the topic carries: the first 91.
  rt::Telemetry big = t;
  big.nodes = 181;
  rt::to_dds(big, f);
  EXPECT_EQ(f.node_count, dds::kRingNodes);
  EXPECT_TRUE(valid_when_stamped(f, dds::kRingFilmVersion));
}

TEST(DdsMap, GuardStatusOneSamplePerQuantityWithItsReasonAndValue) {
  rt::GuardStatus s;
  s.step = 77;
  s.overall = rt::GuardLevel::kAlarm;
  s.level[0] = rt::GuardLevel::kAlarm;
  s.value[0] = 0.8;
  s.channel[1] = rt::ChannelStatus::kStale;  // input.speed
  s.level[rt::kAnalogCount + 1] = rt::GuardLevel::kAlarm;
  s.last_command_sequence = 9;
  std::array<dds::GuardReason, rt::kQuantityCount> why;
  why.fill(dds::GuardReason::kNone);
  why[0] = rt::to_dds(rt::GuardReason::kExceeded);
  why[rt::kAnalogCount + 1] = rt::to_dds(rt::GuardReason::kInputInvalid);
  for (std::size_t q = 0; q < rt::kQuantityCount; ++q) {
    dds::GuardStatus g;
    rt::to_dds(s, q, why, g);
    EXPECT_TRUE(valid_when_stamped(g, dds::kGuardStatusVersion)) << q;
    EXPECT_EQ(static_cast<std::size_t>(g.quantity), q);
    EXPECT_EQ(g.overall_level, dds::GuardLevel::kAlarm);
    EXPECT_EQ(g.last_command_sequence, 9U);
  }
  dds::GuardStatus g;
  rt::to_dds(s, 0, why, g);
  EXPECT_EQ(g.level, dds::GuardLevel::kAlarm);
  EXPECT_EQ(g.reason, dds::GuardReason::kExceeded);
  EXPECT_EQ(g.value, 0.8);
  rt::to_dds(s, rt::kAnalogCount + 1, why, g);
  EXPECT_EQ(g.reason, dds::GuardReason::kInputInvalid);
  EXPECT_EQ(g.value, 1.0);
  EXPECT_EQ(g.channel_status, static_cast<std::uint8_t>(rt::ChannelStatus::kStale));
  rt::to_dds(s, 2, why, g);
  EXPECT_EQ(g.reason, dds::GuardReason::kNone);
}

TEST(DdsMap, LoopStatisticsFromTheHealthRecord) {
  rt::HealthRecord h;
  h.step = 10000;
  h.loop.steps = 10000;
  h.loop.overruns = 3;
  h.latency_p99_ns = 30'000;
  h.escalated = true;
  dds::LoopStatistics l;
  rt::to_dds(h, l);
  EXPECT_TRUE(valid_when_stamped(l, dds::kLoopStatisticsVersion));
  EXPECT_EQ(l.overruns, 3U);
  EXPECT_EQ(l.latency_p99_ns, 30'000);
  EXPECT_TRUE(l.escalated);
}

TEST(DdsMap, EngineStateAndCommandsReachTheLoopAndAreAcknowledged) {
  ringguard::models::InputsConfig c;
  using ringguard::models::InputMode;
  c.speed = {InputMode::kRequired, 0.0, 3000.0, 0.0, 0.020};
  c.oil_temperature = {InputMode::kRequired, 253.15, 453.15, 0.0, 1.0};
  c.coolant_temperature = {InputMode::kOptional, 253.15, 393.15, 0.0, 1.0};
  c.cylinder_pressure = {InputMode::kOptional, 1e3, 2e7, 0.0, 0.010};
  c.crank_angle.stale_after_s = 0.02;
  rt::InputMailbox mb;
  rt::InputReader reader(mb, c, 0);
  dds::EngineState e;
  e.crank_angle_deg = 100.0;
  e.speed_rpm = 1500.0;
  e.oil_temperature_K = 353.15;
  e.coolant_temperature_K = 343.15;
  e.pressure_count = 2;
  e.pressure_crank_deg[0] = 99.0;
  e.pressure_crank_deg[1] = 100.0;
  e.cylinder_pressure_Pa[0] = 1.5e6;
  e.cylinder_pressure_Pa[1] = 1.6e6;
  EXPECT_EQ(rt::publish_engine_state(e, 1'000'000, mb), 5);
  rt::InputSnapshot snap;
  reader.read(1'000'100, snap);
  EXPECT_EQ(snap.of(rt::Channel::kCrankAngle), rt::ChannelStatus::kValid);
  EXPECT_EQ(snap.encoder.angle_deg, 100.0);
  EXPECT_EQ(snap.of(rt::Channel::kOilTemperature), rt::ChannelStatus::kValid);
  EXPECT_EQ(snap.of(rt::Channel::kCylinderPressure), rt::ChannelStatus::kValid);
  EXPECT_EQ(snap.cylinder_pressure.count, 2U);
  EXPECT_EQ(snap.cylinder_pressure.pressure_Pa[1], 1.6e6);

  dds::Command cmd;
  cmd.sender_id = 3;
  cmd.sequence_number = 41;
  cmd.code = dds::CommandCode::kResetGuard;
  const rt::OperatorCommand oc = rt::from_dds(cmd, 2'000'000);
  EXPECT_EQ(oc.code, rt::CommandCode::kResetGuard);
  EXPECT_EQ(oc.sequence, 41U);
  rt::GuardStatus s;
  s.last_command_sequence = 41;
  s.last_reset = rt::ResetStatus::kCausePersists;
  dds::CommandAck a = rt::command_ack(cmd, s);
  EXPECT_TRUE(valid_when_stamped(a, dds::kCommandAckVersion));
  EXPECT_EQ(a.sender_id, 3U);
  EXPECT_EQ(a.sequence_number, 41U);
  EXPECT_EQ(a.status, dds::AckStatus::kRefused);
  EXPECT_EQ(a.reason, dds::AckReason::kCausePersists);
  s.last_reset = rt::ResetStatus::kAccepted;
  a = rt::command_ack(cmd, s);
  EXPECT_EQ(a.status, dds::AckStatus::kAccepted);
  EXPECT_EQ(a.reason, dds::AckReason::kNone);
}

}  // namespace
