// The artefact container (issue 6): schema (models/artefact_schema.hpp), checksums
// (models/artefact_checksum.hpp), writer (offline/artefact_writer.hpp) and loader
// (rt/artefact.hpp).
//  - CRC-64/XZ against its published check value;
//  - the schema is self-consistent (every dimension, axis and index reference resolves);
//  - round trip: a real reduced sapphire model (offline::build_thermal_rom on a coarse mesh)
//    written and loaded gives a view equal to the original element for element, and a
//    models::SapphireRiskModel stepped and corrected on the loaded view is bit-identical to
//    one on the original; engine grids against models::BoreFilm, lubricant tables against
//    the laws they sample, within the uncertainty the schema states;
//  - determinism: two writes, identical dataset bytes and checksums, whatever the time;
//  - one test per rejection: each bad file made by damaging a good one (truncating it,
//    deleting a dataset, rewriting an attribute, writing NaN, swapping axis values,
//    flipping one byte of a dataset's data in the file, …), checking the error code and
//    that the message names the thing that is wrong; the ring tables' own cases (values
//    shape, film axis order, NaN in a float32 value, a flipped byte of the values, a false
//    uniform flag) and a shard file offered as an artefact;
//  - ring tables (schema 1.1): a models::RingEstimatorModel built on the loaded views steps
//    bit-identically to one on the in-memory tables and data for a few hundred steps; the
//    tables are on a small grid (seconds, also under ASan).
// Sharding and merging: test_artefact_shards.cpp.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "artefact_test_fixture.hpp"
#include "ringguard/models/artefact_checksum.hpp"
#include "ringguard/models/artefact_schema.hpp"
#include "ringguard/models/artefact_views.hpp"
#include "ringguard/models/bore_film.hpp"
#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/evaporation.hpp"
#include "ringguard/models/kinematics.hpp"
#include "ringguard/models/lubricant.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_tables.hpp"
#include "ringguard/models/sapphire_risk.hpp"
#include "ringguard/offline/artefact_writer.hpp"
#include "ringguard/offline/h5_writer.hpp"
#include "ringguard/offline/ring_tables.hpp"
#include "ringguard/offline/thermal_fe.hpp"
#include "ringguard/offline/thermal_rom.hpp"
#include "ringguard/rt/artefact.hpp"
#include "tolerance.hpp"

namespace {

namespace fs = std::filesystem;
namespace models = ringguard::models;
namespace offline = ringguard::offline;
namespace rt = ringguard::rt;
using rt::ArtefactError;

using ringguard::test::engine_config;
using ringguard::test::kHash;
using ringguard::test::metadata;
using ringguard::test::RingFixture;
using ringguard::test::SapphireFixture;

// ---------------------------------------------------------------------------------------------
// Files and the damage done to them.

class Hdf5File {
 public:
  explicit Hdf5File(const std::string& path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    id_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    if (id_ < 0) throw std::runtime_error("cannot open " + path);
  }
  ~Hdf5File() { H5Fclose(id_); }
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;
  [[nodiscard]] hid_t id() const { return id_; }

 private:
  hid_t id_{-1};
};

void set_string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0 || H5Awrite(attr, type, value.c_str()) < 0) {
    throw std::runtime_error("cannot write attribute " + name);
  }
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

std::string get_string_attribute(hid_t obj, const std::string& name) {
  const hid_t attr = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  std::string s(H5Tget_size(type) + 1, '\0');
  H5Aread(attr, type, s.data());
  H5Tclose(type);
  H5Aclose(attr);
  return s.substr(0, s.find('\0'));
}

void set_root_attribute(const std::string& file, const std::string& name,
                        const std::string& value) {
  Hdf5File f(file);
  set_string_attribute(f.id(), name, value);
}

void set_dataset_attribute(const std::string& file, const std::string& set, const std::string& name,
                           const std::string& value) {
  Hdf5File f(file);
  const hid_t d = H5Dopen2(f.id(), set.c_str(), H5P_DEFAULT);
  set_string_attribute(d, name, value);
  H5Dclose(d);
}

void delete_dataset(const std::string& file, const std::string& set) {
  Hdf5File f(file);
  if (H5Ldelete(f.id(), set.c_str(), H5P_DEFAULT) < 0) throw std::runtime_error("H5Ldelete");
}

std::vector<hsize_t> dims_of(hid_t d) {
  const hid_t space = H5Dget_space(d);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  return dims;
}

std::vector<double> read_doubles(const std::string& file, const std::string& set) {
  Hdf5File f(file);
  const hid_t d = H5Dopen2(f.id(), set.c_str(), H5P_DEFAULT);
  std::size_t n = 1;
  for (const auto x : dims_of(d)) n *= x;
  std::vector<double> v(n);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v;
}

// Overwrites all values (converted to the dataset's type by HDF5).
void write_doubles(const std::string& file, const std::string& set, const std::vector<double>& v) {
  Hdf5File f(file);
  const hid_t d = H5Dopen2(f.id(), set.c_str(), H5P_DEFAULT);
  if (H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    throw std::runtime_error("H5Dwrite " + set);
  }
  H5Dclose(d);
}

void write_value(const std::string& file, const std::string& set, std::size_t k, double x) {
  std::vector<double> v = read_doubles(file, set);
  v.at(k) = x;
  write_doubles(file, set, v);
}

