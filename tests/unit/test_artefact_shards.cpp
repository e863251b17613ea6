// Sharding the ring-table work (offline/ring_tables.hpp) and merging shard files into the
// artefact (offline/artefact_writer.hpp), against the unsharded generator and writer:
//  - parts 0, 1, 2 of 3, assembled in any order, are bit-identical to generate_ring_tables
//    (every value, inlet flux, detachment limit and axis);
//  - assembly refuses a missing part, a doubled one, parts of different counts or grids;
//  - shard files 1/2 and 0/2 (shard 0 carrying the common datasets) merged give the same
//    dataset checksums (so the same bytes) and root checksum as the unsharded artefact, and
//    the daemon's loader accepts the result;
//  - the merge refuses a missing or doubled shard, shards of another configuration or grid,
//    a damaged shard and an artefact offered as a shard, each with a message naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include "artefact_test_fixture.hpp"
#include "ringguard/models/artefact_checksum.hpp"
#include "ringguard/offline/artefact_writer.hpp"
#include "ringguard/offline/ring_tables.hpp"
#include "ringguard/rt/artefact.hpp"

namespace {

namespace fs = std::filesystem;
namespace models = ringguard::models;
namespace offline = ringguard::offline;
namespace rt = ringguard::rt;
using ringguard::test::kHash;
using ringguard::test::metadata;
using ringguard::test::small_grid;

template <class A, class B>
void expect_bits_equal(const A& a, const B& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(static_cast<double>(a[k])),
              std::bit_cast<std::uint64_t>(static_cast<double>(b[k])))
        << what << "[" << k << "]";
  }
}

void expect_same_faces(const models::RingTables& x, const models::RingTables& y) {
  for (const auto& [fx, fy, name] : {std::tuple{&x.upstroke, &y.upstroke, "upstroke"},
                                     std::tuple{&x.downstroke, &y.downstroke, "downstroke"}}) {
    const std::string n(name);
    expect_bits_equal(fx->film, fy->film, n + " film");
    expect_bits_equal(fx->supply, fy->supply, n + " supply");
    expect_bits_equal(fx->gas, fy->gas, n + " gas");
    expect_bits_equal(fx->squeeze, fy->squeeze, n + " squeeze");
    expect_bits_equal(fx->values, fy->values, n + " values");
    expect_bits_equal(fx->inlet, fy->inlet, n + " inlet");
    expect_bits_equal(fx->detach, fy->detach, n + " detach");
  }
}

class ShardTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::path(RINGGUARD_BINARY_DIR) / "tests" / "tmp" /
                        ("test_artefact_shards." + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    config_ = new models::EngineConfig(ringguard::test::engine_config());
    sapphire_ = new ringguard::test::SapphireFixture(ringguard::test::build_sapphire());
    ring_ = new ringguard::test::RingFixture(ringguard::test::build_ring(*config_));
    parts_ = new std::vector<offline::RingTablePart>();
    for (const int i : {2, 0, 1}) {  // out of order on purpose
      parts_->push_back(offline::generate_ring_table_part(*config_, small_grid(), i, 3));
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete parts_;
    delete ring_;
    delete sapphire_;
    delete config_;
    delete dir_;
  }
  static std::vector<offline::ArtefactDataset> common() {
    return offline::artefact_common_datasets(*config_, *sapphire_->online,
                                             sapphire_->rom.camera_period_steps, sapphire_->drive,
                                             ring_->tables, ring_->data);
  }
  // The metadata every shard of one set-up carries (final settings text).
  static offline::ArtefactMetadata shard_meta() {
    offline::ArtefactMetadata m = metadata();
    m.solver_settings = offline::artefact_settings_text(m, *config_);
    return m;
  }
  static std::string shard_file(const std::string& name, int index, int count,
                                const offline::ArtefactMetadata& meta,
                                const offline::RingTableGrid& grid = small_grid()) {
    const std::string p = (*dir_ / name).string();
    const offline::RingTablePart part =
        offline::generate_ring_table_part(*config_, grid, index, count);
    offline::write_table_shard(p, part, grid, meta,
                               index == 0 ? common() : std::vector<offline::ArtefactDataset>{});
    return p;
  }
  static void expect_merge_refused(const std::vector<std::string>& shards,
                                   const std::vector<std::string>& mentions) {
    const std::string out = (*dir_ / "refused.h5").string();
    try {
      (void)offline::merge_table_shards(shards, out);
      ADD_FAILURE() << "merge accepted the shards";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      for (const auto& m : mentions) {
        EXPECT_NE(msg.find(m), std::string::npos)
            << "message does not name \"" << m << "\": " << msg;
      }
      std::printf("  refused: %s\n", msg.c_str());
    }
    EXPECT_FALSE(fs::exists(out));
  }

  static fs::path* dir_;
  static models::EngineConfig* config_;
  static ringguard::test::SapphireFixture* sapphire_;
  static ringguard::test::RingFixture* ring_;
  static std::vector<offline::RingTablePart>* parts_;
};
fs::path* ShardTest::dir_ = nullptr;
models::EngineConfig* ShardTest::config_ = nullptr;
ringguard::test::SapphireFixture* ShardTest::sapphire_ = nullptr;
ringguard::test::RingFixture* ShardTest::ring_ = nullptr;
std::vector<offline::RingTablePart>* ShardTest::parts_ = nullptr;

