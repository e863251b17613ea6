// The DDS samples' contract (issue 8) against sources independent of the bus code: the
// guard quantity names and order as rt/ defines them (rt/guard.hpp, rt/inputs.hpp — headers
// only: the bus may not include rt/, this test may), the enumerations of models/ and rt/
// the IDL mirrors, the valid ranges of bus/README-dds.md, the configuration check, and the
// shipped loopback configuration file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ringguard/bus/dds_bus.hpp"
#include "ringguard/bus/dds_messages.hpp"
#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/ring_section.hpp"
#include "ringguard/models/sapphire_risk.hpp"
#include "ringguard/rt/guard.hpp"
#include "ringguard/rt/inputs.hpp"

namespace {

namespace bd = ringguard::bus::dds;
namespace rt = ringguard::rt;
namespace models = ringguard::models;

// ---- the IDL enumerations mirror rt/ and models/ ---------------------------------------

static_assert(bd::kGuardQuantityCount == rt::kQuantityCount);
static_assert(static_cast<std::size_t>(bd::GuardQuantity::kFilmRatio) ==
              rt::quantity_index(rt::AnalogQuantity::kFilmRatio));
static_assert(static_cast<std::size_t>(bd::GuardQuantity::kHeatingRate) ==
              rt::quantity_index(rt::AnalogQuantity::kHeatingRate));
static_assert(static_cast<std::size_t>(bd::GuardQuantity::kInputCrankAngle) ==
              rt::quantity_index(rt::Channel::kCrankAngle));
static_assert(static_cast<std::size_t>(bd::GuardQuantity::kInputSuppliedFilm) ==
              rt::quantity_index(rt::Channel::kSuppliedFilm));
static_assert(static_cast<std::size_t>(bd::GuardQuantity::kLoopHealth) == rt::kLoopHealthIndex);
static_assert(static_cast<int>(bd::GuardLevel::kShutdown) ==
              static_cast<int>(models::GuardLevel::kShutdown));
static_assert(static_cast<int>(bd::GuardLevel::kWarn) ==
              static_cast<int>(models::GuardLevel::kWarn));
static_assert(static_cast<int>(bd::GuardReason::kExceeded) ==
              static_cast<int>(rt::GuardReason::kExceeded));
static_assert(static_cast<int>(bd::GuardReason::kInputRestored) ==
              static_cast<int>(rt::GuardReason::kInputRestored));
static_assert(static_cast<int>(bd::GuardReason::kResetRefused) ==
              static_cast<int>(rt::GuardReason::kResetRefused));
static_assert(static_cast<int>(bd::GuardReason::kBusFault) ==
              static_cast<int>(rt::GuardReason::kBusFault));
static_assert(static_cast<int>(bd::RiskCriterion::kThermalStress) ==
              static_cast<int>(models::RiskCriterion::kThermalStress));
static_assert(static_cast<int>(bd::RiskCriterion::kNone) ==
              static_cast<int>(models::RiskCriterion::kNone));
static_assert(static_cast<int>(bd::CommandCode::kResetGuard) ==
              static_cast<int>(rt::CommandCode::kResetGuard));
static_assert(static_cast<int>(models::Regime::kFullBoundary) == 5);  // regime[] range 1 … 5

TEST(DdsMessages, GuardQuantityNamesAreTheGuards) {
  // The list of the 15 guard quantities, in the guard's order.
  const char* expected[] = {"film_ratio",
                            "asperity_share",
                            "wear_rate",
                            "surface_temperature",
                            "through_wall_delta",
                            "stress_ratio",
                            "heating_rate",
                            "input.crank_angle",
                            "input.speed",
                            "input.cylinder_pressure",
                            "input.oil_temperature",
                            "input.coolant_temperature",
                            "input.ir_zones",
                            "input.supplied_film",
                            "loop_health"};
  static_assert(std::size(expected) == bd::kGuardQuantityCount);
  for (std::size_t i = 0; i < bd::kGuardQuantityCount; ++i) {
    EXPECT_STREQ(bd::guard_quantity_name(static_cast<bd::GuardQuantity>(i)), expected[i]);
  }
  EXPECT_STREQ(bd::guard_quantity_name(static_cast<bd::GuardQuantity>(15)), "?");
}

TEST(DdsMessages, TopicsHaveNamesClassesAndVersions) {
  EXPECT_STREQ(bd::topic_name(bd::Topic::kRingFilm), "ringguard_ring_film");
  EXPECT_STREQ(bd::topic_name(bd::Topic::kCommandAck), "ringguard_command_ack");
  EXPECT_EQ(bd::traffic_class(bd::Topic::kRingFilm), bd::TrafficClass::kTelemetry);
  EXPECT_EQ(bd::traffic_class(bd::Topic::kEngineState), bd::TrafficClass::kTelemetry);
  EXPECT_EQ(bd::traffic_class(bd::Topic::kGuardStatus), bd::TrafficClass::kStatus);
  EXPECT_EQ(bd::traffic_class(bd::Topic::kHeartbeat), bd::TrafficClass::kHeartbeat);
  EXPECT_EQ(bd::traffic_class(bd::Topic::kCommand), bd::TrafficClass::kCommand);
  EXPECT_EQ(bd::traffic_class(bd::Topic::kCommandAck), bd::TrafficClass::kCommand);
  EXPECT_EQ(bd::TopicOf<bd::GuardStatus>::kVersion, bd::kGuardStatusVersion);
  EXPECT_EQ(bd::TopicOf<bd::CommandAck>::kTopic, bd::Topic::kCommandAck);
}

bd::RingFilm valid_film() {
  bd::RingFilm f;
  f.version = bd::kRingFilmVersion;
  f.node_count = 91;
  f.regime.fill(3);
  f.film_ratio_node = 90;
  return f;
}

TEST(DdsMessages, RingFilmRanges) {
  EXPECT_TRUE(bd::validate(valid_film()));
  auto f = valid_film();
  f.version = 2;
  EXPECT_FALSE(bd::validate(f));
  EXPECT_TRUE(bd::validate(f, /*check_version=*/false));
  f = valid_film();
  f.node_count = 0;
  EXPECT_FALSE(bd::validate(f));
  f.node_count = 92;
  EXPECT_FALSE(bd::validate(f));
  f = valid_film();
  f.node_count = 40;  // unused nodes must carry regime 0
  f.film_ratio_node = 10;
  EXPECT_FALSE(bd::validate(f));
  for (std::size_t i = 40; i < bd::kRingNodes; ++i) f.regime[i] = 0;
  EXPECT_TRUE(bd::validate(f));
  f.film_ratio_node = 40;  // not a used node
  EXPECT_FALSE(bd::validate(f));
  f = valid_film();
  f.regime[5] = 6;
  EXPECT_FALSE(bd::validate(f));
  f = valid_film();
  f.crank_angle_deg = 720.0;
  EXPECT_FALSE(bd::validate(f));
  f.crank_angle_deg = std::numeric_limits<double>::quiet_NaN();  // no tracker: allowed
  f.h_min_m[0] = std::numeric_limits<double>::quiet_NaN();       // no estimate: allowed
  EXPECT_TRUE(bd::validate(f));
  f.guard_level = static_cast<bd::GuardLevel>(4);
  EXPECT_FALSE(bd::validate(f));
}

TEST(DdsMessages, GuardStatusRanges) {
  bd::GuardStatus s;
  s.version = bd::kGuardStatusVersion;
  s.quantity = bd::GuardQuantity::kLoopHealth;
  s.level = bd::GuardLevel::kAlarm;
  s.overall_level = bd::GuardLevel::kShutdown;
  s.value = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(bd::validate(s));
  s.quantity = static_cast<bd::GuardQuantity>(15);
  EXPECT_FALSE(bd::validate(s));
  s.quantity = bd::GuardQuantity::kFilmRatio;
  s.overall_level = bd::GuardLevel::kWarn;  // overall below this quantity's level
  EXPECT_FALSE(bd::validate(s));
  s.overall_level = bd::GuardLevel::kAlarm;
  s.reason = static_cast<bd::GuardReason>(11);
  EXPECT_FALSE(bd::validate(s));
}

TEST(DdsMessages, CommandAndAckRanges) {
  bd::Command c;
  c.version = bd::kCommandVersion;
  c.sender_id = 1;
  c.sequence_number = 1;
  c.code = bd::CommandCode::kResetGuard;
  EXPECT_TRUE(bd::validate(c));
  c.code = bd::CommandCode::kNone;
  EXPECT_FALSE(bd::validate(c));
  c.code = bd::CommandCode::kResetGuard;
  c.sequence_number = 0;
  EXPECT_FALSE(bd::validate(c));

  bd::CommandAck a;
  a.version = bd::kCommandAckVersion;
  a.sender_id = 1;
  a.sequence_number = 7;
  a.code = bd::CommandCode::kResetGuard;
  a.status = bd::AckStatus::kAccepted;
  EXPECT_TRUE(bd::validate(a));
  a.reason = bd::AckReason::kNothingLatched;  // accepted, nothing to release
  EXPECT_TRUE(bd::validate(a));
  a.reason = bd::AckReason::kCausePersists;
  EXPECT_FALSE(bd::validate(a));
  a.status = bd::AckStatus::kRefused;
  EXPECT_TRUE(bd::validate(a));
  a.reason = bd::AckReason::kNone;  // refused needs a reason
  EXPECT_FALSE(bd::validate(a));
}

TEST(DdsMessages, OtherRanges) {
  bd::EngineState e;
  e.version = bd::kEngineStateVersion;
  e.pressure_count = 32;
  e.crank_angle_deg = 9999.0;  // physical checks are the guard's: passed through
  e.speed_rpm = -1.0;
  EXPECT_TRUE(bd::validate(e));
  e.pressure_count = 33;
  EXPECT_FALSE(bd::validate(e));
  bd::WearState w;
  w.version = bd::kWearStateVersion;
  EXPECT_TRUE(bd::validate(w));
  w.wear_rate_node = 91;
  EXPECT_FALSE(bd::validate(w));
  bd::SapphireRisk r;
  r.version = bd::kSapphireRiskVersion;
  EXPECT_TRUE(bd::validate(r));
  r.risk_node = -2;
  EXPECT_FALSE(bd::validate(r));
  bd::Heartbeat h;
  EXPECT_FALSE(bd::validate(h));  // version 0
  h.version = bd::kHeartbeatVersion;
  EXPECT_TRUE(bd::validate(h));
}

std::string what_of(const bd::BusConfig& c) {
  try {
    bd::check(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DdsBusConfig, CheckNamesFieldValueAndRange) {
  EXPECT_EQ(what_of(bd::guard_bus_config(1)), "");
  EXPECT_EQ(what_of(bd::cell_bus_config(1)), "");
  auto c = bd::guard_bus_config(0);
  EXPECT_NE(what_of(c).find("engine_id = 0"), std::string::npos) << what_of(c);
  c = bd::guard_bus_config(1);
  c.telemetry_deadline_ns = 500;
  EXPECT_NE(what_of(c).find("telemetry_deadline_ns = 500"), std::string::npos);
  EXPECT_NE(what_of(c).find("1 ms"), std::string::npos);
  c = bd::guard_bus_config(1);
  c.heartbeat_lease_ns = 0;
  EXPECT_NE(what_of(c).find("heartbeat_lease_ns = 0"), std::string::npos);
  c = bd::guard_bus_config(1);
  c.queue_capacity = 5000;
  EXPECT_NE(what_of(c).find("queue_capacity = 5000"), std::string::npos);
  c = bd::guard_bus_config(1);
  c.command_history = 0;
  EXPECT_NE(what_of(c).find("command_history"), std::string::npos);
  c = bd::guard_bus_config(1);
  c.writes = {};
  c.reads = {};
  EXPECT_NE(what_of(c).find("at least one topic"), std::string::npos);
  c = bd::guard_bus_config(1);
  c.statistics_deadline_ns = 61'000'000'000;
  EXPECT_NE(what_of(c).find("statistics_deadline_ns"), std::string::npos);
  c = bd::guard_bus_config(1);
  c.telemetry_deadline_ns = 0;  // none
  EXPECT_EQ(what_of(c), "");
}

TEST(DdsBusConfig, EachTelemetryTopicHasItsDeadline) {
  bd::BusConfig c = bd::guard_bus_config(1);
  c.telemetry_deadline_ns = 1'000'000;
  c.statistics_deadline_ns = 2'000'000;
  c.input_deadline_ns = 3'000'000;
  EXPECT_EQ(bd::deadline_ns(bd::Topic::kRingFilm, c), 1'000'000);
  EXPECT_EQ(bd::deadline_ns(bd::Topic::kWearState, c), 1'000'000);
  EXPECT_EQ(bd::deadline_ns(bd::Topic::kSapphireRisk, c), 1'000'000);
  EXPECT_EQ(bd::deadline_ns(bd::Topic::kLoopStatistics, c), 2'000'000);
  EXPECT_EQ(bd::deadline_ns(bd::Topic::kEngineState, c), 3'000'000);
  EXPECT_EQ(bd::deadline_ns(bd::Topic::kGuardStatus, c), 0);
  EXPECT_EQ(bd::deadline_ns(bd::Topic::kHeartbeat, c), 0);
  EXPECT_EQ(bd::deadline_ns(bd::Topic::kCommand, c), 0);
}

TEST(DdsBusConfig, RolesAreMirrorImages) {
  for (std::size_t i = 0; i < bd::kTopicCount; ++i) {
    const auto t = static_cast<bd::Topic>(i);
    EXPECT_NE(bd::kGuardWrites.contains(t), bd::kGuardReads.contains(t)) << bd::topic_name(t);
    EXPECT_EQ(bd::kGuardWrites.contains(t), bd::kCellReads.contains(t)) << bd::topic_name(t);
  }
  EXPECT_TRUE(bd::kGuardReads.contains(bd::Topic::kCommand));
  EXPECT_TRUE(bd::kGuardWrites.contains(bd::Topic::kCommandAck));
}

}  // namespace
