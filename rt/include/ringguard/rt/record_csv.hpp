// The loop's output records as CSV lines: the format `ringguard replay --csv` writes, the
// change-indication goldens hold (tests/data/change_indication/) and the daemon's session
// record streams (telemetry.csv, status.csv, events.csv, health.csv). Numbers at 9
// significant digits (%.9g), times in s, enums by name; a latched level is marked "*".
// Non-RT code (allocates).
#pragma once

#include <string>

#include "ringguard/rt/loop.hpp"

namespace ringguard::rt {

[[nodiscard]] std::string telemetry_csv_header();
void append_telemetry_csv(std::string& out, const Telemetry& r);

[[nodiscard]] std::string status_csv_header();
void append_status_csv(std::string& out, const GuardStatus& r);

[[nodiscard]] std::string events_csv_header();
void append_event_csv(std::string& out, const GuardEvent& e);

[[nodiscard]] std::string health_csv_header();
void append_health_csv(std::string& out, const HealthRecord& h);

}  // namespace ringguard::rt
