// The engine configuration: the TOML loader (tools/config/engine_config_toml.hpp), the
// schema's validate() and interpolators (models/.../engine_config.hpp) and config_hash.
//
// Independent references: unit conversions against hand values (°C + 273.15, deg·π/180
// typed out), messages against the exact text the README documents, the interpolators
// against hand-computed linear interpolation, FNV-1a against its published test vectors.
// Bad configurations are written into a per-test temporary folder.
#include <gtest/gtest.h>

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <system_error>
#include <vector>

#include "config/engine_config_toml.hpp"
#include "ringguard/models/engine_config.hpp"
#include "tolerance.hpp"

namespace {

namespace fs = std::filesystem;
using ringguard::config::config_hash;
using ringguard::config::ConfigError;
using ringguard::config::load_engine_config;
using ringguard::models::BoreMap;
using ringguard::models::EngineConfig;
using ringguard::models::Table1D;
using ringguard::test::abs;
using ringguard::test::rel;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;
constexpr auto kTight = rel(1e-15);  // a conversion is one rounding from the hand value

std::string source_path(const std::string& rel_path) {
  return std::string(RINGGUARD_SOURCE_DIR) + "/" + rel_path;
}

// A small, valid configuration: the required keys and one of each kind of input that the
// tests below change. Lines are searched by their text, so each key appears once.
const std::string kBase = R"(schema_version = 1
name = "unit_test"

[geometry]
bore_m = 0.091
stroke_m = 0.090
conrod_m = 0.1692
compression_ratio = 9.0
top_ring_tdc_z_m = 0.005

[ring]
axial_width_m = 1.2e-3
radial_thickness_m = 3.5e-3
tangential_tension_N = 10.0

[bore]
temperature_axial = { z_m = [0.0, 0.1], T_C = [70.0, 60.0] }

[[bore.hot_spot]]
angle_deg = 35.0
axial_m = 0.00928
amplitude_K = 100.0
width_angle_deg = 8.0

[oil]
temperature_C = 80.0

[operating]
speed_rpm = 1500.0
intake_pressure_Pa = 115114.5

[numerics]
nodes_around = 91
)";

// `text` with the one occurrence of `from` replaced by `to` (fails the test when `from` is
// not there exactly once, so that a stale pattern cannot pass silently).
std::string edit(const std::string& text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << "pattern not found: " << from;
  if (p == std::string::npos) return text;
  EXPECT_EQ(text.find(from, p + 1), std::string::npos) << "pattern not unique: " << from;
  return text.substr(0, p) + to + text.substr(p + from.size());
}

// 1-based number of the first line of `text` that contains `needle`; 0 when none.
int line_with(const std::string& text, const std::string& needle) {
  const auto p = text.find(needle);
  if (p == std::string::npos) return 0;
  int line = 1;
  for (std::size_t i = 0; i < p; ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

std::string shortest(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

class EngineConfigFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("ringguard_cfg_" + std::string(info->test_suite_name()) + "_" + info->name());
    std::error_code ec;
    fs::remove_all(dir_, ec);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // The problems of a configuration that must not load (an empty list fails the test).
  std::vector<std::string> problems(const std::string& name, const std::string& text) {
    const std::string path = write(name, text);
    try {
      (void)load_engine_config(path);
    } catch (const ConfigError& e) {
      return e.problems();
    }
    ADD_FAILURE() << name << " loaded, but it should have been refused";
    return {};
  }

  // The one problem of a configuration with exactly one mistake.
  std::string problem(const std::string& name, const std::string& text) {
    const auto p = problems(name, text);
    EXPECT_EQ(p.size(), 1U) << joined(p);
    return p.empty() ? std::string() : p.front();
  }

  static std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += x + "\n";
    return s;
  }

  [[nodiscard]] std::string at(const std::string& name, int line) const {
    return (dir_ / name).string() + ":" + std::to_string(line) + ": ";
  }

  fs::path dir_;
};

// ---------------------------------------------------------------------------------------
// The shipped configurations.

TEST(ShippedConfigs, OpticalEngineLoadsAndValidates) {
  const EngineConfig c = load_engine_config(source_path("tools/configs/optical_engine.toml"));
  EXPECT_TRUE(ringguard::models::validate(c).empty());
  EXPECT_EQ(c.name, "optical_engine");
  // PHYSICS.md: bore 91.00 mm, stroke 90.00 mm, rod 169.20 mm; sapphire 345 GPa; 1500 rpm.
  EXPECT_EQ(c.geometry.bore_m, 0.091);
  EXPECT_EQ(c.geometry.stroke_m, 0.090);
  EXPECT_EQ(c.geometry.conrod_m, 0.1692);
  EXPECT_EQ(c.bore.youngs_modulus_Pa, 345e9);
  EXPECT_EQ(c.operating.speed_rpm, 1500.0);
  EXPECT_EQ(c.operating.pressure_model,
            ringguard::models::CylinderPressureModel::kMotoredPolytropic);
  // PHYSICS.md SAE 5W-30 Vogel set and squalane.
  EXPECT_EQ(c.oil.lubricant.vogel_a_cSt, 0.076642);
  EXPECT_EQ(c.oil.lubricant.vogel_b_degC, 1009.863);
  EXPECT_EQ(c.oil.lubricant.vogel_c_degC, 109.047);
  EXPECT_EQ(c.oil.species, ringguard::models::OilSpecies::kSqualane);
  EXPECT_TRUE(c.bore.hot_spots.empty());
  EXPECT_TRUE(c.bore.distortion.empty());
  // The sapphire cylinder: enabled, PHYSICS.md strengths (400 MPa at 20 °C, 275 MPa at
  // 500 °C) and a through-wall limit below the shock scale R ≈ 140 K.
  const auto& s = c.sapphire;
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.gas_correlation, ringguard::models::GasCorrelation::kWoschni);
  ASSERT_EQ(s.tensile_strength_Pa.x.size(), 2U);
  EXPECT_CLOSE(s.tensile_strength_Pa.x[0], 293.15, kTight);
  EXPECT_CLOSE(s.tensile_strength_Pa.x[1], 773.15, kTight);
  EXPECT_EQ(s.tensile_strength_Pa.y[0], 400e6);
  EXPECT_EQ(s.tensile_strength_Pa.y[1], 275e6);
  EXPECT_LT(s.through_wall_delta_limit_K, 140.0);
  EXPECT_CLOSE(s.outer_ambient_K, 298.15, kTight);
  EXPECT_CLOSE(s.surface_temperature_limit_K, 423.15, kTight);
  // The cylinder holds the ring's band 5 mm … 5 + 90 + 1.2 mm.
  EXPECT_LE(s.top_end_z_m, 0.005);
  EXPECT_GE(s.top_end_z_m + s.length_m, 0.0962);
}

TEST(ShippedConfigs, DieselHotSpotCaseLoadsAndValidates) {
  const EngineConfig c = load_engine_config(source_path("tools/configs/diesel_5p9_hotspot.toml"));
  EXPECT_TRUE(ringguard::models::validate(c).empty());
  EXPECT_EQ(c.geometry.bore_m, 0.1022);
  EXPECT_EQ(c.operating.speed_rpm, 2900.0);
  // Five hot spots at 35°, 105°, 180°, 250°, 325° near TRR ≈ 9.28 mm (PHYSICS.md), +100 K.
  ASSERT_EQ(c.bore.hot_spots.size(), 5U);
  const std::array<double, 5> deg{35.0, 105.0, 180.0, 250.0, 325.0};
  for (std::size_t i = 0; i < deg.size(); ++i) {
    EXPECT_CLOSE(c.bore.hot_spots[i].angle_rad, deg[i] / 180.0 * kPi, kTight) << i;
    EXPECT_EQ(c.bore.hot_spots[i].axial_m, 0.00928) << i;
    EXPECT_EQ(c.bore.hot_spots[i].amplitude_K, 100.0) << i;
  }
  // Base ≈ 180 °C at TRR, so the spot centre is ≈ 280 °C.
  EXPECT_CLOSE(c.bore.temperature_axial_K.at(0.00928), 453.15, kTight);
  EXPECT_CLOSE(c.bore.temperature_K(35.0 / 180.0 * kPi, 0.00928), 553.15, rel(1e-12));
  // Grey cast-iron liner: no [sapphire] table, so no sapphire cylinder.
  EXPECT_FALSE(c.sapphire.enabled);
}

