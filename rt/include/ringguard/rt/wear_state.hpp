// The daemon's persistent state (issue 9): the cumulative bore and ring wear maps and the
// engine running time, saved atomically at an interval and at stop, restored and validated
// at start — and the lock-free hand-over of consistent snapshots from the RT thread.
//
// File format "ringguard wear state 1" (all integers and doubles little-endian):
//     magic      8 bytes  "RGWEAR\0\1"
//     nodes      u32      N ring nodes (numerics.nodes_around)
//     cells      u32      M bore cells per node (the estimator's bore grid)
//     running_s  f64      engine running time (tracker valid and speed ≥ kRunningRpm), s
//     steps      u64      loop steps of the run that saved it
//     saved_unix i64      wall-clock time of the save (s since 1970, UTC)
//     hash_len   u32      then hash_len bytes: the configuration hash (config_hash())
//     bore       f64[N·M] accumulated bore wear, [i·M + k] (m)
//     ring       f64[N]   accumulated ring face wear depth (m)
//     crc        u64      CRC-64/XZ (models/artefact_checksum.hpp) of every byte before it
// A file whose size, magic, CRC or values (finite, ≥ 0) are wrong is corrupt: it is reported
// and set aside (renamed *.corrupt-<UTC time>), never trusted. A file that is sound but made
// for another configuration or grid is a mismatch: also reported and set aside.
//
// save_wear_state() writes "<path>.tmp", fsyncs it, renames it over <path> and fsyncs the
// folder, so a crash (kill -9, power loss) leaves either the old or the new file whole.
//
// Setup/non-RT code: allocates, does I/O, throws nothing (status + message).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ringguard::rt {

/// Crank speed above which the engine counts as running (rpm).
inline constexpr double kRunningRpm = 50.0;

struct WearState {
  std::string config_hash;
  std::uint32_t nodes{0};
  std::uint32_t bore_cells{0};
  double running_s{0.0};
  std::uint64_t steps{0};
  std::int64_t saved_unix_s{0};
  std::vector<double> bore_wear_m;  ///< N×M, [i·M + k]
  std::vector<double> ring_wear_m;  ///< N
};

enum class WearStateStatus : std::uint8_t {
  kOk = 0,      ///< read and sound
  kMissing,     ///< no file at the path (a first start)
  kUnreadable,  ///< exists but cannot be opened or read (permissions, I/O error)
  kCorrupt,     ///< size, magic, CRC or a value is wrong: never trusted
};
[[nodiscard]] const char* wear_state_status_name(WearStateStatus s) noexcept;

struct WearStateResult {
  WearStateStatus status{WearStateStatus::kMissing};
  std::string message;  ///< what was found, naming the file
};

/// Reads and checks the file at `path` into `out` (left empty unless kOk).
[[nodiscard]] WearStateResult load_wear_state(const std::string& path, WearState& out);

/// Empty when `s` fits a run with this configuration hash and grid; else why not.
[[nodiscard]] std::string wear_state_mismatch(const WearState& s, const std::string& config_hash,
                                              std::uint32_t nodes, std::uint32_t bore_cells);

/// Writes `s` atomically (file comment). False with `error` set when any step fails (the
/// previous file, if any, is then still in place).
bool save_wear_state(const std::string& path, const WearState& s, std::string& error);

/// Renames `path` to "<path>.corrupt-YYYYmmddTHHMMSSZ" (a number appended if that exists).
/// Returns the new path, or empty with `error` set.
[[nodiscard]] std::string set_aside_wear_state(const std::string& path, std::string& error);

/// A snapshot of the estimator's wear (what the RT thread hands over; loop.hpp says how old
/// its values can be).
struct WearSnapshot {
  std::uint64_t step{0};
  std::int64_t time_ns{0};
  double running_s{0.0};
  std::vector<double> bore_wear_m;  ///< sized once (N×M)
  std::vector<double> ring_wear_m;  ///< sized once (N)
};

/// Triple buffer of WearSnapshot: one writer (the RT thread) fills the back buffer — in
/// pieces over several steps if it likes — and publishes it; one reader takes the newest
/// published one. Neither ever waits or allocates after resize(); the reader never sees a
/// snapshot being written.
class WearSnapshots {
 public:
  /// Setup: sizes the three buffers (allocates).
  void resize(std::size_t nodes, std::size_t bore_cells);
  /// Writer: the buffer being filled.
  [[nodiscard]] WearSnapshot& back() noexcept { return buffers_[back_]; }
  /// Writer: makes back() the newest snapshot and starts a new back buffer.
  void publish() noexcept;
  /// Reader: the newest published snapshot, or nullptr if none was published yet. Valid until
  /// the reader's next call.
  [[nodiscard]] const WearSnapshot* latest() noexcept;
  /// Published snapshots so far (either thread).
  [[nodiscard]] std::uint64_t published() const noexcept {
    return published_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::uint8_t kFresh = 0x4;  // middle holds a snapshot not yet taken
  std::array<WearSnapshot, 3> buffers_;
  std::uint8_t back_{0};
  std::uint8_t front_{1};
  std::atomic<std::uint8_t> middle_{2};
  bool have_front_{false};
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace ringguard::rt
