// The daemon's session record (issue 9): one folder per run, written by non-RT threads,
// from which the session can be replayed (`ringguard replay -i inputs.log`) and compared:
//
//   inputs.log      every input sample the daemon published into the loop's mailbox, in the
//                   session-log format (rt/session_log.hpp), times from the daemon's start
//   telemetry.csv   the loop's records in the format of `ringguard replay --csv`
//   status.csv      (rt/record_csv.hpp), times on the loop's clock from the daemon's start
//   events.csv
//   health.csv
//   session.json    written at a clean stop: what ran and how it ended
//
// inputs.log is written by the input threads under a lock; the others by the output thread. Text is
// buffered and written out by flush() (the daemon calls it every second and at stop), so a crash
// loses at most the last second of the record.
#pragma once

#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

#include "ringguard/rt/loop.hpp"

namespace ringguard::daemon {

class SessionRecord {
 public:
  /// Creates `folder` (and parents). ok() false with error() when it cannot.
  SessionRecord(const std::string& folder, std::int64_t origin_ns);
  ~SessionRecord();
  SessionRecord(const SessionRecord&) = delete;
  SessionRecord& operator=(const SessionRecord&) = delete;

  [[nodiscard]] bool ok() const noexcept { return error_.empty(); }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }
  [[nodiscard]] const std::string& folder() const noexcept { return folder_; }
  [[nodiscard]] std::int64_t origin_ns() const noexcept { return origin_ns_; }

  // Input threads (the session-log player, the CAN receiver): session-log lines, appended
  // under a lock (non-RT threads only).
  void append_inputs(const std::string& lines);
  bool flush_inputs();
  // Output thread (records with times relative to origin_ns()).
  void add(const rt::Telemetry& r);
  void add(const rt::GuardStatus& r);
  void add(const rt::GuardEvent& e);
  void add(const rt::HealthRecord& h);
  bool flush_outputs();
  /// At a clean stop (after both threads ended): session.json.
  bool write_summary(const std::string& json);

 private:
  bool write(std::FILE* f, std::string& buf, const char* name);
  std::string folder_;
  std::int64_t origin_ns_;
  std::string error_;
  std::mutex in_mutex_;
  std::FILE* in_{nullptr};
  std::FILE* tel_{nullptr};
  std::FILE* status_{nullptr};
  std::FILE* events_{nullptr};
  std::FILE* health_{nullptr};
  std::string in_buf_, tel_buf_, status_buf_, events_buf_, health_buf_;
};

}  // namespace ringguard::daemon