TEST(ShippedConfigs, HashesDifferAndAreSixteenHexDigits) {
  const auto a = config_hash(load_engine_config(source_path("tools/configs/optical_engine.toml")));
  const auto b =
      config_hash(load_engine_config(source_path("tools/configs/diesel_5p9_hotspot.toml")));
  EXPECT_NE(a, b);
  for (const auto& h : {a, b}) {
    EXPECT_EQ(h.size(), 16U);
    EXPECT_EQ(h.find_first_not_of("0123456789abcdef"), std::string::npos) << h;
  }
}

// ---------------------------------------------------------------------------------------
// Unit conversions, against hand values.

TEST_F(EngineConfigFiles, ConvertsCelsiusAndDegreesToSi) {
  const EngineConfig c = load_engine_config(write("base.toml", kBase));
  EXPECT_CLOSE(c.oil.temperature_K, 353.15, kTight);                               // 80 °C
  EXPECT_CLOSE(c.bore.temperature_axial_K.y[0], 343.15, kTight);                   // 70 °C
  EXPECT_CLOSE(c.bore.temperature_axial_K.y[1], 333.15, kTight);                   // 60 °C
  EXPECT_CLOSE(c.bore.hot_spots[0].angle_rad, 0.6108652381980153, kTight);         // 35°
  EXPECT_CLOSE(c.bore.hot_spots[0].width_angle_rad, 0.13962634015954636, kTight);  // 8°
  EXPECT_EQ(c.bore.hot_spots[0].amplitude_K, 100.0);  // a difference: stays in K
  EXPECT_EQ(c.bore.temperature_axial_K.x[1], 0.1);    // metres as written
}

TEST_F(EngineConfigFiles, SiSpellingReadsWithoutConversion) {
  std::string t = edit(kBase, "temperature_C = 80.0", "temperature_K = 353.15");
  t = edit(t, "angle_deg = 35.0", "angle_rad = 0.6108652381980153");
  t = edit(t, "T_C = [70.0, 60.0]", "T_K = [343.15, 333.15]");
  const EngineConfig c = load_engine_config(write("si.toml", t));
  EXPECT_EQ(c.oil.temperature_K, 353.15);
  EXPECT_EQ(c.bore.hot_spots[0].angle_rad, 0.6108652381980153);
  EXPECT_EQ(c.bore.temperature_axial_K.y[0], 343.15);
}

TEST(Fixture, MapsAndCsvTablesLoad) {
  const EngineConfig c = load_engine_config(source_path("tests/data/config/maps.toml"));
  EXPECT_TRUE(ringguard::models::validate(c).empty());
  // Temperature map: 4 angles × 2 depths, rows given out of order; °C → K.
  const auto& tm = c.bore.temperature_map_K;
  ASSERT_EQ(tm.angle_rad.size(), 4U);
  ASSERT_EQ(tm.z_m.size(), 2U);
  EXPECT_CLOSE(tm.angle_rad[1], kPi / 2.0, kTight);
  EXPECT_CLOSE(tm.at(0.0, 0.0), 343.15, kTight);
  EXPECT_CLOSE(tm.at(kPi, 0.1), 337.15, kTight);  // 64 °C
  // Midway in both: ((70 + 72)/2 + (60 + 62)/2)/2 = 66 °C.
  EXPECT_CLOSE(c.bore.temperature_K(kPi / 4.0, 0.05), 339.15, rel(1e-14));
  EXPECT_CLOSE(c.bore.distortion_m(0.0, 0.0), 5e-6, kTight);
  EXPECT_CLOSE(c.bore.distortion_m(kPi / 2.0, 0.05), -3.75e-6, rel(1e-12));
  // Supplied film: one angle, so constant around the bore; linear in z.
  EXPECT_EQ(c.operating.supply, ringguard::models::SupplyMode::kMap);
  EXPECT_CLOSE(c.operating.supply_map_m.at(1.0, 0.025), 1.5e-6, rel(1e-12));
  EXPECT_CLOSE(c.operating.supply_map_m.at(4.0, 0.025), 1.5e-6, rel(1e-12));
  // Crank-angle tables from CSV files.
  EXPECT_EQ(c.operating.cylinder_pressure_Pa.x.size(), 5U);
  EXPECT_CLOSE(c.operating.cylinder_pressure_Pa.at(270.0), 0.5 * (115000.0 + 2.1e6), kTight);
  EXPECT_CLOSE(c.operating.piston_lateral_m.at(180.0), 1e-5, kTight);
}

// ---------------------------------------------------------------------------------------
// Error messages: file, line, key, value and the accepted range (README.md "Errors").

TEST_F(EngineConfigFiles, OutOfRangeNamesFileLineKeyValueAndRange) {
  const std::string t = edit(kBase, "axial_width_m = 1.2e-3", "axial_width_m = 0.05");
  EXPECT_EQ(problem("range.toml", t),
            at("range.toml", line_with(t, "axial_width_m")) +
                "ring.axial_width_m = 0.05 is out of range (accepted: 0.0002 … 0.01 m)");
}

TEST_F(EngineConfigFiles, ConvertedValueShowsBothUnits) {
  const std::string t = edit(kBase, "temperature_C = 80.0", "temperature_C = 300.0");
  EXPECT_EQ(problem("celsius.toml", t),
            at("celsius.toml", line_with(t, "temperature_C = 300")) +
                "oil.temperature_C = 300 (= 573.15 K) is out of range (accepted: 250 … 500 K)");
  const std::string d = edit(kBase, "angle_deg = 35.0", "angle_deg = 400.0");
  EXPECT_EQ(problem("degrees.toml", d),
            at("degrees.toml", line_with(d, "angle_deg")) +
                "bore.hot_spot[0].angle_deg = 400 (= 6.981317008 rad) is out of range "
                "(accepted: 0 … 6.283185307 rad)");
}

TEST_F(EngineConfigFiles, WrongTypeNamesTheTypeAndTheRange) {
  const std::string t = edit(kBase, "axial_width_m = 1.2e-3", "axial_width_m = \"1.2 mm\"");
  EXPECT_EQ(problem("type.toml", t),
            at("type.toml", line_with(t, "axial_width_m")) +
                "ring.axial_width_m = \"1.2 mm\" has the wrong type: a string (expected: a "
                "number; accepted: 0.0002 … 0.01 m)");
  const std::string i = edit(kBase, "nodes_around = 91", "nodes_around = 91.0");
  EXPECT_EQ(problem("int.toml", i),
            at("int.toml", line_with(i, "nodes_around")) +
                "numerics.nodes_around = 91 has the wrong type: a floating-point number "
                "(expected: a whole number (TOML integer, no decimal point); accepted: 12 … "
                "361 (a whole number))");
}

TEST_F(EngineConfigFiles, UnknownKeySuggestsTheNearestKnownOne) {
  const std::string t = edit(kBase, "nodes_around = 91", "nodes_around = 91\ntolerence = 1e-6");
  const std::string p = problem("typo.toml", t);
  EXPECT_EQ(p.rfind(at("typo.toml", line_with(t, "tolerence")) +
                        "unknown key numerics.tolerence = 1e-06 (did you mean "
                        "numerics.tolerance? accepted keys in numerics: crank_step_deg,",
                    0),
            0U)
      << p;
  // A misspelt key with a converted unit, and a key that is far from every known one.
  const std::string u = edit(kBase, "temperature_C = 80.0", "temprature_C = 80.0");
  EXPECT_NE(problem("typo2.toml", u).find("did you mean oil.temperature_C?"), std::string::npos);
  const std::string f = edit(kBase, "nodes_around = 91", "nodes_around = 91\nwibble = 3");
  const std::string q = problem("far.toml", f);
  EXPECT_NE(q.find("unknown key numerics.wibble = 3 (accepted keys in numerics:"),
            std::string::npos)
      << q;
}