// Replaces a dataset by one of `type` and `dims` holding `values`, keeping its attributes'
// text (units, checksum) so that only type or shape differ.
void recreate(const std::string& file, const std::string& set, hid_t type,
              const std::vector<hsize_t>& dims, const std::vector<double>& values) {
  Hdf5File f(file);
  hid_t d = H5Dopen2(f.id(), set.c_str(), H5P_DEFAULT);
  const std::string units = get_string_attribute(d, "units");
  const std::string sum = get_string_attribute(d, "checksum");
  H5Dclose(d);
  H5Ldelete(f.id(), set.c_str(), H5P_DEFAULT);
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  d = H5Dcreate2(f.id(), set.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (d < 0 || H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    throw std::runtime_error("recreate " + set);
  }
  set_string_attribute(d, "units", units);
  set_string_attribute(d, "checksum", sum);
  H5Dclose(d);
  H5Sclose(space);
}

// Flips the bits of one byte of element k of a contiguous float64 dataset, in the raw file
// (below HDF5): byte 0 of a little-endian double is the lowest of its mantissa, so the value
// stays finite and moves by a few ulp — only the checksum can tell.
void flip_data_byte(const std::string& file, const std::string& set, std::size_t k,
                    std::size_t element_bytes = 8) {
  haddr_t offset = HADDR_UNDEF;
  {
    Hdf5File f(file);
    const hid_t d = H5Dopen2(f.id(), set.c_str(), H5P_DEFAULT);
    offset = H5Dget_offset(d);
    H5Dclose(d);
  }
  if (offset == HADDR_UNDEF) throw std::runtime_error(set + " is not contiguous");
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  const auto pos = static_cast<std::streamoff>(offset + element_bytes * k);
  io.seekg(pos);
  char byte = 0;
  io.read(&byte, 1);
  byte = static_cast<char>(byte ^ 0x5A);
  io.seekp(pos);
  io.write(&byte, 1);
}

// Recomputes every dataset checksum and the root checksum, as a writer would have: a file
// whose values are bad but whose checksums are consistent (a solver that produced them).
void restamp(const std::string& file) {
  Hdf5File f(file);
  std::vector<std::pair<std::string, std::uint64_t>> sets;
  struct Ctx {
    std::vector<std::string> paths;
  } ctx;
  H5Lvisit(
      f.id(), H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t g, const char* name, const H5L_info_t*, void* data) -> herr_t {
        const hid_t o = H5Oopen(g, name, H5P_DEFAULT);
        if (H5Iget_type(o) == H5I_DATASET) static_cast<Ctx*>(data)->paths.push_back(name);
        H5Oclose(o);
        return 0;
      },
      &ctx);
  for (const auto& rel_path : ctx.paths) {
    const std::string p = "/" + rel_path;
    const hid_t d = H5Dopen2(f.id(), p.c_str(), H5P_DEFAULT);
    const hid_t t = H5Dget_type(d);
    const auto dims = dims_of(d);
    std::size_t n = 1;
    for (const auto x : dims) n *= x;
    models::DatasetValues v;
    v.dims.assign(dims.begin(), dims.end());
    std::vector<double> f64(n);
    std::vector<float> f32(n);
    std::vector<std::int32_t> i32(n);
    std::vector<std::uint8_t> u8(n);
    if (H5Tget_class(t) == H5T_FLOAT && H5Tget_size(t) == 4) {
      v.type = models::ElementType::kFloat32;
      H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, f32.data());
      v.f32 = f32;
    } else if (H5Tget_class(t) == H5T_FLOAT) {
      H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, f64.data());
      v.f64 = f64;
    } else if (H5Tget_size(t) == 1) {
      v.type = models::ElementType::kUInt8;
      H5Dread(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, u8.data());
      v.u8 = u8;
    } else {
      v.type = models::ElementType::kInt32;
      H5Dread(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, i32.data());
      v.i32 = i32;
    }
    const std::uint64_t sum = models::dataset_checksum(p, v);
    set_string_attribute(d, "checksum", models::checksum_hex(sum));
    sets.emplace_back(p, sum);
    H5Tclose(t);
    H5Dclose(d);
  }
  // Every root attribute (root_checksum skips created_utc and checksum itself).
  std::vector<std::pair<std::string, std::string>> attrs;
  hsize_t idx = 0;
  H5Aiterate2(
      f.id(), H5_INDEX_NAME, H5_ITER_INC, &idx,
      [](hid_t loc, const char* name, const H5A_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::pair<std::string, std::string>>*>(data)->emplace_back(
            name, get_string_attribute(loc, name));
        return 0;
      },
      &attrs);
  set_string_attribute(f.id(), "checksum",
                       models::checksum_hex(models::root_checksum(sets, attrs)));
}

// ---------------------------------------------------------------------------------------------
class ArtefactTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Per process: ctest runs the tests of this file in parallel processes.
    dir_ = new fs::path(fs::path(RINGGUARD_BINARY_DIR) / "tests" / "tmp" /
                        ("test_artefact." + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    config_ = new models::EngineConfig(engine_config());
    sapphire_ = new SapphireFixture(ringguard::test::build_sapphire());
    ring_ = new RingFixture(ringguard::test::build_ring(*config_));
    good_ = new std::string((*dir_ / "good.h5").string());
    summary_ = new offline::ArtefactWriteSummary(write(*good_, metadata()));
  }
  static offline::ArtefactWriteSummary write(const std::string& path,
                                             const offline::ArtefactMetadata& meta,
                                             int camera_period_steps = -1,
                                             const models::EngineConfig* config = nullptr) {
    return offline::write_artefact(
        path, config != nullptr ? *config : *config_, *sapphire_->online,
        camera_period_steps < 0 ? sapphire_->rom.camera_period_steps : camera_period_steps,
        sapphire_->drive, ring_->tables, ring_->data, meta);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete summary_;
    delete good_;
    delete ring_;
    delete sapphire_;
    delete config_;
    delete dir_;
  }

  // A copy of the good file to damage.
  static std::string copy(const std::string& name) {
    const std::string p = (*dir_ / name).string();
    fs::copy_file(*good_, p, fs::copy_options::overwrite_existing);
    return p;
  }

  static void expect_refused(const rt::ArtefactLoadResult& r, ArtefactError code,
                             const std::vector<std::string>& mentions) {
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.artefact, nullptr);
    EXPECT_EQ(r.error, code) << "got " << rt::to_string(r.error) << ": " << r.message;
    for (const auto& m : mentions) {
      EXPECT_NE(r.message.find(m), std::string::npos)
          << "message does not name \"" << m << "\": " << r.message;
    }
    std::printf("  %-20s %s\n", rt::to_string(r.error), r.message.c_str());
  }

  static fs::path* dir_;
  static models::EngineConfig* config_;
  static SapphireFixture* sapphire_;
  static RingFixture* ring_;
  static std::string* good_;
  static offline::ArtefactWriteSummary* summary_;
};
fs::path* ArtefactTest::dir_ = nullptr;
models::EngineConfig* ArtefactTest::config_ = nullptr;
SapphireFixture* ArtefactTest::sapphire_ = nullptr;
RingFixture* ArtefactTest::ring_ = nullptr;
std::string* ArtefactTest::good_ = nullptr;
offline::ArtefactWriteSummary* ArtefactTest::summary_ = nullptr;

// ---------------------------------------------------------------------------------------------
TEST(ArtefactChecksum, Crc64XzMatchesPublishedCheckValue) {
  // CRC-64/XZ catalogue check value (e.g. Greg Cook's CRC catalogue, xz-utils' tests).
  EXPECT_EQ(models::crc64("123456789"), 0x995DC9BBDF1939FAULL);
  EXPECT_EQ(models::crc64(""), 0x0ULL);
  std::uint64_t v = 0;
  ASSERT_TRUE(models::parse_checksum_hex(models::checksum_hex(0x0123456789abcdefULL), v));
  EXPECT_EQ(v, 0x0123456789abcdefULL);
  EXPECT_FALSE(models::parse_checksum_hex("0123456789abcdeg", v));
  EXPECT_FALSE(models::parse_checksum_hex("123", v));
}

