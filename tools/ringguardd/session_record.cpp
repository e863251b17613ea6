#include "session_record.hpp"

#include <filesystem>

#include "ringguard/rt/record_csv.hpp"
#include "ringguard/rt/session_log.hpp"

namespace ringguard::daemon {

namespace fs = std::filesystem;

SessionRecord::SessionRecord(const std::string& folder, std::int64_t origin_ns)
    : folder_(folder), origin_ns_(origin_ns) {
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec) {
    error_ = "cannot create the session record folder " + folder_ + ": " + ec.message();
    return;
  }
  const auto open = [&](const char* name, const std::string& header) -> std::FILE* {
    const std::string p = (fs::path(folder_) / name).string();
    std::FILE* f = std::fopen(p.c_str(), "w");
    if (f == nullptr) {
      if (error_.empty()) error_ = "cannot write " + p;
      return nullptr;
    }
    std::fputs(header.c_str(), f);
    std::fflush(f);  // a kill -9 before the first flush still leaves a readable header
    return f;
  };
  in_ = open("inputs.log", rt::session_log_header() +
                               "# recorded by ringguardd; times from the daemon's start\n");
  tel_ = open("telemetry.csv", rt::telemetry_csv_header());
  status_ = open("status.csv", rt::status_csv_header());
  events_ = open("events.csv", rt::events_csv_header());
  health_ = open("health.csv", rt::health_csv_header());
}

SessionRecord::~SessionRecord() {
  for (std::FILE* f : {in_, tel_, status_, events_, health_}) {
    if (f != nullptr) std::fclose(f);
  }
}

bool SessionRecord::write(std::FILE* f, std::string& buf, const char* name) {
  if (f == nullptr || buf.empty()) {
    buf.clear();
    return f != nullptr;
  }
  const bool ok = std::fwrite(buf.data(), 1, buf.size(), f) == buf.size() && std::fflush(f) == 0;
  buf.clear();
  if (!ok && error_.empty()) error_ = std::string("writing ") + name + " failed";
  return ok;
}

void SessionRecord::append_inputs(const std::string& lines) {
  std::lock_guard<std::mutex> g(in_mutex_);
  in_buf_ += lines;
}

bool SessionRecord::flush_inputs() {
  std::lock_guard<std::mutex> g(in_mutex_);
  return write(in_, in_buf_, "inputs.log");
}

void SessionRecord::add(const rt::Telemetry& r) {
  rt::Telemetry t = r;
  t.time_ns -= origin_ns_;
  rt::append_telemetry_csv(tel_buf_, t);
}

void SessionRecord::add(const rt::GuardStatus& r) {
  rt::GuardStatus s = r;
  s.time_ns -= origin_ns_;
  rt::append_status_csv(status_buf_, s);
}

void SessionRecord::add(const rt::GuardEvent& e) {
  rt::GuardEvent x = e;
  x.time_ns -= origin_ns_;
  rt::append_event_csv(events_buf_, x);
}

void SessionRecord::add(const rt::HealthRecord& h) {
  rt::HealthRecord x = h;
  x.time_ns -= origin_ns_;
  rt::append_health_csv(health_buf_, x);
}

bool SessionRecord::flush_outputs() {
  bool ok = write(tel_, tel_buf_, "telemetry.csv");
  ok = write(status_, status_buf_, "status.csv") && ok;
  ok = write(events_, events_buf_, "events.csv") && ok;
  return write(health_, health_buf_, "health.csv") && ok;
}

bool SessionRecord::write_summary(const std::string& json) {
  const std::string p = (fs::path(folder_) / "session.json").string();
  std::FILE* f = std::fopen(p.c_str(), "w");
  if (f == nullptr) return false;
  const bool ok = std::fputs(json.c_str(), f) >= 0;
  return std::fclose(f) == 0 && ok;
}

}  // namespace ringguard::daemon