TEST_F(EngineConfigFiles, RemovedInitialBoreFilmIsAnUnknownKey) {
  const std::string t = edit(kBase, "intake_pressure_Pa = 115114.5",
                             "intake_pressure_Pa = 115114.5\n"
                             "initial_bore_film_m = 1e-6");
  EXPECT_NE(problem("old.toml", t).find("unknown key operating.initial_bore_film_m"),
            std::string::npos);
}

TEST_F(EngineConfigFiles, MissingRequiredTableAndKey) {
  const std::string t =
      edit(kBase, "[operating]\nspeed_rpm = 1500.0\nintake_pressure_Pa = 115114.5\n", "");
  EXPECT_EQ(problem("notable.toml", t),
            (dir_ / "notable.toml").string() +
                ": [operating] is missing (accepted: a [operating] table with at least "
                "speed_rpm, intake_pressure_Pa)");
  const std::string k = edit(kBase, "bore_m = 0.091\n", "");
  EXPECT_EQ(problem("nokey.toml", k),
            at("nokey.toml", line_with(k, "[geometry]")) +
                "geometry.bore_m is missing (expected: a number; accepted: 0.02 … 0.5 m)");
  const std::string b = edit(
      kBase, "[bore]\ntemperature_axial = { z_m = [0.0, 0.1], T_C = [70.0, 60.0] }\n", "[bore]\n");
  EXPECT_EQ(problem("notemp.toml", b),
            at("notemp.toml", line_with(b, "[bore]")) +
                "bore.temperature_axial = no points (not set in the file) is out of range "
                "(accepted: required: at least 1 point (z in m, T in K), or a temperature map "
                "instead)");
}

TEST_F(EngineConfigFiles, CsvBadLineHeaderAndValueNameTheCsvLine) {
  const std::string toml = edit(kBase, "intake_pressure_Pa = 115114.5",
                                "intake_pressure_Pa = 115114.5\npressure_model = \"table\"\n"
                                "cylinder_pressure = { file = \"p.csv\" }");
  // Line 4: not two numbers; line 5: a pressure below the accepted range.
  write("p.csv", "# trace\ncrank_deg,p_Pa\n0,1e5\n90, abc\n360,-5\n720,1e5\n");
  const std::string csv = (dir_ / "p.csv").string();
  const auto p = problems("csv.toml", toml);
  ASSERT_EQ(p.size(), 2U) << joined(p);
  EXPECT_EQ(p[0], csv +
                      ":4: operating.cylinder_pressure.file: line '90, abc' is out of range "
                      "(accepted: 2 comma-separated numbers crank_deg,p_Pa)");
  EXPECT_EQ(p[1], csv +
                      ":5: operating.cylinder_pressure.p_Pa[1] = -5 is out of range (accepted: "
                      "> 0 … 1e8 Pa (absolute))");

  write("p.csv", "angle,p\n0,1e5\n720,1e5\n");
  EXPECT_EQ(problem("csv.toml", toml),
            csv +
                ":1: operating.cylinder_pressure.file: header 'angle,p' is out of range "
                "(accepted: crank_deg,p_Pa as the first line that is not a comment)");

  fs::remove(dir_ / "p.csv");
  const std::string gone = problem("csv.toml", toml);
  EXPECT_NE(gone.find(at("csv.toml", line_with(toml, "p.csv")) +
                      "operating.cylinder_pressure.file = \"p.csv\": cannot read " + csv),
            std::string::npos)
      << gone;
}

TEST_F(EngineConfigFiles, CrossFieldRulesNameBothSides) {
  const std::string rod = edit(kBase, "conrod_m = 0.1692", "conrod_m = 0.04");
  EXPECT_EQ(problem("rod.toml", rod),
            at("rod.toml", line_with(rod, "conrod_m")) +
                "geometry.conrod_m = 0.04 is out of range (accepted: > stroke/2 + |pin offset| "
                "= 0.045 m … 2 m)");
  const std::string both =
      edit(kBase, "tangential_tension_N = 10.0", "tangential_tension_N = 10.0\nfree_gap_m = 3e-4");
  EXPECT_EQ(problem("both.toml", both),
            at("both.toml", line_with(both, "tangential_tension_N")) +
                "ring.tangential_tension_N = 10 is out of range (accepted: exactly one of "
                "free_gap_m and tangential_tension_N > 0 (or elastic_pressure_Pa > 0) (here "
                "free_gap_m = 0.0003 m))");
  const std::string map =
      edit(kBase, "[bore]\n", "[bore]\ntemperature_map = { file = \"T.csv\" }\n");
  write("T.csv", "angle_deg,z_m,T_C\n0,0,70\n");
  const auto p = problems("map.toml", map);
  ASSERT_EQ(p.size(), 2U) << joined(p);
  const std::string head = at("map.toml", line_with(map, "temperature_map")) +
                           "bore.temperature_map (file " + (dir_ / "T.csv").string() + ") = ";
  EXPECT_EQ(p[0], head +
                      "a map with an axial profile is out of range (accepted: either the "
                      "axial profile (plus hot spots) or a temperature map, not both)");
  EXPECT_EQ(p[1], head +
                      "a map with 1 hot spots is out of range (accepted: hot spots only with "
                      "the axial profile (a measured map contains them))");
}

TEST_F(EngineConfigFiles, MapCsvMustFillItsGrid) {
  const std::string toml = edit(kBase, "intake_pressure_Pa = 115114.5",
                                "intake_pressure_Pa = 115114.5\nsupply = \"map\"\n"
                                "supply_map = { file = \"film.csv\" }");
  const std::string csv = (dir_ / "film.csv").string();
  write("film.csv", "angle_deg,z_m,film_m\n0,0,1e-6\n90,0,1e-6\n0,0.1,2e-6\n0,0,3e-6\n");
  const auto p = problems("grid.toml", toml);
  ASSERT_EQ(p.size(), 1U) << joined(p);
  EXPECT_EQ(p[0], csv +
                      ":5: operating.supply_map.file: point angle_deg = 0, z_m = 0 is given "
                      "twice (first on line 2) (accepted: each grid point once)");
  write("film.csv", "angle_deg,z_m,film_m\n0,0,1e-6\n90,0,1e-6\n0,0.1,2e-6\n");
  EXPECT_EQ(problem("grid.toml", toml),
            csv +
                ": operating.supply_map.file: 2 angles × 2 axial positions need 4 points, 3 "
                "given; missing e.g. angle_deg = 90, z_m = 0.1 (accepted: every combination "
                "of the angles and axial positions once, any order)");
  write("film.csv", "angle_deg,z_m,film_m\n0,0,1e-6\n90,0,1e-6\n0,0.1,2e-6\n90,0.1,5e-4\n");
  EXPECT_EQ(problem("grid.toml", toml),
            csv +
                ":5: operating.supply_map.film_m = 5e-4 is out of range (accepted: 0 … "
                "0.0001 m)");
}