TEST(ArtefactSchema, EveryReferenceResolves) {
  const models::ArtefactSchema& s = models::artefact_schema();
  EXPECT_EQ(s.name, "ringguard.artefact");
  EXPECT_EQ(s.version.major, 1);
  EXPECT_EQ(s.version.minor, 2);
  EXPECT_EQ(models::required_minor(s), 2);
  for (const auto& d : s.dimensions) {
    if (d.source == models::DimensionSource::kFixed) continue;
    const models::DatasetSpec* src = models::find_dataset(s, d.dataset);
    ASSERT_NE(src, nullptr) << d.name << ": source " << d.dataset;
    EXPECT_TRUE(src->required) << d.name;
    if (d.source == models::DimensionSource::kValue) {
      EXPECT_EQ(src->type, models::ElementType::kInt32) << d.name;
    } else {
      EXPECT_LT(d.axis, src->rank) << d.name;
    }
  }
  for (const auto& ds : s.datasets) {
    EXPECT_EQ(ds.path.front(), '/') << ds.path;
    EXPECT_FALSE(ds.units.empty()) << ds.path;
    EXPECT_GE(ds.rank, 1) << ds.path;
    for (int a = 0; a < ds.rank; ++a) {
      const auto& e = ds.shape[static_cast<std::size_t>(a)];
      if (!e.dimension.empty()) {
        EXPECT_NE(models::find_dimension(s, e.dimension), nullptr) << ds.path;
      }
    }
    for (std::size_t k = 0; k < ds.axes.size(); ++k) {
      const auto ax = ds.axes[k];
      if (ax.empty()) continue;
      const models::DatasetSpec* a = models::find_dataset(s, ax);
      ASSERT_NE(a, nullptr) << ds.path << " axis " << ax;
      EXPECT_TRUE(a->is_axis) << ax;
      // Axis k of a table runs along its dimension k.
      EXPECT_EQ(a->shape[0].dimension, ds.shape[k].dimension) << ds.path << " over " << ax;
    }
    EXPECT_LE(ds.rank, models::kMaxRank) << ds.path;
    EXPECT_LE(ds.since_minor, s.version.minor) << ds.path;
    if (!ds.index_into.empty()) {
      EXPECT_NE(models::find_dimension(s, ds.index_into), nullptr) << ds.path;
      EXPECT_EQ(ds.type, models::ElementType::kInt32) << ds.path;
    }
    if (ds.memory == models::MemoryLayout::kColumnMajor) {
      EXPECT_EQ(ds.rank, 2) << ds.path;
    }
  }
  models::SchemaVersion v;
  EXPECT_TRUE(models::parse_schema_version("1.12", v));
  EXPECT_EQ(v.minor, 12);
  EXPECT_FALSE(models::parse_schema_version("1", v));
  EXPECT_FALSE(models::parse_schema_version("1.x", v));
  EXPECT_FALSE(models::parse_schema_version(".1", v));
}

// ---------------------------------------------------------------------------------------------
TEST_F(ArtefactTest, RoundTripGivesBitIdenticalSapphireModel) {
  const rt::ArtefactLoadResult r = rt::load_artefact(*good_, kHash);
  ASSERT_TRUE(r.ok()) << rt::to_string(r.error) << ": " << r.message;
  const rt::Artefact& a = *r.artefact;
  EXPECT_EQ(a.info().checksum, summary_->checksum);
  EXPECT_EQ(a.info().config_hash, kHash);
  EXPECT_EQ(a.info().generator, "test_artefact");
  EXPECT_EQ(a.info().created_utc, "2025-01-31T12:00:00Z");
  EXPECT_TRUE(a.info().ignored_datasets.empty());
  EXPECT_EQ(a.sapphire_camera_period_steps(), 5);

  // The loaded view equals the original element for element.
  const models::SapphireRomView o = sapphire_->online->view();
  const models::SapphireRomView& l = a.sapphire();
  const auto same = [](auto x, auto y, const char* what) {
    ASSERT_EQ(x.size(), y.size()) << what;
    for (std::size_t k = 0; k < x.size(); ++k) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(static_cast<double>(x[k])),
                std::bit_cast<std::uint64_t>(static_cast<double>(y[k])))
          << what << "[" << k << "]";
    }
  };
  EXPECT_EQ(l.order, o.order);
  EXPECT_EQ(l.zone_count, o.zone_count);
  EXPECT_EQ(l.node_count, o.node_count);
  EXPECT_EQ(l.camera_count, o.camera_count);
  EXPECT_EQ(l.stress_point_count, o.stress_point_count);
  EXPECT_EQ(l.stress_point_count, 2);
  same(l.transition, o.transition, "transition");
  same(l.input, o.input, "input");
  same(l.uniform_coords, o.uniform_coords, "uniform_coords");
  same(l.node_output, o.node_output, "node_output");
  same(l.node_fe_index, o.node_fe_index, "node_fe_index");
  same(l.surface_nodes, o.surface_nodes, "surface_nodes");
  same(l.wall_inner_nodes, o.wall_inner_nodes, "wall_inner_nodes");
  same(l.wall_outer_nodes, o.wall_outer_nodes, "wall_outer_nodes");
  same(l.camera_output, o.camera_output, "camera_output");
  same(l.kalman_gain, o.kalman_gain, "kalman_gain");
  same(l.stress_output, o.stress_output, "stress_output");
  same(l.stress_offset_Pa, o.stress_offset_Pa, "stress_offset_Pa");
  same(l.stress_corr_row_begin, o.stress_corr_row_begin, "stress_corr_row_begin");
  same(l.stress_corr_node, o.stress_corr_node, "stress_corr_node");
  same(l.stress_corr_Pa_per_K, o.stress_corr_Pa_per_K, "stress_corr_Pa_per_K");
  same(l.stress_temperature_node, o.stress_temperature_node, "stress_temperature_node");
  same(l.transform_V_K, o.transform_V_K, "transform_V_K");
  same(l.inverse_T_K, o.inverse_T_K, "inverse_T_K");
  same(std::span<const double>(l.ambient_K), std::span<const double>(o.ambient_K), "ambient_K");
  same(std::span<const double>(l.film_wall_K), std::span<const double>(o.film_wall_K),
       "film_wall_K");
  same(l.limits.strength_temps_K, o.limits.strength_temps_K, "strength_temps_K");
  same(l.limits.strength_Pa, o.limits.strength_Pa, "strength_Pa");
  for (const auto& [x, y] :
       {std::pair{l.step_s, o.step_s},
        {l.reference_temp_K, o.reference_temp_K},
        {l.transform_t0_K, o.transform_t0_K},
        {l.transform_dt_K, o.transform_dt_K},
        {l.inverse_v0_K, o.inverse_v0_K},
        {l.inverse_dv_K, o.inverse_dv_K},
        {l.limits.surface_temp_limit_K, o.limits.surface_temp_limit_K},
        {l.limits.temp_ratio_base_K, o.limits.temp_ratio_base_K},
        {l.limits.wall_dT_limit_K, o.limits.wall_dT_limit_K},
        {l.limits.heating_rate_limit_K_per_s, o.limits.heating_rate_limit_K_per_s},
        {l.limits.heating_rate_window_s, o.limits.heating_rate_window_s},
        {l.limits.safety_factor, o.limits.safety_factor}}) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(y));
  }
  // The loaded matrices are column-major: (i, j) of A_d at [j·order + i], as in the ROM.
  const int n = l.order;
  EXPECT_EQ(l.transition[static_cast<std::size_t>(2 * n + 1)], sapphire_->rom.transition(1, 2));

  // Two risk models, stepped and corrected alike, agree bit for bit.
  models::SapphireRiskModel mo(o), ml(l);
  ASSERT_EQ(mo.status(), models::SapphireStatus::kOk);
  ASSERT_EQ(ml.status(), models::SapphireStatus::kOk);
  std::vector<double> flux(static_cast<std::size_t>(o.zone_count));
  std::vector<double> cam(static_cast<std::size_t>(o.camera_count));
  const std::vector<std::uint8_t> valid(cam.size(), 1);
  for (int k = 0; k < 200; ++k) {
    for (std::size_t z = 0; z < flux.size(); ++z) {
      flux[z] = 2e4 * (1.0 + std::sin(0.05 * k + static_cast<double>(z)));
    }
    ASSERT_EQ(mo.step(flux), ml.step(flux));
    if (k % a.sapphire_camera_period_steps() == 0) {
      for (std::size_t c = 0; c < cam.size(); ++c) cam[c] = 341.0 + 0.3 * static_cast<double>(c);
      ASSERT_EQ(mo.correct(cam, valid), ml.correct(cam, valid));
    }
  }
  same(ml.state(), mo.state(), "state");
  same(ml.node_temperatures_K(), mo.node_temperatures_K(), "node temperatures");
  same(ml.stresses_Pa(), mo.stresses_Pa(), "stresses");
  same(ml.heating_rates_K_per_s(), mo.heating_rates_K_per_s(), "heating rates");
  EXPECT_EQ(std::bit_cast<std::uint64_t>(ml.risk().index),
            std::bit_cast<std::uint64_t>(mo.risk().index));
  double moved = 0.0;  // the run meant something: the temperatures left T_ref
  for (const double t : mo.node_temperatures_K()) moved = std::max(moved, std::abs(t - 340.0));
  EXPECT_GT(moved, 0.5);

  const std::string text = rt::artefact_summary_text(a);
  const std::string json = rt::artefact_summary_json(a);
  EXPECT_NE(text.find("/sapphire/transition"), std::string::npos) << text;
  EXPECT_NE(json.find("\"config_hash\": \"cfg-0123456789abcdef\""), std::string::npos) << json;
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.back(), '}');
  std::printf("%s", text.c_str());
}

