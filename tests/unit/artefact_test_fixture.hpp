// Shared by the artefact tests (test_artefact.cpp, test_artefact_shards.cpp): the engine
// configuration, a small real sapphire reduced model and ring tables on a small grid, so
// that each test binary builds its inputs in seconds (also under ASan).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_tables.hpp"
#include "ringguard/offline/artefact_writer.hpp"
#include "ringguard/offline/ring_tables.hpp"
#include "ringguard/offline/thermal_fe.hpp"
#include "ringguard/offline/thermal_rom.hpp"

namespace ringguard::test {

namespace models = ringguard::models;
namespace offline = ringguard::offline;

inline constexpr const char* kHash = "cfg-0123456789abcdef";

// ---------------------------------------------------------------------------------------------
// The inputs: the optical engine's config and a small real sapphire model.

inline models::EngineConfig engine_config() {
  models::EngineConfig c;
  c.bore.temperature_axial_K = {{0.0, 0.1}, {343.15, 333.15}};
  c.ring.tangential_tension_N = 10.0;
  c.numerics.bore_axial_nodes = 60;
  c.numerics.nodes_across = 31;  // the ring tables' section solves: coarse, fast
  return c;
}

// 8 × 4 × 2 elements (120 nodes), 2 × 2 heat zones, 2 × 1 camera zones, two stress points
// with an affine stress map, balanced order 8.
struct SapphireFixture {
  offline::ThermalRom rom;
  std::unique_ptr<offline::ThermalRomOnline> online;
  offline::SapphireDrive drive;  ///< its 2 × 2 zones over the full 0.1 m length
};

inline SapphireFixture build_sapphire() {
  const offline::CylinderGeometry g{0.0455, 0.0555, 0.1, 8, 4, 2};
  offline::ThermalBcs bcs;
  bcs.inner.convection = {400.0, 333.15};
  bcs.outer = {15.0, 300.0};
  bcs.end_z0 = {100.0, 320.0};
  bcs.end_zL = {100.0, 320.0};
  const offline::CylinderThermalFe fe(g, offline::sapphire_material(), bcs);
  offline::ThermalRomOutputs outs = offline::bore_monitoring_outputs(
      fe, 0.0, 0.0, 1, 1, offline::CameraLayout{2, 1, 0.0, 0.0, 0.0, 0.0, false});
  const int a0 = fe.node_index(1, 2, 0), b0 = fe.node_index(1, 2, g.n_r);
  const int a1 = fe.node_index(5, 1, 0), b1 = fe.node_index(5, 1, g.n_r);
  outs.stress.point_count = 2;
  outs.stress.temperature_node = {a0, a1};
  outs.stress.names = {"p0", "p1"};
  outs.stress.stress_Pa = [=](const Eigen::VectorXd& t) {
    Eigen::VectorXd s(6);
    s << 2e6 * (t[b0] - t[a0]), 1e6 * (t[b0] - t[a0]), 1e5 * (t[a0] - 330.0), 2e6 * (t[b1] - t[a1]),
        5e5 * (t[b1] - t[a1]), 0.0;
    return s;
  };
  offline::ThermalRomOptions opt;
  opt.reference_temp_K = 340.0;
  // 1 ms, not the default 10 ms, and a 5 ms camera period: the loop tests (test_loop.cpp)
  // replay 0.2–0.5 s sessions with IR frames every 10 ms and count thermal steps and
  // corrections, which needs a model step and camera period shorter than the frame interval.
  opt.step_s = 1e-3;
  opt.camera_period_steps = 5;
  opt.film_wall_temp_K = {345.0, 330.0, 338.0, 336.0};  // not the ambients: must round-trip
  SapphireFixture f;
  offline::BoreZoneLayout zones;
  zones.n_theta = 2;
  zones.n_z = 2;
  f.rom = offline::build_thermal_rom_with_order(fe, zones, outs, opt, 8);
  f.online = std::make_unique<offline::ThermalRomOnline>(f.rom);
  f.drive = offline::sapphire_drive(zones, fe, f.rom, 0.45);
  return f;
}

inline offline::ArtefactMetadata metadata(const std::string& created = "2025-01-31T12:00:00Z") {
  offline::ArtefactMetadata m;
  m.config_hash = kHash;
  m.solver_settings = "sapphire: order 8, mesh 8x4x2 (test)";
  m.generator = "test_artefact";
  m.generator_version = "0.1.0";
  m.created_utc = created;
  return m;
}

/// A small ring-table grid: 8 film × 4 supply × 4 gas × 5 squeeze nodes (the default grid's
/// node rules, fewer nodes), 64 asperity points, 5 K temperature steps.
inline offline::RingTableGrid small_grid() {
  offline::RingTableGrid g;
  g.film_nodes = 8;
  g.supply_nodes = 4;
  g.gas_intervals = 3;
  g.squeeze_intervals = 2;
  g.asperity_nodes = 64;
  g.temperature_step_K = 5.0;
  return g;
}

struct RingFixture {
  models::RingTables tables;
  models::RingEstimatorData data;
};

inline RingFixture build_ring(const models::EngineConfig& c) {
  return {offline::generate_ring_tables(c, small_grid()), offline::make_ring_estimator_data(c)};
}

}  // namespace ringguard::test