TEST_F(EngineConfigFiles, EveryProblemIsReportedNotJustTheFirst) {
  std::string t = edit(kBase, "axial_width_m = 1.2e-3", "axial_width_m = 0.05");  // range
  t = edit(t, "conrod_m = 0.1692", "conrod_m = 0.04");                            // cross-field
  t = edit(t, "nodes_around = 91", "nodes_around = \"many\"\ntolerence = 1e-6");  // type, typo
  t = edit(t, "speed_rpm = 1500.0", "speed_rpm = 1e6");                           // range
  const auto p = problems("many.toml", t);
  ASSERT_EQ(p.size(), 5U) << joined(p);
  const std::array<const char*, 5> keys{
      "numerics.nodes_around = \"many\" has the wrong type", "unknown key numerics.tolerence",
      "geometry.conrod_m = 0.04 is out of range", "ring.axial_width_m = 0.05 is out of range",
      "operating.speed_rpm = 1e+06 is out of range"};
  for (const char* k : keys) {
    bool found = false;
    for (const auto& s : p) found = found || s.find(k) != std::string::npos;
    EXPECT_TRUE(found) << k << "\nin:\n" << joined(p);
  }
}

TEST_F(EngineConfigFiles, ConsequencesOfAReportedProblemAreNotRepeated) {
  // A stroke of the wrong type must not also produce a conrod bound computed from NaN.
  const std::string t = edit(kBase, "stroke_m = 0.090", "stroke_m = \"90 mm\"");
  const auto p = problems("nan.toml", t);
  ASSERT_EQ(p.size(), 1U) << joined(p);
  EXPECT_NE(p[0].find("geometry.stroke_m = \"90 mm\" has the wrong type"), std::string::npos);
  // A key written in both spellings is one problem.
  const std::string twice =
      edit(kBase, "temperature_C = 80.0", "temperature_C = 80.0\ntemperature_K = 353.15");
  EXPECT_NE(problem("twice.toml", twice)
                .find("oil.temperature_K = 353.15 repeats oil.temperature_C = 80 (line " +
                      std::to_string(line_with(twice, "temperature_C")) +
                      ") (accepted: one of oil.temperature_C and oil.temperature_K)"),
            std::string::npos);
}

TEST_F(EngineConfigFiles, SyntaxErrorNamesLineAndColumn) {
  const std::string t = edit(kBase, "stroke_m = 0.090", "stroke_m = = 0.090");
  const std::string p = problem("syntax.toml", t);
  const std::string where =
      (dir_ / "syntax.toml").string() + ":" + std::to_string(line_with(t, "stroke_m")) + ":12: ";
  EXPECT_EQ(p.rfind(where, 0), 0U) << p;
  EXPECT_NE(p.find("TOML syntax error"), std::string::npos) << p;
}

// ---------------------------------------------------------------------------------------
// [sapphire]: every key, its conversion, its range, and the cross-field placement rule.

// Every [sapphire] key once, at the optical engine's values; appended to kBase.
const std::string kSapphire = R"(
[sapphire]
enabled = true
wall_thickness_m = 0.012
length_m = 0.12
top_end_z_m = 0.0
outer_htc_W_per_m2K = 20.0
outer_ambient_C = 25.0
top_end_htc_W_per_m2K = 300.0
top_end_temperature_C = 60.0
bottom_end_htc_W_per_m2K = 300.0
bottom_end_temperature_C = 80.0
gas_correlation = "woschni"
intake_temperature_C = 27.0
friction_to_bore_fraction = 0.45
mesh_n_theta = 72
mesh_n_z = 60
mesh_n_r = 4
thermal_time_step_s = 0.5
surface_temperature_limit_C = 150.0
through_wall_delta_limit_K = 70.0
heating_rate_limit_K_per_s = 5.0
tensile_strength = { T_C = [20.0, 500.0], strength_Pa = [400e6, 275e6] }
safety_factor = 2.0
ir_zones_around = 8
ir_zones_axial = 10
ir_noise_K = 1.0
)";

TEST_F(EngineConfigFiles, SapphireTableReadsEveryKeyInSi) {
  const EngineConfig none = load_engine_config(write("none.toml", kBase));
  EXPECT_FALSE(none.sapphire.enabled);  // no table: no sapphire cylinder

  const EngineConfig c = load_engine_config(write("sapphire.toml", kBase + kSapphire));
  const auto& s = c.sapphire;
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.wall_thickness_m, 0.012);
  EXPECT_EQ(s.length_m, 0.12);
  EXPECT_EQ(s.top_end_z_m, 0.0);
  EXPECT_EQ(s.outer_htc_W_per_m2K, 20.0);
  EXPECT_CLOSE(s.outer_ambient_K, 298.15, kTight);  // 25 °C
  EXPECT_EQ(s.top_end_htc_W_per_m2K, 300.0);
  EXPECT_CLOSE(s.top_end_temperature_K, 333.15, kTight);  // 60 °C
  EXPECT_EQ(s.bottom_end_htc_W_per_m2K, 300.0);
  EXPECT_CLOSE(s.bottom_end_temperature_K, 353.15, kTight);  // 80 °C
  EXPECT_EQ(s.gas_correlation, ringguard::models::GasCorrelation::kWoschni);
  EXPECT_CLOSE(s.intake_temperature_K, 300.15, kTight);  // 27 °C
  EXPECT_EQ(s.friction_to_bore_fraction, 0.45);
  EXPECT_EQ(s.mesh_n_theta, 72);
  EXPECT_EQ(s.mesh_n_z, 60);
  EXPECT_EQ(s.mesh_n_r, 4);
  EXPECT_EQ(s.thermal_time_step_s, 0.5);
  EXPECT_CLOSE(s.surface_temperature_limit_K, 423.15, kTight);  // 150 °C
  EXPECT_EQ(s.through_wall_delta_limit_K, 70.0);                // a difference: K as written
  EXPECT_EQ(s.heating_rate_limit_K_per_s, 5.0);
  ASSERT_EQ(s.tensile_strength_Pa.x.size(), 2U);
  EXPECT_CLOSE(s.tensile_strength_Pa.x[0], 293.15, kTight);  // 20 °C
  EXPECT_CLOSE(s.tensile_strength_Pa.x[1], 773.15, kTight);  // 500 °C
  EXPECT_EQ(s.tensile_strength_Pa.y[0], 400e6);
  EXPECT_EQ(s.tensile_strength_Pa.y[1], 275e6);
  EXPECT_CLOSE(s.tensile_strength_Pa.at(533.15), 337.5e6, rel(1e-14));  // 260 °C, midway
  EXPECT_EQ(s.safety_factor, 2.0);
  EXPECT_EQ(s.ir_zones_around, 8);
  EXPECT_EQ(s.ir_zones_axial, 10);
  EXPECT_EQ(s.ir_noise_K, 1.0);
  EXPECT_CLOSE(s.outer_radius_m(c.geometry.bore_m), 0.0455 + 0.012, kTight);

  // A table without `enabled` is a sapphire cylinder; the SI spellings read as written.
  std::string t = edit(kBase + kSapphire, "enabled = true\n", "");
  t = edit(t, "outer_ambient_C = 25.0", "outer_ambient_K = 298.15");
  t = edit(t, "T_C = [20.0, 500.0]", "T_K = [293.15, 773.15]");
  t = edit(t, "gas_correlation = \"woschni\"", "gas_correlation = \"hohenberg\"");
  const EngineConfig d = load_engine_config(write("si.toml", t));
  EXPECT_TRUE(d.sapphire.enabled);
  EXPECT_EQ(d.sapphire.outer_ambient_K, 298.15);
  EXPECT_EQ(d.sapphire.tensile_strength_Pa.x[1], 773.15);
  EXPECT_EQ(d.sapphire.gas_correlation, ringguard::models::GasCorrelation::kHohenberg);
}