TEST_F(ArtefactTest, EngineAndLubricantMatchTheirSources) {
  const rt::ArtefactLoadResult r = rt::load_artefact(*good_, kHash);
  ASSERT_TRUE(r.ok()) << r.message;
  const models::EngineArtefactView& e = r.artefact->engine();
  const models::EngineConfig& c = *config_;
  EXPECT_EQ(e.bore_m, c.geometry.bore_m);
  EXPECT_EQ(e.stroke_m, c.geometry.stroke_m);
  EXPECT_EQ(e.conrod_m, c.geometry.conrod_m);
  EXPECT_EQ(e.pin_offset_m, c.geometry.pin_offset_m);
  EXPECT_EQ(e.ring_axial_width_m, c.ring.axial_width_m);
  EXPECT_EQ(e.ring_nodes, 91);
  ASSERT_EQ(e.bore_phi_rad.size(), 91U);
  EXPECT_CLOSE(e.bore_phi_rad[90], 2 * std::numbers::pi * 90 / 91, ringguard::test::rel(1e-15));
  // The bore grid is the one the cycle solver's BoreFilm uses.
  const double z_top = c.geometry.top_ring_tdc_z_m;
  const double z_bot = z_top + models::stroke_m(e.crank()) + c.ring.axial_width_m;
  const models::BoreFilm film(91, 60, z_top, z_bot, c.geometry.bore_m, z_top, 0.0);
  ASSERT_EQ(e.bore_z_m.size(), 60U);
  for (int k = 0; k < 60; ++k) {
    EXPECT_CLOSE(e.bore_z_m[static_cast<std::size_t>(k)], film.axial_centre_m(k),
                 ringguard::test::abs(1e-15));
  }

  // Tables against the laws, at the midpoints (the worst place for linear interpolation),
  // within the uncertainty the schema states.
  const models::LubricantArtefactView& lub = r.artefact->lubricant();
  const models::Antoine ant = models::antoine_constants(c.oil.species);
  double worst_mu = 0.0, worst_pv = 0.0;
  for (std::size_t i = 0; i + 1 < lub.viscosity_temperature_K.size(); ++i) {
    const double t = 0.5 * (lub.viscosity_temperature_K[i] + lub.viscosity_temperature_K[i + 1]);
    const double exact = models::viscosity(c.oil.lubricant, t).dynamic_Pa_s;
    const auto got = lub.viscosity_Pa_s(t);
    EXPECT_TRUE(got.in_range);
    worst_mu = std::max(worst_mu, std::abs(got.value / exact - 1.0));
  }
  for (std::size_t i = 0; i + 1 < lub.evaporation_temperature_K.size(); ++i) {
    const double t =
        0.5 * (lub.evaporation_temperature_K[i] + lub.evaporation_temperature_K[i + 1]);
    const double exact = models::vapour_pressure(ant, t).pressure_Pa;
    const auto got = models::interpolate(lub.evaporation_temperature_K, lub.vapour_pressure_Pa, t,
                                         lub.evaporation_extrapolation);
    worst_pv = std::max(worst_pv, std::abs(got.value / exact - 1.0));
  }
  std::printf(
      "midpoint interpolation error: viscosity %.3e, vapour pressure %.3e (stated 1e-3, "
      "5e-3)\n",
      worst_mu, worst_pv);
  EXPECT_LT(worst_mu, 1e-3);
  EXPECT_LT(worst_pv, 5e-3);
  // At the nodes the film rate is eq. (23) exactly; outside the axis the policy (clamp).
  const double h_d = models::mass_transfer_coefficient_m_per_s(
      {c.bore.gas_htc_W_per_m2K, c.bore.gas_density_kg_per_m3, c.bore.gas_cp_J_per_kgK,
       c.bore.gas_lewis_number});
  EXPECT_EQ(lub.mass_transfer_coefficient_m_per_s, h_d);
  const double t_node = lub.evaporation_temperature_K[300];
  EXPECT_EQ(lub.film_rate_m_per_s(t_node).value,
            models::evaporation_rate(ant, h_d, t_node, c.oil.lubricant.density_kg_per_m3)
                .film_rate_m_per_s);
  const auto cold = lub.viscosity_Pa_s(200.0);
  EXPECT_FALSE(cold.in_range);
  EXPECT_EQ(cold.value, lub.dynamic_viscosity_Pa_s[0]);
  const auto wrap = models::interpolate(e.bore_phi_rad, e.bore_phi_rad, 2 * std::numbers::pi,
                                        models::Extrapolation::kPeriodic);
  EXPECT_TRUE(wrap.in_range);
  EXPECT_CLOSE(wrap.value, 0.0, ringguard::test::abs(1e-12));
  EXPECT_TRUE(std::isnan(
      models::interpolate(e.bore_z_m, e.bore_z_m, -1.0, models::Extrapolation::kRefuse).value));
}

