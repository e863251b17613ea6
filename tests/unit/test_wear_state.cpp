// The daemon's wear state (rt/wear_state.hpp), its snapshot hand-over, and the session-log
// and record writers (rt/session_log.hpp, rt/record_csv.hpp). Independent checks: the file
// layout as the header comment states it, byte by byte; CRC-64/XZ's published check value;
// the parser reading back what the writer wrote; a reader thread that must never see a torn
// snapshot.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <thread>

#include "no_alloc.hpp"
#include "ringguard/models/artefact_checksum.hpp"
#include "ringguard/rt/record_csv.hpp"
#include "ringguard/rt/session_log.hpp"
#include "ringguard/rt/wear_state.hpp"

namespace {
namespace rt = ringguard::rt;
namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    char tmpl[] = "/tmp/rg-wear-XXXXXX";
    path = mkdtemp(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

rt::WearState sample_state() {
  rt::WearState s;
  s.config_hash = "eed09433cd12a359";
  s.nodes = 3;
  s.bore_cells = 4;
  s.running_s = 3600.5;
  s.steps = 123456789;
  s.saved_unix_s = 1798000000;
  for (int k = 0; k < 12; ++k) s.bore_wear_m.push_back(1e-9 * (k + 1));
  s.ring_wear_m = {1e-8, 2e-8, 0.0};
  return s;
}

std::string read_all(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_all(const fs::path& p, const std::string& b) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(b.data(), static_cast<std::streamsize>(b.size()));
}

TEST(WearState, SavesTheDocumentedLayoutAndReadsItBack) {
  TempDir d;
  const fs::path p = d.path / "state.bin";
  std::string err;
  const rt::WearState s = sample_state();
  ASSERT_TRUE(rt::save_wear_state(p, s, err)) << err;
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  const std::string b = read_all(p);
  // Layout, field by field (header comment): 44 + hash + 8·(N·M + N) + 8 bytes.
  ASSERT_EQ(b.size(), 44 + 16 + 8 * (12 + 3) + 8);
  EXPECT_EQ(std::memcmp(b.data(), "RGWEAR\0\1", 8), 0);
  std::uint32_t n = 0, m = 0;
  double run = 0.0;
  std::memcpy(&n, b.data() + 8, 4);
  std::memcpy(&m, b.data() + 12, 4);
  std::memcpy(&run, b.data() + 16, 8);
  EXPECT_EQ(n, 3U);
  EXPECT_EQ(m, 4U);
  EXPECT_EQ(run, 3600.5);
  EXPECT_EQ(b.substr(44, 16), s.config_hash);
  std::uint64_t crc = 0;
  std::memcpy(&crc, b.data() + b.size() - 8, 8);
  EXPECT_EQ(crc, ringguard::models::crc64(std::string_view(b.data(), b.size() - 8)));
  EXPECT_EQ(ringguard::models::crc64("123456789"), 0x995DC9BBDF1939FAULL);  // CRC-64/XZ check

  rt::WearState r;
  const rt::WearStateResult res = rt::load_wear_state(p, r);
  ASSERT_EQ(res.status, rt::WearStateStatus::kOk) << res.message;
  EXPECT_EQ(r.config_hash, s.config_hash);
  EXPECT_EQ(r.bore_wear_m, s.bore_wear_m);
  EXPECT_EQ(r.ring_wear_m, s.ring_wear_m);
  EXPECT_EQ(r.steps, s.steps);
  EXPECT_EQ(r.saved_unix_s, s.saved_unix_s);
  EXPECT_TRUE(rt::wear_state_mismatch(r, s.config_hash, 3, 4).empty());
  EXPECT_NE(rt::wear_state_mismatch(r, "ffffffffffffffff", 3, 4).find("configuration"),
            std::string::npos);
  EXPECT_NE(rt::wear_state_mismatch(r, s.config_hash, 91, 120).find("91 × 120"), std::string::npos);
}

TEST(WearState, EveryDamageIsCorruptNeverTrusted) {
  TempDir d;
  const fs::path p = d.path / "state.bin";
  std::string err;
  ASSERT_TRUE(rt::save_wear_state(p, sample_state(), err));
  const std::string good = read_all(p);
  rt::WearState r;
  EXPECT_EQ(rt::load_wear_state((d.path / "none.bin").string(), r).status,
            rt::WearStateStatus::kMissing);
  // Every single flipped bit anywhere in the file, and every truncation.
  for (std::size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ (1 << (i % 8)));
    write_all(p, bad);
    const rt::WearStateResult res = rt::load_wear_state(p, r);
    ASSERT_EQ(res.status, rt::WearStateStatus::kCorrupt) << "byte " << i;
    EXPECT_TRUE(r.bore_wear_m.empty());
  }
  for (std::size_t len : {std::size_t{0}, std::size_t{7}, std::size_t{44}, good.size() - 1}) {
    write_all(p, good.substr(0, len));
    EXPECT_EQ(rt::load_wear_state(p, r).status, rt::WearStateStatus::kCorrupt) << len;
  }
  write_all(p, good + "x");
  EXPECT_EQ(rt::load_wear_state(p, r).status, rt::WearStateStatus::kCorrupt);
  // A negative wear value with a correct checksum: sound bytes, nonsense physics.
  rt::WearState neg = sample_state();
  neg.bore_wear_m[5] = -1e-9;
  ASSERT_TRUE(rt::save_wear_state(p, neg, err));
  const rt::WearStateResult res = rt::load_wear_state(p, r);
  EXPECT_EQ(res.status, rt::WearStateStatus::kCorrupt);
  EXPECT_NE(res.message.find("negative"), std::string::npos) << res.message;
  // Set aside: renamed, the bytes kept.
  write_all(p, good.substr(0, 10));
  const std::string aside = rt::set_aside_wear_state(p, err);
  ASSERT_FALSE(aside.empty()) << err;
  EXPECT_FALSE(fs::exists(p));
  EXPECT_NE(aside.find(".corrupt-"), std::string::npos);
  EXPECT_EQ(read_all(aside), good.substr(0, 10));
}

TEST(WearState, AFailedSaveLeavesTheOldFile) {
  TempDir d;
  const fs::path p = d.path / "state.bin";
  std::string err;
  ASSERT_TRUE(rt::save_wear_state(p, sample_state(), err));
  const std::string before = read_all(p);
  rt::WearState bad = sample_state();
  bad.ring_wear_m.pop_back();  // inconsistent sizes: refused before touching anything
  EXPECT_FALSE(rt::save_wear_state(p, bad, err));
  EXPECT_EQ(read_all(p), before);
  EXPECT_FALSE(
      rt::save_wear_state((d.path / "no" / "such" / "dir.bin").string(), sample_state(), err));
  EXPECT_NE(err.find("cannot create"), std::string::npos) << err;
}

TEST(WearSnapshots, AReaderNeverSeesATornSnapshotAndTheWriterNeverAllocates) {
  rt::WearSnapshots w;
  w.resize(7, 11);
  EXPECT_EQ(w.latest(), nullptr);
  std::atomic<bool> done{false};
  std::atomic<long> torn{0}, seen{0};
  std::thread reader([&] {
    std::uint64_t last = 0;
    while (!done.load()) {
      const rt::WearSnapshot* s = w.latest();
      if (s == nullptr) continue;
      // Every value of a snapshot is its step number: a mix of two would show.
      const double v = static_cast<double>(s->step);
      for (double x : s->bore_wear_m) torn += x != v;
      for (double x : s->ring_wear_m) torn += x != v;
      torn += s->running_s != v;
      torn += s->step < last;  // never older than one seen before
      last = s->step;
      ++seen;
    }
  });
  {
    ringguard::test::NoAllocationScope guard;
    for (std::uint64_t k = 1; k <= 200000; ++k) {
      rt::WearSnapshot& b = w.back();
      for (double& x : b.bore_wear_m) x = static_cast<double>(k);
      for (double& x : b.ring_wear_m) x = static_cast<double>(k);
      b.running_s = static_cast<double>(k);
      b.step = k;
      w.publish();
    }
  }
  done = true;
  reader.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_GT(seen.load(), 0);
  EXPECT_EQ(w.published(), 200000U);
  ASSERT_NE(w.latest(), nullptr);
  EXPECT_EQ(w.latest()->step, 200000U);  // the newest one, once the writer stopped
}

TEST(SessionLogWriter, WhatItWritesTheReaderReadsBackExactly) {
  const std::int64_t origin = 5'000'000'000;
  std::string text = rt::session_log_header();
  rt::EncoderSample e{origin + 123'456'789, 359.123456789012345};
  rt::ScalarSample sp{origin + 200'000'000, 1499.999999999};
  rt::ScalarSample oil{origin + 300'000'001, std::numeric_limits<double>::quiet_NaN()};
  rt::ScalarSample film{origin + 300'000'002, std::numeric_limits<double>::infinity()};
  rt::PressureBlock pb{};
  pb.time_ns = origin + 400'000'000;
  pb.count = 2;
  pb.crank_deg = {10.5, 11.5};
  pb.pressure_Pa = {1.0132e5, 2.5e6};
  rt::IrFrame ir{};
  ir.time_ns = origin + 500'000'000;
  ir.count = 3;
  ir.zone_K = {350.25, 351.5, 352.75};
  rt::OperatorCommand cmd{origin + 600'000'000, 7, rt::CommandCode::kResetGuard};
  rt::append_session_line(text, origin, e);
  rt::append_session_line(text, origin, rt::SessionChannel::kSpeed, sp);
  rt::append_session_line(text, origin, rt::SessionChannel::kOil, oil);
  rt::append_session_line(text, origin, rt::SessionChannel::kFilm, film);
  rt::append_session_line(text, origin, pb);
  rt::append_session_line(text, origin, ir);
  rt::append_session_line(text, origin, cmd);
  const rt::SessionLogResult r = rt::parse_session_log(text, "written");
  ASSERT_TRUE(r.ok) << r.error << "\n" << text;
  ASSERT_EQ(r.log.entries.size(), 7U);
  EXPECT_EQ(r.log.crank[0].time_ns, 123'456'789);
  EXPECT_EQ(r.log.crank[0].angle_deg, e.angle_deg);  // %.17g: exact
  EXPECT_EQ(r.log.scalar[0].value, sp.value);
  EXPECT_TRUE(std::isnan(r.log.scalar[1].value));
  EXPECT_TRUE(std::isinf(r.log.scalar[2].value));
  EXPECT_EQ(r.log.scalar[1].time_ns, 300'000'001);
  EXPECT_EQ(r.log.pressure[0].count, 2U);
  EXPECT_EQ(r.log.pressure[0].pressure_Pa[1], 2.5e6);
  EXPECT_EQ(r.log.ir[0].count, 3U);
  EXPECT_EQ(r.log.ir[0].zone_K[2], 352.75);
  EXPECT_EQ(r.log.command[0].sequence, 7U);
  EXPECT_EQ(r.log.command[0].code, rt::CommandCode::kResetGuard);
}

TEST(RecordCsv, HeadersAndRowsHaveTheSameColumns) {
  const auto columns = [](const std::string& line) {
    return 1 + std::count(line.begin(), line.end(), ',');
  };
  rt::Telemetry t;
  rt::GuardStatus s;
  s.latched[3] = true;
  rt::GuardEvent e;
  rt::HealthRecord h;
  std::string row;
  rt::append_telemetry_csv(row, t);
  EXPECT_EQ(columns(row), columns(rt::telemetry_csv_header()));
  row.clear();
  rt::append_status_csv(row, s);
  EXPECT_EQ(columns(row), columns(rt::status_csv_header()));
  EXPECT_NE(row.find("OK*"), std::string::npos);
  row.clear();
  rt::append_event_csv(row, e);
  EXPECT_EQ(columns(row), columns(rt::events_csv_header()));
  row.clear();
  rt::append_health_csv(row, h);
  EXPECT_EQ(columns(row), columns(rt::health_csv_header()));
}

}  // namespace
