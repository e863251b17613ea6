#include "ringguard/rt/record_csv.hpp"

#include <cstdio>

namespace ringguard::rt {

namespace {
void g9(std::string& out, double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  out += b;
}
void sep(std::string& out) { out += ','; }
}  // namespace

std::string telemetry_csv_header() {
  return "step,time_s,crank_deg,speed_rpm,tracker,estimate,pressure_source,"
         "cylinder_pressure_Pa,film_ratio_min,film_ratio_node,asperity_share,"
         "friction_power_W,wear_rate_max_m_per_s,bore_wear_max_m,surface_temperature_max_K,"
         "through_wall_delta_K,stress_ratio,heating_rate_K_per_s,risk_index,guard_level\n";
}

void append_telemetry_csv(std::string& out, const Telemetry& r) {
  out += std::to_string(static_cast<std::int32_t>(r.step));
  sep(out);
  g9(out, static_cast<double>(r.time_ns) * 1e-9);
  sep(out);
  g9(out, r.crank_deg);
  sep(out);
  g9(out, r.speed_rpm);
  sep(out);
  out += tracker_status_name(r.tracker);
  sep(out);
  out += estimate_status_name(r.estimate);
  sep(out);
  out += pressure_source_name(r.pressure_source);
  sep(out);
  g9(out, r.cylinder_pressure_Pa);
  sep(out);
  g9(out, r.film_ratio_min);
  sep(out);
  out += std::to_string(r.film_ratio_node);
  for (const double v : {r.asperity_share, r.friction_power_W, r.wear_rate_max_m_per_s,
                         r.bore_wear_max_m, r.surface_temperature_max_K, r.through_wall_delta_K,
                         r.stress_ratio, r.heating_rate_K_per_s, r.risk_index}) {
    sep(out);
    g9(out, v);
  }
  sep(out);
  out += guard_level_name(r.guard_level);
  out += '\n';
}

std::string status_csv_header() {
  std::string h = "step,time_s,overall,changed";
  for (std::size_t q = 0; q < kQuantityCount; ++q) {
    h += ',';
    h += quantity_name(q);
  }
  return h + "\n";
}

void append_status_csv(std::string& out, const GuardStatus& r) {
  out += std::to_string(static_cast<std::int32_t>(r.step));
  sep(out);
  g9(out, static_cast<double>(r.time_ns) * 1e-9);
  sep(out);
  out += guard_level_name(r.overall);
  sep(out);
  out += r.changed ? "1" : "0";
  for (std::size_t q = 0; q < kQuantityCount; ++q) {
    sep(out);
    out += guard_level_name(r.level[q]);
    if (r.latched[q]) out += '*';
  }
  out += '\n';
}

std::string events_csv_header() {
  return "sequence,time_s,crank_deg,quantity,from,to,reason,detail,value,threshold\n";
}

void append_event_csv(std::string& out, const GuardEvent& e) {
  out += std::to_string(e.sequence);
  sep(out);
  g9(out, static_cast<double>(e.time_ns) * 1e-9);
  sep(out);
  g9(out, e.crank_deg);
  sep(out);
  out += quantity_name(e.quantity);
  sep(out);
  out += guard_level_name(e.from);
  sep(out);
  out += guard_level_name(e.to);
  sep(out);
  out += guard_reason_name(e.reason);
  sep(out);
  out += std::to_string(static_cast<unsigned>(e.detail));
  sep(out);
  g9(out, e.value);
  sep(out);
  g9(out, e.threshold);
  out += '\n';
}

std::string health_csv_header() {
  return "step,time_s,steps,overruns,skipped_periods,latency_p50_s,latency_p99_s,"
         "latency_max_s,compute_p50_s,compute_p99_s,compute_max_s,telemetry_dropped,"
         "status_dropped,health_dropped,events_dropped,inputs_rejected,commands_missed,"
         "escalated\n";
}

void append_health_csv(std::string& out, const HealthRecord& h) {
  out += std::to_string(h.step);
  sep(out);
  g9(out, static_cast<double>(h.time_ns) * 1e-9);
  sep(out);
  out += std::to_string(h.loop.steps);
  sep(out);
  out += std::to_string(h.loop.overruns);
  sep(out);
  out += std::to_string(h.loop.skipped_periods);
  for (const std::int64_t ns : {h.latency_p50_ns, h.latency_p99_ns, h.latency_max_ns,
                                h.compute_p50_ns, h.compute_p99_ns, h.compute_max_ns}) {
    sep(out);
    g9(out, static_cast<double>(ns) * 1e-9);
  }
  for (const std::uint64_t n : {h.telemetry_dropped, h.status_dropped, h.health_dropped,
                                h.events_dropped, h.inputs_rejected, h.commands_missed}) {
    sep(out);
    out += std::to_string(n);
  }
  sep(out);
  out += h.escalated ? "1" : "0";
  out += '\n';
}

}  // namespace ringguard::rt