TEST_F(EngineConfigFiles, SapphireBadValueOfEveryKeyNamesFileLineKeyValueAndRange) {
  struct Case {
    const char* from;      // the key's line in kSapphire
    const char* to;        // the bad line
    const char* value;     // the value as the message shows it
    const char* accepted;  // validate()'s range
  };
  const std::vector<Case> cases{
      {"wall_thickness_m = 0.012", "wall_thickness_m = 0.2", "0.2", "0.001 … 0.1 m"},
      {"length_m = 0.12", "length_m = 2.0", "2", "0.01 … 1 m"},
      {"top_end_z_m = 0.0", "top_end_z_m = -1.5", "-1.5", "-1 … 1 m"},
      {"outer_htc_W_per_m2K = 20.0", "outer_htc_W_per_m2K = -1.0", "-1", "0 … 10000 W/(m²·K)"},
      {"outer_ambient_C = 25.0", "outer_ambient_C = 300.0", "300 (= 573.15 K)", "200 … 500 K"},
      {"top_end_htc_W_per_m2K = 300.0", "top_end_htc_W_per_m2K = 2e5", "2e+05",
       "0 … 100000 W/(m²·K)"},
      {"top_end_temperature_C = 60.0", "top_end_temperature_C = 800.0", "800 (= 1073.15 K)",
       "200 … 1000 K"},
      {"bottom_end_htc_W_per_m2K = 300.0", "bottom_end_htc_W_per_m2K = -5.0", "-5",
       "0 … 100000 W/(m²·K)"},
      {"bottom_end_temperature_C = 80.0", "bottom_end_temperature_C = -100.0", "-100 (= 173.15 K)",
       "200 … 1000 K"},
      {"intake_temperature_C = 27.0", "intake_temperature_C = 250.0", "250 (= 523.15 K)",
       "200 … 500 K"},
      {"friction_to_bore_fraction = 0.45", "friction_to_bore_fraction = 1.5", "1.5", "0 … 1"},
      {"mesh_n_theta = 72", "mesh_n_theta = 4", "4", "8 … 720 (a whole number)"},
      {"mesh_n_z = 60", "mesh_n_z = 1", "1", "2 … 2000 (a whole number)"},
      {"mesh_n_r = 4", "mesh_n_r = 0", "0", "1 … 64 (a whole number)"},
      {"thermal_time_step_s = 0.5", "thermal_time_step_s = 0.0", "0", "0.0001 … 600 s"},
      {"surface_temperature_limit_C = 150.0", "surface_temperature_limit_C = 2000.0",
       "2000 (= 2273.15 K)", "250 … 2000 K"},
      {"through_wall_delta_limit_K = 70.0", "through_wall_delta_limit_K = 0.0", "0", "> 0 … 500 K"},
      {"heating_rate_limit_K_per_s = 5.0", "heating_rate_limit_K_per_s = -1.0", "-1",
       "> 0 … 1000 K/s"},
      {"safety_factor = 2.0", "safety_factor = 0.5", "0.5", "1 … 10"},
      {"ir_zones_around = 8", "ir_zones_around = 0", "0", "1 … 360 (a whole number)"},
      {"ir_zones_axial = 10", "ir_zones_axial = 1000", "1000", "1 … 500 (a whole number)"},
      {"ir_noise_K = 1.0", "ir_noise_K = -0.1", "-0.1", "0 … 50 K"},
  };
  for (const auto& cs : cases) {
    const std::string t = edit(kBase + kSapphire, cs.from, cs.to);
    const std::string key = std::string(cs.to).substr(0, std::string(cs.to).find(' '));
    EXPECT_EQ(problem("bad.toml", t), at("bad.toml", line_with(t, cs.to)) + "sapphire." + key +
                                          " = " + cs.value +
                                          " is out of range (accepted: " + cs.accepted + ")")
        << cs.to;
  }
}

TEST_F(EngineConfigFiles, SapphireStrengthTableChoiceAndFlagMessages) {
  const std::string base = kBase + kSapphire;
  const std::string y = edit(base, "strength_Pa = [400e6, 275e6]", "strength_Pa = [400e6, -1.0]");
  EXPECT_EQ(problem("y.toml", y), at("y.toml", line_with(y, "tensile_strength")) +
                                      "sapphire.tensile_strength.strength_Pa[1] = -1 is out of "
                                      "range (accepted: > 0 … 1e10 Pa)");
  const std::string x = edit(base, "T_C = [20.0, 500.0]", "T_C = [20.0, 10.0]");
  EXPECT_EQ(problem("x.toml", x), at("x.toml", line_with(x, "tensile_strength")) +
                                      "sapphire.tensile_strength.T_C[1] = 10 (= 283.15 K) is out "
                                      "of range (accepted: strictly increasing: > 293.15 K (the "
                                      "point before))");
  const std::string cold = edit(base, "T_C = [20.0, 500.0]", "T_C = [-200.0, 500.0]");
  EXPECT_EQ(problem("cold.toml", cold), at("cold.toml", line_with(cold, "tensile_strength")) +
                                            "sapphire.tensile_strength.T_C[0] = -200 (= 73.15 "
                                            "K) is out of range (accepted: 200 … 2300 K)");
  const std::string none =
      edit(base, "T_C = [20.0, 500.0], strength_Pa = [400e6, 275e6]", "T_C = [], strength_Pa = []");
  EXPECT_EQ(problem("none.toml", none), at("none.toml", line_with(none, "tensile_strength")) +
                                            "sapphire.tensile_strength = 0 points is out of range "
                                            "(accepted: 1 … 64 points (T in K, strength in Pa))");
  const std::string corr =
      edit(base, "gas_correlation = \"woschni\"", "gas_correlation = \"annand\"");
  EXPECT_EQ(problem("corr.toml", corr), at("corr.toml", line_with(corr, "gas_correlation")) +
                                            "sapphire.gas_correlation = \"annand\" is out of range "
                                            "(accepted: \"hohenberg\", \"woschni\")");
  const std::string flag = edit(base, "enabled = true", "enabled = \"yes\"");
  EXPECT_EQ(problem("flag.toml", flag),
            at("flag.toml", line_with(flag, "enabled")) +
                "sapphire.enabled = \"yes\" has the wrong type: a "
                "string (expected: a boolean; accepted: true or false)");
  const std::string typo = edit(base, "ir_noise_K = 1.0", "ir_nosie_K = 1.0");
  EXPECT_NE(problem("typo.toml", typo)
                .find("unknown key sapphire.ir_nosie_K = 1 (did you mean "
                      "sapphire.ir_noise_K?"),
            std::string::npos);
}

TEST_F(EngineConfigFiles, SapphireMustHoldTheRingBandWhenEnabled) {
  const std::string base = kBase + kSapphire;
  // Band: top edge at TDC 5 mm, lowest face edge 5 + 90 (stroke) + 1.2 (ring) = 96.2 mm.
  const std::string shortc = edit(base, "length_m = 0.12", "length_m = 0.09");
  EXPECT_EQ(problem("short.toml", shortc),
            at("short.toml", line_with(shortc, "length_m = 0.09")) +
                "sapphire.length_m = 0.09 is out of range (accepted: ≥ 0.0962 m (top_end_z_m + "
                "length_m must reach the ring's lowest face edge, z = 0.0962 m: TDC z + actual "
                "stroke + ring width))");
  const std::string low = edit(base, "top_end_z_m = 0.0", "top_end_z_m = 0.01");
  EXPECT_EQ(problem("low.toml", low),
            at("low.toml", line_with(low, "top_end_z_m")) +
                "sapphire.top_end_z_m = 0.01 is out of range (accepted: ≤ "
                "geometry.top_ring_tdc_z_m = 0.005 m (the cylinder's top end above the ring's "
                "top edge at TDC))");
  // Disabled: the placement is not checked (an iron bore), the ranges still are.
  const std::string off = edit(shortc, "enabled = true", "enabled = false");
  EXPECT_FALSE(load_engine_config(write("off.toml", off)).sapphire.enabled);
  const std::string off_bad = edit(off, "wall_thickness_m = 0.012", "wall_thickness_m = 0.2");
  EXPECT_EQ(problem("off_bad.toml", off_bad),
            at("off_bad.toml", line_with(off_bad, "wall_thickness_m")) +
                "sapphire.wall_thickness_m = 0.2 is out of range (accepted: 0.001 … 0.1 m)");
}