TEST_F(ArtefactTest, TwoWritesGiveIdenticalDatasetBytesAndChecksums) {
  const std::string a = (*dir_ / "det_a.h5").string(), b = (*dir_ / "det_b.h5").string();
  const auto sa = write(a, metadata("2025-01-01T00:00:00Z"));
  const auto sb = write(b, metadata(""));  // the time now
  EXPECT_EQ(sa.checksum, sb.checksum) << "the creation time is outside the checksum";
  EXPECT_EQ(sa.checksum, summary_->checksum);
  EXPECT_EQ(sa.dataset_checksums, sb.dataset_checksums);
  // Every dataset of the schema (the distortion only for a distorted bore).
  ASSERT_EQ(sa.dataset_checksums.size(),
            models::artefact_schema().datasets.size() - (ring_->data.distortion_m.empty() ? 1 : 0));
  Hdf5File fa(a), fb(b);
  for (const auto& [path, sum] : sa.dataset_checksums) {
    const hid_t da = H5Dopen2(fa.id(), path.c_str(), H5P_DEFAULT);
    const hid_t db = H5Dopen2(fb.id(), path.c_str(), H5P_DEFAULT);
    const hid_t ta = H5Dget_type(da), tb = H5Dget_type(db);
    ASSERT_GT(H5Tequal(ta, tb), 0) << path;
    ASSERT_EQ(dims_of(da), dims_of(db)) << path;
    const std::size_t bytes = H5Dget_storage_size(da);
    ASSERT_EQ(bytes, H5Dget_storage_size(db)) << path;
    std::vector<unsigned char> ba(bytes), bb(bytes);
    if (bytes > 0) {
      H5Dread(da, ta, H5S_ALL, H5S_ALL, H5P_DEFAULT, ba.data());
      H5Dread(db, tb, H5S_ALL, H5S_ALL, H5P_DEFAULT, bb.data());
    }
    EXPECT_EQ(ba, bb) << path;
    EXPECT_EQ(get_string_attribute(da, "checksum"), get_string_attribute(db, "checksum")) << path;
    H5Tclose(ta);
    H5Tclose(tb);
    H5Dclose(da);
    H5Dclose(db);
  }
  EXPECT_EQ(get_string_attribute(fa.id(), "checksum"), get_string_attribute(fb.id(), "checksum"));
  EXPECT_NE(get_string_attribute(fb.id(), "created_utc"), "2025-01-01T00:00:00Z");
  std::printf("artefact: %zu datasets, %llu bytes of data, root checksum %s\n",
              sa.dataset_checksums.size(), static_cast<unsigned long long>(sa.data_bytes),
              models::checksum_hex(sa.checksum).c_str());
}

TEST_F(ArtefactTest, WriterRefusesBadInput) {
  const std::string p = (*dir_ / "refused.h5").string();
  offline::ArtefactMetadata m = metadata();
  m.config_hash.clear();
  EXPECT_THROW((void)write(p, m, 5), std::invalid_argument);
  EXPECT_THROW((void)write(p, metadata(), 0), std::invalid_argument);
  models::EngineConfig bad = *config_;
  bad.geometry.bore_m = -1.0;
  EXPECT_THROW((void)write(p, metadata(), 5, &bad), std::invalid_argument);
  // Ring data of another configuration (more nodes) is refused, not written.
  models::EngineConfig other = *config_;
  other.numerics.nodes_around = 61;
  EXPECT_THROW((void)write(p, metadata(), 5, &other), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Rejections: one per case.

TEST_F(ArtefactTest, RejectsMissingFile) {
  expect_refused(rt::load_artefact((*dir_ / "nothing_here.h5").string(), kHash),
                 ArtefactError::kFileMissing, {"nothing_here.h5", "no such file"});
}

TEST_F(ArtefactTest, RejectsUnreadableFile) {
  // A directory where the file should be: unreadable as a file even for root.
  const fs::path d = *dir_ / "a_directory.h5";
  fs::create_directories(d);
  expect_refused(rt::load_artefact(d.string(), kHash), ArtefactError::kFileUnreadable,
                 {"a_directory.h5", "directory"});
}

TEST_F(ArtefactTest, RejectsNonHdf5File) {
  const std::string p = (*dir_ / "text.h5").string();
  std::ofstream(p) << "bore_m = 0.091\n";
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kNotHdf5, {"text.h5", "HDF5"});
}

TEST_F(ArtefactTest, RejectsTruncatedFile) {
  const std::string p = copy("truncated.h5");
  fs::resize_file(p, fs::file_size(p) / 2);
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kTruncated, {"truncated.h5"});
}

TEST_F(ArtefactTest, RejectsHdf5FileThatIsNotAnArtefact) {
  const std::string p = (*dir_ / "cycle.h5").string();
  {
    offline::H5Writer w(p);
    w.attribute("/", "schema", "ringguard.cycle/1");
    w.dataset("/step/time_s", std::vector<double>{0.0, 1.0}, {2}, "s");
    w.close();
  }
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kNotAnArtefact,
                 {"ringguard.cycle/1", "ringguard.artefact"});
}

TEST_F(ArtefactTest, RejectsMissingDataset) {
  const std::string p = copy("missing.h5");
  delete_dataset(p, "/sapphire/kalman_gain");
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kMissingDataset,
                 {"/sapphire/kalman_gain", "missing"});
}

TEST_F(ArtefactTest, RejectsNewerMajorVersion) {
  const std::string p = copy("newer.h5");
  set_root_attribute(p, "schema_version", "2.0");
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kSchemaTooNew, {"2.0", "1.2"});
}

TEST_F(ArtefactTest, RejectsOlderMajorVersion) {
  const std::string p = copy("older.h5");
  set_root_attribute(p, "schema_version", "0.9");
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kSchemaTooOld, {"0.9", "1.2"});
}

TEST_F(ArtefactTest, RejectsOlderMinorWithoutTheBoreGrid) {
  // A 1.1 file (no bore temperature grid): this loader needs 1.2, the minor that added it.
  const std::string p = copy("older_minor.h5");
  set_root_attribute(p, "schema_version", "1.1");
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kSchemaTooOld, {"1.1", "1.2"});
}

TEST_F(ArtefactTest, RejectsBoreGridAngleAtTwoPi) {
  // 2π is the first angle again: the schema's range admits it, the loader names it.
  const std::string p = copy("bore_grid_2pi.h5");
  write_value(p, "/sapphire/drive/bore_theta_rad", 7, 2.0 * std::numbers::pi);
  restamp(p);
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kOutOfRange,
                 {"/sapphire/drive/bore_theta_rad", "2 pi"});
}