TEST_F(ShardTest, AssembledPartsAreBitIdenticalToTheUnshardedTables) {
  models::RingTables t = offline::ring_table_layout(small_grid());
  offline::assemble_ring_tables(*parts_, t);
  expect_same_faces(t, ring_->tables);
  // The parts split the work: every column in exactly one, all solves counted once.
  std::size_t solves = 0, columns = 0;
  for (const auto& p : *parts_) {
    solves += p.solves;
    columns += p.inlet.size();
    EXPECT_GT(p.inlet.size(), 0U);
  }
  EXPECT_EQ(columns, offline::ring_table_columns(small_grid()));
  const std::size_t nx = 8, nr = 4, ng = 4, ns = 5;
  EXPECT_EQ(solves, nx * nr * ng * ns + nx * ng * ns);
  // Strided columns: part sizes differ by at most one column.
  const auto [lo, hi] = std::minmax_element(
      parts_->begin(), parts_->end(),
      [](const auto& a, const auto& b) { return a.inlet.size() < b.inlet.size(); });
  EXPECT_LE(hi->inlet.size() - lo->inlet.size(), 1U);
}

TEST_F(ShardTest, AssemblyRefusesMissingDoubledAndMismatchedParts) {
  const auto refused = [](std::vector<offline::RingTablePart> ps, const std::string& mention) {
    models::RingTables t = offline::ring_table_layout(small_grid());
    try {
      offline::assemble_ring_tables(ps, t);
      ADD_FAILURE() << "accepted, expected: " << mention;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(mention), std::string::npos) << e.what();
    }
  };
  const auto& p = *parts_;  // parts 2, 0, 1 of 3
  refused({p[0], p[1]}, "part 1 of 3 missing");
  refused({p[0], p[1], p[2], p[1]}, "given twice");
  offline::RingTablePart other = p[2];
  other.count = 4;
  refused({p[0], p[1], other}, "mixed");
  offline::RingTablePart grid = p[2];
  grid.columns += 10;
  refused({p[0], p[1], grid}, "another grid");
  offline::RingTablePart cut = p[2];
  cut.values.pop_back();
  refused({p[0], p[1], cut}, "expected");
  EXPECT_THROW((void)offline::generate_ring_table_part(*config_, small_grid(), 3, 3),
               std::invalid_argument);
}