TEST(Validate, SapphireRulesInCode) {
  EngineConfig c;
  c.ring.tangential_tension_N = 10.0;
  c.bore.temperature_axial_K = {{0.0}, {350.0}};
  ASSERT_TRUE(ringguard::models::validate(c).empty());  // disabled by default
  c.sapphire.enabled = true;
  ASSERT_TRUE(ringguard::models::validate(c).empty());  // the defaults fit the default engine
  c.sapphire.length_m = 0.05;
  c.sapphire.mesh_n_r = 100;
  c.sapphire.tensile_strength_Pa = {{300.0, 400.0}, {1e8}};
  c.sapphire.gas_correlation = static_cast<ringguard::models::GasCorrelation>(7);
  std::vector<std::string> keys;
  for (const auto& is : ringguard::models::validate(c)) keys.push_back(is.key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"sapphire.gas_correlation", "sapphire.mesh_n_r",
                                      "sapphire.tensile_strength_Pa.y", "sapphire.length_m"}));
}

// ---------------------------------------------------------------------------------------
// config_hash: the values, not the text.

TEST_F(EngineConfigFiles, HashIgnoresCommentsOrderNumberAndUnitSpelling) {
  const std::string base = config_hash(load_engine_config(write("a.toml", kBase)));
  // The same values: tables and keys reordered, comments, 0.091 → 9.1e-2, 1500.0 → 1500,
  // °C → K and degrees → radians, an inline table given as a CSV file.
  const std::string same = R"(# the same engine, written differently
schema_version = 1
name = "unit_test"   # label

[numerics]
nodes_around = 91

[operating]
intake_pressure_Pa = 1.151145e5
speed_rpm = 1500

[oil]
temperature_K = )" + shortest(80.0 + 273.15) +
                           R"(

[[bore.hot_spot]]
width_angle_rad = )" + shortest(8.0 * (kPi / 180.0)) +
                           R"(
amplitude_K = 100
axial_m = 9.28e-3
angle_deg = 35

[bore]
temperature_axial = { file = "t.csv" }

[ring]
tangential_tension_N = 1e1
radial_thickness_m = 0.0035
axial_width_m = 0.0012

[geometry]
top_ring_tdc_z_m = 5e-3
compression_ratio = 9
conrod_m = 169.2e-3
stroke_m = 0.09
bore_m = 9.1e-2
)";
  write("t.csv", "# bore profile\nz_m,T_C\n0,70\n0.1,60.0\n");
  EXPECT_EQ(config_hash(load_engine_config(write("b.toml", same))), base);

  const std::string changed = edit(kBase, "axial_width_m = 1.2e-3", "axial_width_m = 1.3e-3");
  EXPECT_NE(config_hash(load_engine_config(write("c.toml", changed))), base);
  const std::string spot = edit(kBase, "amplitude_K = 100.0", "amplitude_K = 90.0");
  EXPECT_NE(config_hash(load_engine_config(write("d.toml", spot))), base);
  const std::string step =
      edit(kBase, "nodes_around = 91", "nodes_around = 91\ncrank_step_deg = 0.25");
  EXPECT_NE(config_hash(load_engine_config(write("e.toml", step))), base);
  // The sapphire table enters the hash: present vs absent, one value, enabled or not.
  const std::string sap = config_hash(load_engine_config(write("f.toml", kBase + kSapphire)));
  EXPECT_NE(sap, base);
  const std::string wall =
      edit(kBase + kSapphire, "wall_thickness_m = 0.012", "wall_thickness_m = 0.013");
  EXPECT_NE(config_hash(load_engine_config(write("g.toml", wall))), sap);
  const std::string off = edit(kBase + kSapphire, "enabled = true", "enabled = false");
  EXPECT_NE(config_hash(load_engine_config(write("h.toml", off))), sap);
}

// ---------------------------------------------------------------------------------------
// The real-time sections: [loop], [guard], [inputs].

TEST(ShippedConfigs, OpticalEngineRunSettings) {
  const EngineConfig c = load_engine_config(source_path("tools/configs/optical_engine.toml"));
  EXPECT_EQ(c.loop.step_period_s, 100e-6);
  EXPECT_EQ(c.loop.overrun_policy, ringguard::models::OverrunPolicy::kEscalate);
  // The sapphire quantities' SHUTDOWN sits at the [sapphire] limits.
  EXPECT_CLOSE(c.guard.surface_temperature.shutdown.threshold,
               c.sapphire.surface_temperature_limit_K, kTight);
  EXPECT_EQ(c.guard.through_wall_delta.shutdown.threshold, c.sapphire.through_wall_delta_limit_K);
  EXPECT_EQ(c.guard.heating_rate.shutdown.threshold, c.sapphire.heating_rate_limit_K_per_s);
  // h/σ alarms on a sustained thin film: the on-delays exceed a ±20° dead-centre passage at
  // 500 rpm (40°/(500·6 °/s) = 13.3 ms).
  EXPECT_EQ(c.guard.film_ratio.warn.threshold, 1.0);
  EXPECT_GT(c.guard.film_ratio.warn.on_delay_s, 40.0 / (500.0 * 6.0));
  EXPECT_CLOSE(c.inputs.oil_temperature.min, -20.0 + 273.15, kTight);
  EXPECT_EQ(c.inputs.cylinder_pressure.mode, ringguard::models::InputMode::kOptional);
}

TEST(ShippedConfigs, DieselRunSettings) {
  const EngineConfig c = load_engine_config(source_path("tools/configs/diesel_5p9_hotspot.toml"));
  EXPECT_EQ(c.inputs.speed.max, 4500.0);
  EXPECT_EQ(c.inputs.ir_zones.mode, ringguard::models::InputMode::kOff);
  EXPECT_EQ(c.guard.film_ratio.shutdown.on_delay_s, 0.045);
}

TEST_F(EngineConfigFiles, RunSettingsReadEveryKeyInSi) {
  const std::string t = kBase + kSapphire + R"(
[loop]
step_period_s = 200e-6
overrun_policy = "skip"
overrun_escalate_count = 2
overrun_window_steps = 50
overrun_level = "shutdown"
histogram_bin_s = 2e-6
histogram_bins = 500
telemetry_period_s = 0.02
status_period_s = 0.5
health_period_s = 2.0
rt_priority = 60
cpu = 1
lock_memory = false
cpu_dma_latency_us = -1

[guard]
invalid_input_level = "shutdown"

[guard.surface_temperature]
warn = { threshold_C = 120.0, on_delay_s = 2.0, deadband_K = 4.0 }
alarm = { enabled = false }
shutdown = { threshold_K = 420.0 }
invalid_level = "shutdown"

[inputs.crank_angle]
stale_after_s = 0.005
reacquire_samples = 5

[inputs.oil_temperature]
mode = "optional"
min_C = 0.0
max_K = 430.0
max_rate_K_per_s = 2.0
stale_after_s = 3.0
)";
  const EngineConfig c = load_engine_config(write("run.toml", t));
  EXPECT_EQ(c.loop.step_period_s, 200e-6);
  EXPECT_EQ(c.loop.overrun_policy, ringguard::models::OverrunPolicy::kSkip);
  EXPECT_EQ(c.loop.overrun_escalate_count, 2);
  EXPECT_EQ(c.loop.overrun_window_steps, 50);
  EXPECT_EQ(c.loop.overrun_level, ringguard::models::GuardLevel::kShutdown);
  EXPECT_EQ(c.loop.histogram_bins, 500);
  EXPECT_EQ(c.loop.telemetry_period_s, 0.02);
  EXPECT_EQ(c.loop.status_period_s, 0.5);
  EXPECT_EQ(c.loop.health_period_s, 2.0);
  EXPECT_EQ(c.loop.rt_priority, 60);
  EXPECT_EQ(c.loop.cpu, 1);
  EXPECT_FALSE(c.loop.lock_memory);
  EXPECT_EQ(c.loop.cpu_dma_latency_us, -1);
  EXPECT_EQ(c.guard.invalid_input_level, ringguard::models::GuardLevel::kShutdown);
  const auto& st = c.guard.surface_temperature;
  EXPECT_CLOSE(st.warn.threshold, 393.15, kTight);  // 120 °C
  EXPECT_EQ(st.warn.on_delay_s, 2.0);
  EXPECT_EQ(st.warn.deadband, 4.0);
  EXPECT_FALSE(st.alarm.enabled);
  EXPECT_EQ(st.shutdown.threshold, 420.0);  // SI spelling, not converted
  EXPECT_EQ(st.invalid_level, ringguard::models::GuardLevel::kShutdown);
  EXPECT_EQ(c.inputs.crank_angle.stale_after_s, 0.005);
  EXPECT_EQ(c.inputs.crank_angle.reacquire_samples, 5);
  const auto& oil = c.inputs.oil_temperature;
  EXPECT_EQ(oil.mode, ringguard::models::InputMode::kOptional);
  EXPECT_CLOSE(oil.min, 273.15, kTight);
  EXPECT_EQ(oil.max, 430.0);
  EXPECT_EQ(oil.max_rate_per_s, 2.0);
  EXPECT_EQ(oil.stale_after_s, 3.0);
}