TEST_F(ArtefactTest, AcceptsNewerMinorAndIgnoresItsExtraDataset) {
  const std::string p = copy("newer_minor.h5");
  {
    Hdf5File f(p);
    const hsize_t n = 3;
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t g = H5Gcreate2(f.id(), "/piston", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t d = H5Dcreate2(f.id(), "/piston/future_table", H5T_NATIVE_DOUBLE, space,
                               H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const double v[3] = {1.0, 2.0, 3.0};
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
    set_string_attribute(d, "units", "1");
    H5Dclose(d);
    H5Gclose(g);
    H5Sclose(space);
    set_string_attribute(f.id(), "schema_version", "1.3");
    set_string_attribute(f.id(), "piston_tables_note", "added by minor 3");
  }
  restamp(p);  // as a 1.3 writer would have stamped it
  const rt::ArtefactLoadResult r = rt::load_artefact(p, kHash);
  ASSERT_TRUE(r.ok()) << rt::to_string(r.error) << ": " << r.message;
  EXPECT_EQ(r.artefact->info().version.minor, 3);
  ASSERT_EQ(r.artefact->info().ignored_datasets.size(), 1U);
  EXPECT_EQ(r.artefact->info().ignored_datasets[0], "/piston/future_table");
  EXPECT_EQ(r.artefact->dataset("/piston/future_table"), nullptr);
}

TEST_F(ArtefactTest, RejectsWrongShape) {
  const std::string p = copy("shape.h5");
  const std::vector<double> v = read_doubles(p, "/sapphire/uniform_coords");
  const std::vector<double> shorter(v.begin(), v.end() - 1);
  recreate(p, "/sapphire/uniform_coords", H5T_IEEE_F64LE, {shorter.size()}, shorter);
  const std::string want = "[" + std::to_string(v.size()) + "]";
  const std::string found = "[" + std::to_string(shorter.size()) + "]";
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kWrongShape,
                 {"/sapphire/uniform_coords", "expected shape " + want, "found " + found, "order"});
}

TEST_F(ArtefactTest, RejectsWrongElementType) {
  {
    const std::string p = copy("type_f32.h5");
    recreate(p, "/engine/bore_m", H5T_IEEE_F32LE, {1}, read_doubles(p, "/engine/bore_m"));
    expect_refused(rt::load_artefact(p, kHash), ArtefactError::kWrongType,
                   {"/engine/bore_m", "float32", "float64"});
  }
  {
    const std::string p = copy("type_f64.h5");
    recreate(p, "/sapphire/order", H5T_IEEE_F64LE, {1}, read_doubles(p, "/sapphire/order"));
    expect_refused(rt::load_artefact(p, kHash), ArtefactError::kWrongType,
                   {"/sapphire/order", "float64", "int32"});
  }
}

TEST_F(ArtefactTest, RejectsWrongUnits) {
  const std::string p = copy("units.h5");
  set_dataset_attribute(p, "/engine/bore_m", "units", "mm");
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kWrongUnits,
                 {"/engine/bore_m", "\"mm\"", "\"m\""});
}

TEST_F(ArtefactTest, RejectsNonMonotonicAxis) {
  const std::string p = copy("axis.h5");
  std::vector<double> t = read_doubles(p, "/lubricant/viscosity_temperature_K");
  std::swap(t[10], t[11]);
  write_doubles(p, "/lubricant/viscosity_temperature_K", t);
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kNonMonotonic,
                 {"/lubricant/viscosity_temperature_K", "axis", "index 11"});
}

TEST_F(ArtefactTest, RejectsNaNAndInf) {
  {
    const std::string p = copy("nan.h5");
    write_value(p, "/lubricant/dynamic_viscosity_Pa_s", 17,
                std::numeric_limits<double>::quiet_NaN());
    expect_refused(rt::load_artefact(p, kHash), ArtefactError::kNonFinite,
                   {"/lubricant/dynamic_viscosity_Pa_s", "nan", "[17]"});
  }
  {
    // In a matrix: the index is given as (row, column) of the [rows, cols] dataset.
    const std::string p = copy("inf.h5");
    const int cols = sapphire_->online->view().order;
    write_value(p, "/sapphire/transition", static_cast<std::size_t>(2 * cols + 3),
                std::numeric_limits<double>::infinity());
    expect_refused(rt::load_artefact(p, kHash), ArtefactError::kNonFinite,
                   {"/sapphire/transition", "inf", "[2, 3]"});
  }
}

TEST_F(ArtefactTest, RejectsOutOfRangeValueAndIndex) {
  {
    const std::string p = copy("range.h5");
    write_value(p, "/engine/bore_m", 0, -0.091);
    expect_refused(rt::load_artefact(p, kHash), ArtefactError::kOutOfRange,
                   {"/engine/bore_m", "-0.091", "(0"});
  }
  {
    const std::string p = copy("index.h5");
    const int nodes = sapphire_->online->view().node_count;
    write_value(p, "/sapphire/surface_nodes", 0, nodes);
    expect_refused(rt::load_artefact(p, kHash), ArtefactError::kOutOfRange,
                   {"/sapphire/surface_nodes", "node_count = " + std::to_string(nodes)});
  }
}

TEST_F(ArtefactTest, RejectsChecksumMismatchOfOneFlippedByte) {
  const std::string p = copy("flipped.h5");
  const std::vector<double> before = read_doubles(p, "/sapphire/transition");
  flip_data_byte(p, "/sapphire/transition", 5);
  const std::vector<double> after = read_doubles(p, "/sapphire/transition");
  ASSERT_NE(before[5], after[5]);
  ASSERT_TRUE(std::isfinite(after[5]));
  ASSERT_LT(std::abs(after[5] - before[5]), 1e-12 * std::abs(before[5]) + 1e-300);
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kChecksumMismatch,
                 {"/sapphire/transition", "checksum mismatch"});
}

TEST_F(ArtefactTest, RejectsRewrittenRootAttributeByRootChecksum) {
  // Someone "fixes" the config hash by hand: the root checksum covers it.
  const std::string p = copy("rehashed.h5");
  set_root_attribute(p, "config_hash", "cfg-someone-else");
  expect_refused(rt::load_artefact(p, "cfg-someone-else"), ArtefactError::kChecksumMismatch,
                 {"root checksum"});
}

TEST_F(ArtefactTest, RejectsConfigHashMismatch) {
  expect_refused(rt::load_artefact(*good_, "cfg-fedcba9876543210"),
                 ArtefactError::kConfigHashMismatch, {kHash, "cfg-fedcba9876543210"});
  // Inspection (no configuration) loads it.
  EXPECT_TRUE(rt::load_artefact_for_inspection(*good_).ok());
}

TEST_F(ArtefactTest, RejectsModelThatFailsItsOwnValidation) {
  // Each value in range, consistently checksummed, but the ratio base above the limit.
  const std::string p = copy("invalid_model.h5");
  write_value(p, "/sapphire/limits/temp_ratio_base_K", 0, 500.0);
  restamp(p);
  const rt::ArtefactLoadResult r = rt::load_artefact(p, kHash);
  expect_refused(r, ArtefactError::kInvalidModel, {"/sapphire", "models::validate"});
  const std::string json = rt::load_result_json(r);
  EXPECT_NE(json.find("\"ok\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"error\": \"invalid_model\""), std::string::npos) << json;
}

// ---------------------------------------------------------------------------------------------
// The ring tables and the estimator's ring data (schema 1.1).