TEST_F(ShardTest, MergedShardsAreDatasetIdenticalToTheUnshardedArtefact) {
  const offline::ArtefactMetadata meta = shard_meta();
  const std::string s1 = shard_file("s1.h5", 1, 2, meta);
  const std::string s0 = shard_file("s0.h5", 0, 2, meta);
  const std::string merged = (*dir_ / "merged.h5").string();
  const offline::ArtefactWriteSummary m =
      offline::merge_table_shards({s1, s0}, merged, "2025-01-31T12:00:00Z");
  const std::string whole = (*dir_ / "whole.h5").string();
  const offline::ArtefactWriteSummary w = offline::write_artefact(
      whole, *config_, *sapphire_->online, sapphire_->rom.camera_period_steps, sapphire_->drive,
      ring_->tables, ring_->data, metadata("2024-06-01T00:00:00Z"));
  EXPECT_EQ(m.dataset_checksums, w.dataset_checksums);
  EXPECT_EQ(m.checksum, w.checksum) << "same datasets and root attributes but the time";
  EXPECT_EQ(m.data_bytes, w.data_bytes);
  const rt::ArtefactLoadResult r = rt::load_artefact(merged, kHash);
  ASSERT_TRUE(r.ok()) << rt::to_string(r.error) << ": " << r.message;
  EXPECT_EQ(r.artefact->info().solver_settings, meta.solver_settings);
  EXPECT_EQ(r.artefact->info().created_utc, "2025-01-31T12:00:00Z");
  std::printf("merged artefact: %zu datasets, root checksum %s (unsharded %s)\n",
              m.dataset_checksums.size(), models::checksum_hex(m.checksum).c_str(),
              models::checksum_hex(w.checksum).c_str());
}

TEST_F(ShardTest, MergeRefusesIncompleteMixedOrDamagedShards) {
  const offline::ArtefactMetadata meta = shard_meta();
  const std::string s0 = shard_file("m0.h5", 0, 2, meta);
  const std::string s1 = shard_file("m1.h5", 1, 2, meta);
  expect_merge_refused({s0}, {"1/2", "missing"});
  expect_merge_refused({s0, s1, s0}, {"0/2", "twice", "m0.h5"});
  offline::ArtefactMetadata other = meta;
  other.config_hash = "cfg-another-engine";
  const std::string x1 = shard_file("x1.h5", 1, 2, other);
  expect_merge_refused({s0, x1}, {"config hash differs", "cfg-another-engine", "x1.h5"});
  offline::RingTableGrid g = small_grid();
  g.film_nodes = 7;
  const std::string g1 = shard_file("g1.h5", 1, 2, meta, g);
  expect_merge_refused({s0, g1}, {"grid differs", "film_nodes=7", "g1.h5"});
  const std::string t1 = shard_file("t1.h5", 1, 3, meta);
  expect_merge_refused({s0, t1}, {"shard count differs"});
  // One byte of the shard's values changed after it was written.
  const std::string d1 = (*dir_ / "d1.h5").string();
  fs::copy_file(s1, d1);
  {
    // The float32 values are the largest block of the file: flip a byte in its middle.
    std::fstream io(d1, std::ios::in | std::ios::out | std::ios::binary);
    const auto size = static_cast<std::streamoff>(fs::file_size(d1));
    std::vector<char> bytes(static_cast<std::size_t>(size));
    io.read(bytes.data(), size);
    const offline::TableShard good = offline::read_table_shard(s1);
    // Four consecutive values from the middle: a 16-byte pattern found only in the data.
    char pattern[16];
    std::memcpy(pattern, good.part.values.data() + good.part.values.size() / 2, 16);
    const auto it = std::search(bytes.begin(), bytes.end(), pattern, pattern + 16);
    ASSERT_NE(it, bytes.end());
    io.seekp(it - bytes.begin());
    const char flipped = static_cast<char>(*it ^ 0x01);
    io.write(&flipped, 1);
  }
  expect_merge_refused({s0, d1}, {"d1.h5", "checksum mismatch"});
  // An artefact is not a shard.
  const std::string art = (*dir_ / "art.h5").string();
  (void)offline::merge_table_shards({s0, s1}, art);
  expect_merge_refused({art, s1}, {"art.h5", "an artefact, not a table shard"});
}

}  // namespace