TEST_F(EngineConfigFiles, NestedThresholdViolationNamesFileLineKey) {
  const std::string t = kBase + "\n[guard.film_ratio]\nalarm = { threshold = 1.1 }\n";
  EXPECT_EQ(problem("nested.toml", t),
            at("nested.toml", line_with(t, "alarm = {")) +
                "guard.film_ratio.alarm.threshold = 1.1 is out of range (accepted: < "
                "guard.film_ratio.warn.threshold = 1 (stricter levels nested in looser ones; "
                "film_ratio alarms low))");
  const std::string d = kBase +
                        "\n[guard.asperity_share]\n"
                        "alarm = { threshold = 0.5, deadband = 0.3 }\n";
  EXPECT_EQ(problem("deadband.toml", d),
            at("deadband.toml", line_with(d, "alarm = {")) +
                "guard.asperity_share.alarm.deadband = 0.3 is out of range (accepted: a clearing "
                "point threshold − deadband = 0.2 ≥ guard.asperity_share.warn's 0.25 (a stricter "
                "level clears no later than a looser one; asperity_share alarms high))");
}

TEST_F(EngineConfigFiles, GuardLimitAboveTheSapphireLimitShowsBothUnits) {
  const std::string t =
      kBase + kSapphire + "\n[guard.surface_temperature]\nshutdown = { threshold_C = 160.0 }\n";
  EXPECT_EQ(problem("limit.toml", t),
            at("limit.toml", line_with(t, "shutdown = {")) +
                "guard.surface_temperature.shutdown.threshold_C = 160 (= 433.15 K) is out of "
                "range (accepted: ≤ sapphire.surface_temperature_limit_K = 423.15 K (the guard "
                "acts at or before the design limit))");
}

TEST_F(EngineConfigFiles, RunSettingRangesAndUnknownKeys) {
  const auto msg = [&](const std::string& name, const std::string& section,
                       const std::string& line) {
    const std::string t = kBase + "\n" + section + "\n" + line + "\n";
    return std::make_pair(problem(name, t), at(name, line_with(t, line)));
  };
  auto [p1, at1] = msg("a.toml", "[loop]", "step_period_s = 2e-3");
  EXPECT_EQ(p1, at1 + "loop.step_period_s = 0.002 is out of range (accepted: 5e-5 … 0.001 s)");
  auto [p2, at2] = msg("b.toml", "[loop]", "overrun_escalate_count = 20000");
  EXPECT_EQ(p2, at2 +
                    "loop.overrun_escalate_count = 20000 is out of range (accepted: 1 … "
                    "loop.overrun_window_steps = 10000 (a whole number))");
  auto [p3, at3] = msg("c.toml", "[guard]", "invalid_input_level = \"warn\"");
  EXPECT_EQ(p3, at3 +
                    "guard.invalid_input_level = \"warn\" is out of range (accepted: \"alarm\" or "
                    "\"shutdown\" (an invalid input never fails toward OK))");
  auto [p4, at4] = msg("d.toml", "[inputs.speed]", "stale_after_s = 1e-5");
  EXPECT_EQ(p4, at4 +
                    "inputs.speed.stale_after_s = 1e-05 is out of range (accepted: 0.0001 … 60 s "
                    "(at least one loop step))");
  auto [p5, at5] = msg("e.toml", "[guard.film_ratio.warn]", "thresold = 1.0");
  EXPECT_EQ(p5.rfind(at5 + "unknown key guard.film_ratio.warn.thresold = 1 (did you mean "
                           "guard.film_ratio.warn.threshold?",
                     0),
            0U)
      << p5;
  auto [p6, at6] = msg("f.toml", "[inputs.oil_temperature]", "mode = \"sometimes\"");
  EXPECT_EQ(p6, at6 +
                    "inputs.oil_temperature.mode = \"sometimes\" is out of range (accepted: "
                    "\"required\", \"optional\", \"off\")");
}

// The run settings are not part of the artefact's identity.
TEST_F(EngineConfigFiles, HashIgnoresRunSettings) {
  const std::string base = config_hash(load_engine_config(write("a.toml", kBase)));
  const std::string run = kBase +
                          "\n[loop]\nstep_period_s = 500e-6\n"
                          "[guard.film_ratio]\nwarn = { threshold = 1.5 }\n"
                          "[inputs.speed]\nmax_rpm = 5000.0\n";
  EXPECT_EQ(config_hash(load_engine_config(write("b.toml", run))), base);
}

TEST(Validate, RunSettingsInCode) {
  EngineConfig c;
  c.ring.tangential_tension_N = 10.0;
  c.bore.temperature_axial_K = {{0.0}, {350.0}};
  c.loop.overrun_policy = static_cast<ringguard::models::OverrunPolicy>(7);
  c.loop.telemetry_period_s = 50e-6;  // below the 100 µs step
  c.loop.cpu = -2;
  c.guard.film_ratio.warn.on_delay_s = -1.0;
  c.inputs.speed.min = 5000.0;                 // above max 3000
  c.inputs.crank_angle.stale_after_s = 50e-6;  // below the 100 µs step
  c.inputs.supplied_film.max_rate_per_s = kNaN;
  c.sapphire.enabled = true;
  c.sapphire.ir_zones_around = 30;  // 30 × 10 = 300 > 256 zones
  std::vector<std::string> keys;
  for (const auto& is : ringguard::models::validate(c)) keys.push_back(is.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"loop.overrun_policy", "loop.telemetry_period_s",
                                            "loop.cpu", "guard.film_ratio.warn.on_delay_s",
                                            "inputs.crank_angle.stale_after_s", "inputs.speed.max",
                                            "inputs.supplied_film.max_rate_per_s",
                                            "inputs.ir_zones.mode"}));
}