TEST_F(ArtefactTest, RingEstimatorFromLoadedArtefactIsBitIdentical) {
  const rt::ArtefactLoadResult r = rt::load_artefact(*good_, kHash);
  ASSERT_TRUE(r.ok()) << rt::to_string(r.error) << ": " << r.message;
  const rt::Artefact& a = *r.artefact;
  const models::RingTablesView o = ring_->tables.view();
  const models::RingTablesView& l = a.ring_tables();
  const auto same = [](auto x, auto y, const std::string& what) {
    ASSERT_EQ(x.size(), y.size()) << what;
    for (std::size_t k = 0; k < x.size(); ++k) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(static_cast<double>(x[k])),
                std::bit_cast<std::uint64_t>(static_cast<double>(y[k])))
          << what << "[" << k << "]";
    }
  };
  for (const auto& [fo, fl, name] : {std::tuple{&o.upstroke, &l.upstroke, "upstroke"},
                                     std::tuple{&o.downstroke, &l.downstroke, "downstroke"}}) {
    const std::string n(name);
    same(fo->film.nodes, fl->film.nodes, n + " film");
    same(fo->supply.nodes, fl->supply.nodes, n + " supply");
    same(fo->gas.nodes, fl->gas.nodes, n + " gas");
    same(fo->squeeze.nodes, fl->squeeze.nodes, n + " squeeze");
    same(fo->values, fl->values, n + " values");
    same(fo->flooded_inlet, fl->flooded_inlet, n + " inlet");
    same(fo->detach_psi, fl->detach_psi, n + " detach");
    EXPECT_EQ(fo->film.uniform, fl->film.uniform) << n;
    EXPECT_EQ(fo->supply.uniform, fl->supply.uniform) << n;
    EXPECT_EQ(fo->gas.uniform, fl->gas.uniform) << n;
    EXPECT_EQ(fo->squeeze.uniform, fl->squeeze.uniform) << n;
    EXPECT_STREQ(fo->film.name, fl->film.name) << n;
  }
  EXPECT_TRUE(l.upstroke.film.uniform);  // the generator's X axis is uniform, G and Ŝ cubic
  EXPECT_FALSE(l.upstroke.gas.uniform);
  same(o.asperity.values, l.asperity.values, "asperity");
  same(o.viscosity.values, l.viscosity.values, "viscosity");
  same(o.evaporation.values, l.evaporation.values, "evaporation");
  for (const auto& [x, y] : {std::pair{o.asperity.x0, l.asperity.x0},
                             {o.asperity.dx, l.asperity.dx},
                             {o.viscosity.x0, l.viscosity.x0},
                             {o.viscosity.dx, l.viscosity.dx},
                             {o.evaporation.x0, l.evaporation.x0},
                             {o.evaporation.dx, l.evaporation.dx},
                             {o.sigma_m, l.sigma_m},
                             {o.width_m, l.width_m},
                             {o.curvature_per_m, l.curvature_per_m},
                             {o.below_ring_factor, l.below_ring_factor},
                             {o.boundary_friction, l.boundary_friction},
                             {o.regime_share, l.regime_share}}) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(y));
  }
  const models::RingEstimatorDataView od = ring_->data.view();
  const models::RingEstimatorDataView& ld = a.ring_estimator_data();
  same(od.compliance_m_per_N_per_m, ld.compliance_m_per_N_per_m, "compliance");
  same(od.dry_fit_clearance_m, ld.dry_fit_clearance_m, "dry fit");
  same(od.distortion_m, ld.distortion_m, "distortion");
  const auto& go = od.geometry;
  const auto& gl = ld.geometry;
  EXPECT_EQ(gl.nodes, go.nodes);
  EXPECT_EQ(gl.bore_axial_nodes, go.bore_axial_nodes);
  for (const auto& [x, y] : {std::pair{go.crank.crank_radius_m, gl.crank.crank_radius_m},
                             {go.crank.conrod_length_m, gl.crank.conrod_length_m},
                             {go.crank.pin_offset_m, gl.crank.pin_offset_m},
                             {go.top_ring_tdc_z_m, gl.top_ring_tdc_z_m},
                             {go.ring_width_m, gl.ring_width_m},
                             {go.elastic_pressure_Pa, gl.elastic_pressure_Pa},
                             {go.ambient_pressure_Pa, gl.ambient_pressure_Pa},
                             {go.bore_z_top_m, gl.bore_z_top_m},
                             {go.bore_z_bottom_m, gl.bore_z_bottom_m},
                             {go.bore_m, gl.bore_m},
                             {go.ring_wear.wear_coefficient, gl.ring_wear.wear_coefficient},
                             {go.ring_wear.hardness_Pa, gl.ring_wear.hardness_Pa},
                             {go.bore_wear.wear_coefficient, gl.bore_wear.wear_coefficient},
                             {go.bore_wear.hardness_Pa, gl.bore_wear.hardness_Pa}}) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(y));
  }
  // The drive the writer was given.
  const models::SapphireDriveView& dr = a.sapphire_drive();
  EXPECT_EQ(dr.zones_around, 2);
  EXPECT_EQ(dr.zones_axial, 2);
  EXPECT_FALSE(dr.pattern_input);
  EXPECT_EQ(dr.input_count(), a.sapphire().zone_count);
  EXPECT_EQ(dr.z_max_m, 0.1);
  EXPECT_EQ(dr.zone_of(0.1, 0.01), 0);
  EXPECT_EQ(dr.zone_of(0.1 + std::numbers::pi, 0.09), 3);
  EXPECT_EQ(dr.zone_of(0.1, 0.2), -1);
  // The bore temperature grid: the fixture's monitoring outputs cover the whole inner surface
  // of its 8 x 4 x 2 mesh, so 8 angles 2 pi i / 8 and 5 rows 0.025 j apart, and each grid
  // point's node output sits on the FE node (i, j, k_r = 0) of a mesh rebuilt here.
  ASSERT_EQ(dr.bore_theta_rad.size(), 8U);
  ASSERT_EQ(dr.bore_z_m.size(), 5U);
  ASSERT_EQ(dr.bore_node.size(), 40U);
  const offline::CylinderThermalFe mesh({0.0455, 0.0555, 0.1, 8, 4, 2},
                                        offline::sapphire_material(), offline::ThermalBcs{});
  for (int j = 0; j < 5; ++j) {
    EXPECT_NEAR(dr.bore_z_m[static_cast<std::size_t>(j)], 0.025 * j, 1e-15);
    for (int i = 0; i < 8; ++i) {
      EXPECT_NEAR(dr.bore_theta_rad[static_cast<std::size_t>(i)], std::numbers::pi * i / 4, 1e-15);
      const int k = dr.bore_node[static_cast<std::size_t>(j * 8 + i)];
      EXPECT_EQ(a.sapphire().node_fe_index[static_cast<std::size_t>(k)], mesh.node_index(i, j, 0))
          << i << ", " << j;
    }
  }

  // Two estimators, one on the in-memory tables and data, one on the loaded memory, stepped
  // alike over 2.5 cycles at 1500 rpm with a firing-like pressure: bit-identical outputs.
  const models::RingEstimatorModel mo(o, od), ml(l, ld);
  ASSERT_TRUE(mo.ok()) << mo.error();
  ASSERT_TRUE(ml.ok()) << ml.error();
  models::RingEstimator eo(mo), el(ml);
  const int n = gl.nodes, m = gl.bore_axial_nodes;
  std::vector<double> film_t(static_cast<std::size_t>(n)), bore_t(static_cast<std::size_t>(n * m));
  for (int i = 0; i < n; ++i) {
    film_t[static_cast<std::size_t>(i)] = 373.15 + 8.0 * std::cos(2 * std::numbers::pi * i / n);
    for (int k = 0; k < m; ++k) {
      bore_t[static_cast<std::size_t>(i * m + k)] = film_t[static_cast<std::size_t>(i)] - 0.2 * k;
    }
  }
  int good_steps = 0;
  double h_lo = 1.0, h_hi = 0.0;
  for (int step = 0; step < 400; ++step) {
    models::RingEstimatorInputs in;
    in.time_step_s = 5e-4;
    in.speed_rpm = 1500.0;
    in.crank_deg = 4.5 * step;
    const double phase = std::fmod(in.crank_deg, 720.0) - 360.0;
    in.cylinder_pressure_Pa = 1e5 + 40e5 * std::exp(-phase * phase / (40.0 * 40.0));
    in.back_pressure_Pa = 1e5 + 0.8 * (in.cylinder_pressure_Pa - 1e5);
    in.film_temperature_K = film_t;
    in.bore_temperature_K = bore_t;
    const models::EstimatorStatus so = eo.step(in), sl = el.step(in);
    ASSERT_EQ(so, sl) << "step " << step;
    if (so == models::EstimatorStatus::kOk || so == models::EstimatorStatus::kOutOfTableRange) {
      ++good_steps;
    }
    same(eo.h_min_m(), el.h_min_m(), "h_min step " + std::to_string(step));
    same(eo.friction_N_per_m(), el.friction_N_per_m(), "friction step " + std::to_string(step));
    same(eo.film_left_m(), el.film_left_m(), "film left step " + std::to_string(step));
    same(eo.load_asperity_N_per_m(), el.load_asperity_N_per_m(), "asperity");
    for (const double h : eo.h_min_m()) {
      h_lo = std::min(h_lo, h);
      h_hi = std::max(h_hi, h);
    }
  }
  same(eo.bore_wear_m(), el.bore_wear_m(), "bore wear");
  same(eo.ring_wear_m(), el.ring_wear_m(), "ring wear");
  EXPECT_EQ(std::bit_cast<std::uint64_t>(eo.total_friction_power_W()),
            std::bit_cast<std::uint64_t>(el.total_friction_power_W()));
  // The run meant something: mostly converged, films that moved over the cycle.
  std::printf("ring estimator on the artefact: %d of 400 steps converged, h_min %.3g .. %.3g m\n",
              good_steps, h_lo, h_hi);
  EXPECT_GT(good_steps, 300);
  EXPECT_GT(h_lo, 0.0);
  EXPECT_GT(h_hi, 2.0 * h_lo);

  const std::string text = rt::artefact_summary_text(a);
  EXPECT_NE(text.find("ring upstroke"), std::string::npos) << text;
  EXPECT_NE(text.find("/ring/upstroke/values  float32 [8, 4, 4, 5, 4]"), std::string::npos) << text;
  const std::string json = rt::artefact_summary_json(a);
  EXPECT_NE(json.find("\"ring\": {\"upstroke\": {\"film_nodes\": 8"), std::string::npos) << json;
}