TEST(ConfigHash, CanonicalTextAndFnvVectors) {
  EngineConfig c;
  const std::string text = ringguard::config::canonical_text(c);
  EXPECT_EQ(text.rfind("ringguard-engine-config = canonical 1\n", 0), 0U);
  EXPECT_NE(text.find("\noperating.supply_map_m.value = []\n"), std::string::npos);
  EXPECT_EQ(text.find("initial_bore_film"), std::string::npos);
  EXPECT_NE(text.find("\nsapphire.enabled = false\n"), std::string::npos);
  EXPECT_NE(text.find("\nsapphire.tensile_strength_Pa.y = [400000000, 275000000]\n"),
            std::string::npos);
  // −0 and +0 are the same configuration; a one-ulp change is not.
  EngineConfig d = c;
  d.geometry.pin_offset_m = -0.0;
  EXPECT_EQ(config_hash(d), config_hash(c));
  d.geometry.bore_m = std::nextafter(c.geometry.bore_m, 1.0);
  EXPECT_NE(config_hash(d), config_hash(c));
  // Published FNV-1a 64 test vectors.
  EXPECT_EQ(ringguard::config::fnv1a64_hex(""), "cbf29ce484222325");
  EXPECT_EQ(ringguard::config::fnv1a64_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(ringguard::config::fnv1a64_hex("foobar"), "85944171f73967e8");
  EXPECT_EQ(config_hash(c), ringguard::config::fnv1a64_hex(text));
}

// ---------------------------------------------------------------------------------------
// validate() on configurations built in code.

TEST(Validate, DefaultConfigNeedsARingLoadAndABoreTemperature) {
  const auto issues = ringguard::models::validate(EngineConfig{});
  ASSERT_EQ(issues.size(), 2U);
  EXPECT_EQ(issues[0].key, "ring.tangential_tension_N");
  EXPECT_EQ(issues[1].key, "bore.temperature_axial_K");
}

TEST(Validate, NewInputsAreChecked) {
  EngineConfig c;
  c.ring.tangential_tension_N = 10.0;
  c.bore.temperature_axial_K = {{0.0}, {350.0}};
  ASSERT_TRUE(ringguard::models::validate(c).empty());

  c.operating.supply = ringguard::models::SupplyMode::kMap;  // without a map
  c.operating.piston_lateral_m = {{0.0, 720.0}, {0.0, 2e-3}};
  c.bore.distortion.push_back({});
  c.bore.distortion[0].axial_phase_rad = {{0.0, 0.1}, {0.0, kNaN}};
  c.bore.distortion_map_m = {{0.0}, {0.0}, {1e-6}};
  const auto issues = ringguard::models::validate(c);
  std::vector<std::string> keys;
  for (const auto& is : issues) keys.push_back(is.key);
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "bore.distortion[0].axial_phase_rad.y[1]", "bore.distortion_map_m",
                      "operating.piston_lateral_m.y[1]", "operating.supply_map_m"}));
}

TEST(Validate, MapShapeAndGrid) {
  EngineConfig c;
  c.ring.tangential_tension_N = 10.0;
  c.bore.temperature_map_K = {{0.0, 2.0 * kPi}, {0.0, 0.0}, {350.0, 350.0, 350.0}};
  std::vector<std::string> keys;
  for (const auto& is : ringguard::models::validate(c)) keys.push_back(is.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"bore.temperature_map_K.angle_rad[1]",
                                            "bore.temperature_map_K.z_m[1]",
                                            "bore.temperature_map_K.value"}));
}

// ---------------------------------------------------------------------------------------
// Interpolation.

TEST(Table1D, InteriorEndsClampAndNaN) {
  const Table1D t{{0.0, 1.0, 3.0}, {10.0, 20.0, 0.0}};
  EXPECT_EQ(t.at(0.5), 15.0);
  EXPECT_EQ(t.at(2.0), 10.0);
  EXPECT_CLOSE(t.at(2.9), 1.0, rel(1e-14));
  EXPECT_EQ(t.at(0.0), 10.0);  // exactly y[i] at x[i]
  EXPECT_EQ(t.at(1.0), 20.0);
  EXPECT_EQ(t.at(3.0), 0.0);
  EXPECT_EQ(t.at(-5.0), 10.0);  // held outside
  EXPECT_EQ(t.at(7.0), 0.0);
  EXPECT_EQ(t.at(-std::numeric_limits<double>::infinity()), 10.0);
  EXPECT_EQ(t.at(std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_TRUE(std::isnan(t.at(kNaN)));
  EXPECT_TRUE(std::isnan(Table1D{}.at(0.0)));
  const Table1D one{{2.0}, {7.0}};
  EXPECT_EQ(one.at(-1.0), 7.0);
  EXPECT_EQ(one.at(2.0), 7.0);
  EXPECT_EQ(one.at(9.0), 7.0);
}

TEST(BoreMap, PeriodicInAngleClampedInDepth) {
  // v(φ, z) on 4 angles × 2 depths; v = 100·i + 1000·j at node (i, j).
  const BoreMap m{{0.0, kPi / 2.0, kPi, 1.5 * kPi},
                  {0.0, 0.1},
                  {0.0, 100.0, 200.0, 300.0, 1000.0, 1100.0, 1200.0, 1300.0}};
  EXPECT_EQ(m.at(kPi / 2.0, 0.1), 1100.0);                  // a node
  EXPECT_CLOSE(m.at(kPi / 4.0, 0.0), 50.0, abs(1e-12));     // between angles
  EXPECT_CLOSE(m.at(kPi / 4.0, 0.05), 550.0, abs(1e-12));   // bilinear
  EXPECT_CLOSE(m.at(1.75 * kPi, 0.0), 150.0, abs(1e-12));   // across the seam: (300 + 0)/2
  EXPECT_CLOSE(m.at(-0.25 * kPi, 0.0), 150.0, abs(1e-12));  // negative angle wraps
  EXPECT_CLOSE(m.at(2.25 * kPi, 0.0), 50.0, abs(1e-12));    // beyond 2π wraps
  EXPECT_CLOSE(m.at(kPi / 4.0, -1.0), 50.0, abs(1e-12));    // z held outside
  EXPECT_CLOSE(m.at(kPi / 4.0, 5.0), 1050.0, abs(1e-12));
  EXPECT_TRUE(std::isnan(m.at(kNaN, 0.0)));
  EXPECT_TRUE(std::isnan(m.at(std::numeric_limits<double>::infinity(), 0.0)));
  EXPECT_TRUE(std::isnan(m.at(0.0, kNaN)));
  EXPECT_TRUE(std::isnan(BoreMap{}.at(0.0, 0.0)));
  const BoreMap ring{{1.0}, {0.0, 0.1}, {5.0, 7.0}};  // one angle: constant around
  EXPECT_CLOSE(ring.at(4.0, 0.05), 6.0, abs(1e-12));
}

TEST(BoreConfig, TemperatureAndDistortionFields) {
  ringguard::models::BoreConfig b;
  b.temperature_axial_K = {{0.0, 0.1}, {400.0, 300.0}};
  const double spot = 35.0 * kPi / 180.0;
  b.hot_spots.push_back({spot, 0.01, 100.0, 0.1, 0.004});
  EXPECT_CLOSE(b.temperature_K(spot, 0.01), 390.0 + 100.0, rel(1e-14));
  // One width away in φ and in z: 100·e^(−2).
  EXPECT_CLOSE(b.temperature_K(spot + 0.1, 0.014), 386.0 + 100.0 * std::exp(-2.0), rel(1e-14));
  // A spot at 350° seen from 10°: Δφ = 20°, wrapped across 0.
  b.hot_spots[0].angle_rad = 350.0 * kPi / 180.0;
  const double dp = (20.0 * kPi / 180.0) / 0.1;
  EXPECT_CLOSE(b.temperature_K(10.0 * kPi / 180.0, 0.01), 390.0 + 100.0 * std::exp(-dp * dp),
               rel(1e-13));

  EXPECT_EQ(b.distortion_m(1.0, 0.0), 0.0);
  ringguard::models::DistortionOrder o;
  o.order = 2;
  o.amplitude_m = 1e-5;
  o.phase_rad = 0.0;
  o.axial_scale = {{0.0, 0.1}, {1.0, 0.0}};
  o.axial_phase_rad = {{0.0}, {kPi / 4.0}};
  b.distortion.push_back(o);
  // A(0.05) = 0.5e-5, φ0 = π/4: at φ = π/4 the cosine is 1, at φ = 0 it is cos(−π/2) = 0.
  EXPECT_CLOSE(b.distortion_m(kPi / 4.0, 0.05), 0.5e-5, rel(1e-14));
  EXPECT_CLOSE(b.distortion_m(0.0, 0.05), 0.0, abs(1e-20));
}

}  // namespace