TEST_F(ArtefactTest, RejectsRingValuesOfWrongShape) {
  const std::string p = copy("ring_shape.h5");
  const std::vector<double> v = read_doubles(p, "/ring/upstroke/values");
  // One quantity short per node: [8, 4, 4, 5, 3].
  std::vector<double> shorter(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 4 * 3));
  recreate(p, "/ring/upstroke/values", H5T_IEEE_F32LE, {8, 4, 4, 5, 3}, shorter);
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kWrongShape,
                 {"/ring/upstroke/values", "expected shape [8, 4, 4, 5, 4]",
                  "found [8, 4, 4, 5, 3]", "face_quantities"});
}

TEST_F(ArtefactTest, RejectsNonMonotonicRingFilmAxis) {
  const std::string p = copy("ring_axis.h5");
  std::vector<double> x = read_doubles(p, "/ring/upstroke/film_axis");
  std::swap(x[2], x[3]);
  write_doubles(p, "/ring/upstroke/film_axis", x);
  restamp(p);  // consistent checksums: only the order is wrong
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kNonMonotonic,
                 {"/ring/upstroke/film_axis", "axis", "index 3"});
}

TEST_F(ArtefactTest, RejectsNaNInRingValue) {
  const std::string p = copy("ring_nan.h5");
  // Flat index 37 of [8, 4, 4, 5, 4] is [0, 0, 1, 4, 1].
  write_value(p, "/ring/upstroke/values", 37, std::numeric_limits<double>::quiet_NaN());
  restamp(p);
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kNonFinite,
                 {"/ring/upstroke/values", "nan", "[0, 0, 1, 4, 1]"});
}

TEST_F(ArtefactTest, RejectsFlippedByteInRingValues) {
  const std::string p = copy("ring_flip.h5");
  const std::vector<double> before = read_doubles(p, "/ring/downstroke/values");
  std::size_t k = 0;  // a non-zero value: its lowest mantissa byte flips, it stays finite
  while (k < before.size() && before[k] == 0.0) ++k;
  ASSERT_LT(k, before.size());
  flip_data_byte(p, "/ring/downstroke/values", k, 4);
  const std::vector<double> after = read_doubles(p, "/ring/downstroke/values");
  ASSERT_NE(before[k], after[k]);
  ASSERT_TRUE(std::isfinite(after[k]));
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kChecksumMismatch,
                 {"/ring/downstroke/values", "checksum mismatch"});
}

TEST_F(ArtefactTest, RejectsFalseUniformAxisFlag) {
  // The gas axis (cubic nodes) flagged uniform: a lookup by division would pick wrong cells.
  const std::string p = copy("ring_uniform.h5");
  write_value(p, "/ring/upstroke/axis_uniform", 2, 1.0);
  restamp(p);
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kInvalidModel,
                 {"/ring/upstroke/axis_uniform", "gas", "not equally spaced"});
}

TEST_F(ArtefactTest, RejectsRingDataTheEstimatorRefuses) {
  // Tables made for another ring width than the engine's: each value in range and
  // checksummed, but the estimator's cross-check refuses the pair.
  const std::string p = copy("ring_width.h5");
  write_value(p, "/ring/width_m", 0, 1.5 * config_->ring.axial_width_m);
  restamp(p);
  const rt::ArtefactLoadResult r = rt::load_artefact(p, kHash);
  expect_refused(r, ArtefactError::kInvalidModel, {"/ring", "tables.width_m"});
}

TEST_F(ArtefactTest, RejectsTableShardAsArtefact) {
  const std::string p = (*dir_ / "shard_1_of_2.h5").string();
  offline::RingTablePart part;  // an empty part 1 of 2: the file kind is what is refused
  part.index = 1;
  part.count = 2;
  offline::write_table_shard(p, part, ringguard::test::small_grid(), metadata(), {});
  expect_refused(rt::load_artefact(p, kHash), ArtefactError::kNotAnArtefact,
                 {"shard_1_of_2.h5", "ring-table shard", "1/2", "ringguard tables merge"});
}

}  // namespace
