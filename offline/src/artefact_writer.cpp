// The artefact writer: see artefact_writer.hpp.
#include "ringguard/offline/artefact_writer.hpp"

#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <map>
#include <numbers>
#include <span>
#include <stdexcept>

#include "ringguard/models/artefact_checksum.hpp"
#include "ringguard/models/artefact_schema.hpp"
#include "ringguard/models/evaporation.hpp"
#include "ringguard/models/kinematics.hpp"
#include "ringguard/models/lubricant.hpp"
#include "ringguard/models/sapphire_risk.hpp"
#include "ringguard/offline/sapphire_model.hpp"

namespace ringguard::offline {
namespace {

using models::ElementType;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// For messages and the settings text: 12 significant digits (253.15, not 253.15000000000001).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

[[noreturn]] void bad(const std::string& what) {
  throw std::invalid_argument("write_artefact: " + what);
}

class Contents {
 public:
  ArtefactDataset& add(const std::string& path, ElementType type, std::vector<std::uint64_t> dims) {
    ArtefactDataset& o = sets_.emplace_back();
    o.path = path;
    o.type = type;
    o.dims = std::move(dims);
    const models::DatasetSpec* spec = models::find_dataset(models::artefact_schema(), path);
    if (spec != nullptr) o.units = std::string(spec->units);
    return o;
  }
  void f64(const std::string& path, std::vector<double> v, std::vector<std::uint64_t> dims) {
    add(path, ElementType::kFloat64, std::move(dims)).f64 = std::move(v);
  }
  void f64(const std::string& path, double v) { f64(path, std::vector<double>{v}, {1}); }
  void f64(const std::string& path, std::span<const double> v) {
    f64(path, std::vector<double>(v.begin(), v.end()), {v.size()});
  }
  void i32(const std::string& path, std::vector<std::int32_t> v, std::vector<std::uint64_t> dims) {
    add(path, ElementType::kInt32, std::move(dims)).i32 = std::move(v);
  }
  void i32(const std::string& path, int v) { i32(path, std::vector<std::int32_t>{v}, {1}); }
  void i32(const std::string& path, std::span<const int> v) {
    i32(path, std::vector<std::int32_t>(v.begin(), v.end()), {v.size()});
  }
  // A column-major rows × cols matrix of the view, stored row-major [rows, cols].
  void matrix(const std::string& path, std::span<const double> col_major, int rows, int cols) {
    const auto r = static_cast<std::size_t>(rows), c = static_cast<std::size_t>(cols);
    if (col_major.size() != r * c) {
      bad(path + ": " + std::to_string(col_major.size()) + " values for " + std::to_string(rows) +
          " x " + std::to_string(cols));
    }
    std::vector<double> row_major(r * c);
    for (std::size_t i = 0; i < r; ++i) {
      for (std::size_t j = 0; j < c; ++j) row_major[i * c + j] = col_major[j * r + i];
    }
    f64(path, std::move(row_major), {r, c});
  }
  [[nodiscard]] std::vector<ArtefactDataset> take() {
    return {std::make_move_iterator(sets_.begin()), std::make_move_iterator(sets_.end())};
  }

 private:
  std::deque<ArtefactDataset> sets_;
};

// x_i = lo + i (hi − lo)/(n − 1), n = round((hi − lo)/spacing) + 1 ≥ 2.
std::vector<double> grid(double lo, double hi, double spacing, const char* what) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && hi > lo) || !(spacing > 0.0) ||
      !std::isfinite(spacing)) {
    bad(std::string(what) + ": range [" + num(lo) + ", " + num(hi) + "] K with spacing " +
        num(spacing) + " K (accepted: finite, max > min, spacing > 0)");
  }
  const double steps = std::round((hi - lo) / spacing);
  if (steps > 1e6) bad(std::string(what) + ": more than 1e6 points");
  const auto n = static_cast<std::size_t>(std::max(1.0, steps)) + 1;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = i + 1 == n ? hi : lo + static_cast<double>(i) * (hi - lo) / static_cast<double>(n - 1);
  }
  return x;
}

void check_text(const std::string& key, const std::string& v, bool allow_empty) {
  if (!allow_empty && v.empty()) bad(key + " is empty (accepted: non-empty text)");
  for (const char c : v) {
    if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') {
      bad(key + " contains control characters (accepted: printable text)");
    }
  }
}

void add_engine(Contents& c, const models::EngineConfig& cfg) {
  const auto& g = cfg.geometry;
  const int n = cfg.numerics.nodes_around;
  c.i32("/engine/ring_nodes", n);
  c.f64("/engine/bore_m", g.bore_m);
  c.f64("/engine/stroke_m", g.stroke_m);
  c.f64("/engine/conrod_m", g.conrod_m);
  c.f64("/engine/pin_offset_m", g.pin_offset_m);
  c.f64("/engine/top_ring_tdc_z_m", g.top_ring_tdc_z_m);
  c.f64("/engine/ring_axial_width_m", cfg.ring.axial_width_m);
  // The cycle solver's grids (offline/cycle.cpp, models/bore_film.hpp).
  std::vector<double> phi(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) phi[static_cast<std::size_t>(i)] = kTwoPi * i / n;
  c.f64("/engine/bore_phi_rad", phi);
  const models::CrankGeometry crank{g.crank_radius_m(), g.conrod_m, g.pin_offset_m};
  const double z_top = g.top_ring_tdc_z_m;
  const double z_bot = z_top + models::stroke_m(crank) + cfg.ring.axial_width_m;
  const int m = cfg.numerics.bore_axial_nodes;
  const double dz = (z_bot - z_top) / m;
  std::vector<double> z(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) z[static_cast<std::size_t>(k)] = z_top + (k + 0.5) * dz;
  c.f64("/engine/bore_z_m", z);
}

void add_lubricant(Contents& c, const models::EngineConfig& cfg, const ArtefactTableOptions& t) {
  const models::Lubricant& oil = cfg.oil.lubricant;
  c.f64("/lubricant/density_kg_per_m3", oil.density_kg_per_m3);
  const std::vector<double> tv =
      grid(oil.valid_min_K, oil.valid_max_K, t.viscosity_spacing_K, "viscosity table");
  std::vector<double> mu(tv.size());
  for (std::size_t i = 0; i < tv.size(); ++i) mu[i] = models::viscosity(oil, tv[i]).dynamic_Pa_s;
  c.f64("/lubricant/viscosity_temperature_K", tv);
  c.f64("/lubricant/dynamic_viscosity_Pa_s", mu);

  const models::Antoine antoine = models::antoine_constants(cfg.oil.species);
  const auto& b = cfg.bore;
  const double h_d = models::mass_transfer_coefficient_m_per_s(
      {b.gas_htc_W_per_m2K, b.gas_density_kg_per_m3, b.gas_cp_J_per_kgK, b.gas_lewis_number});
  const std::vector<double> te =
      grid(t.evaporation_min_K, t.evaporation_max_K, t.evaporation_spacing_K, "evaporation table");
  if (!(te.front() > 0.0)) bad("evaporation table: temperatures must be > 0 K");
  std::vector<double> pv(te.size()), rate(te.size());
  for (std::size_t i = 0; i < te.size(); ++i) {
    pv[i] = models::vapour_pressure(antoine, te[i]).pressure_Pa;
    rate[i] =
        models::evaporation_rate(antoine, h_d, te[i], oil.density_kg_per_m3).film_rate_m_per_s;
  }
  c.f64("/lubricant/evaporation_temperature_K", te);
  c.f64("/lubricant/vapour_pressure_Pa", pv);
  c.f64("/lubricant/evaporation_film_rate_m_per_s", rate);
  c.f64("/lubricant/mass_transfer_coefficient_m_per_s", h_d);
}

void add_sapphire(Contents& c, const models::SapphireRomView& v, int camera_period_steps) {
  const int r = v.order, n_in = v.zone_count + models::kSapphireAmbientInputs;
  c.i32("/sapphire/order", v.order);
  c.i32("/sapphire/zone_count", v.zone_count);
  c.i32("/sapphire/node_count", v.node_count);
  c.i32("/sapphire/camera_count", v.camera_count);
  c.i32("/sapphire/stress_point_count", v.stress_point_count);
  c.i32("/sapphire/camera_period_steps", camera_period_steps);
  c.f64("/sapphire/step_s", v.step_s);
  c.f64("/sapphire/reference_temp_K", v.reference_temp_K);
  c.matrix("/sapphire/transition", v.transition, r, r);
  c.matrix("/sapphire/input", v.input, r, n_in);
  c.f64("/sapphire/uniform_coords", v.uniform_coords);
  c.matrix("/sapphire/node_output", v.node_output, v.node_count, r);
  c.i32("/sapphire/node_fe_index", v.node_fe_index);
  c.i32("/sapphire/surface_nodes", v.surface_nodes);
  c.i32("/sapphire/wall_inner_nodes", v.wall_inner_nodes);
  c.i32("/sapphire/wall_outer_nodes", v.wall_outer_nodes);
  c.matrix("/sapphire/camera_output", v.camera_output, v.camera_count, r);
  c.matrix("/sapphire/kalman_gain", v.kalman_gain, r, v.camera_count);
  c.matrix("/sapphire/stress_output", v.stress_output, 3 * v.stress_point_count, r);
  c.f64("/sapphire/stress_offset_Pa", v.stress_offset_Pa);
  c.i32("/sapphire/stress_corr_row_begin", v.stress_corr_row_begin);
  c.i32("/sapphire/stress_corr_node", v.stress_corr_node);
  c.f64("/sapphire/stress_corr_Pa_per_K", v.stress_corr_Pa_per_K);
  c.i32("/sapphire/stress_temperature_node", v.stress_temperature_node);
  c.f64("/sapphire/transform_t0_K", v.transform_t0_K);
  c.f64("/sapphire/transform_dt_K", v.transform_dt_K);
  c.f64("/sapphire/transform_V_K", v.transform_V_K);
  c.f64("/sapphire/inverse_v0_K", v.inverse_v0_K);
  c.f64("/sapphire/inverse_dv_K", v.inverse_dv_K);
  c.f64("/sapphire/inverse_T_K", v.inverse_T_K);
  c.f64("/sapphire/ambient_K", std::span<const double>(v.ambient_K));
  c.f64("/sapphire/film_wall_K", std::span<const double>(v.film_wall_K));
  const models::SapphireRiskLimits& l = v.limits;
  c.f64("/sapphire/limits/surface_temp_limit_K", l.surface_temp_limit_K);
  c.f64("/sapphire/limits/temp_ratio_base_K", l.temp_ratio_base_K);
  c.f64("/sapphire/limits/wall_dT_limit_K", l.wall_dT_limit_K);
  c.f64("/sapphire/limits/heating_rate_limit_K_per_s", l.heating_rate_limit_K_per_s);
  c.f64("/sapphire/limits/heating_rate_window_s", l.heating_rate_window_s);
  c.f64("/sapphire/limits/safety_factor", l.safety_factor);
  c.f64("/sapphire/limits/strength_temps_K", l.strength_temps_K);
  c.f64("/sapphire/limits/strength_Pa", l.strength_Pa);
}

void add_drive(Contents& c, const SapphireDrive& d, int zone_count) {
  if (d.zones_around < 1 || d.zones_axial < 1 || !(d.z_max_m > d.z_min_m) ||
      !std::isfinite(d.theta_start_rad) || !std::isfinite(d.z_min_m) || !std::isfinite(d.z_max_m)) {
    bad("sapphire drive: " + std::to_string(d.zones_around) + " x " +
        std::to_string(d.zones_axial) + " zones over mesh z [" + num(d.z_min_m) + ", " +
        num(d.z_max_m) + "] m (accepted: >= 1 x 1, finite, z_max > z_min)");
  }
  const int inputs = d.zones_around * d.zones_axial + (d.pattern_input ? 1 : 0);
  if (inputs != zone_count) {
    bad("sapphire drive: " + std::to_string(inputs) + " inputs (" + std::to_string(d.zones_around) +
        " x " + std::to_string(d.zones_axial) + (d.pattern_input ? " + pattern" : "") +
        "), the reduced model has " + std::to_string(zone_count));
  }
  c.i32("/sapphire/drive/zones_around", d.zones_around);
  c.i32("/sapphire/drive/zones_axial", d.zones_axial);
  c.f64("/sapphire/drive/theta_start_rad", d.theta_start_rad);
  c.f64("/sapphire/drive/z_min_m", d.z_min_m);
  c.f64("/sapphire/drive/z_max_m", d.z_max_m);
  c.f64("/sapphire/drive/mesh_z_offset_m", d.mesh_z_offset_m);
  c.i32("/sapphire/drive/pattern_input", d.pattern_input ? 1 : 0);
  c.f64("/sapphire/drive/pattern_design_W_per_m2", d.pattern_design_W_per_m2);
  c.f64("/sapphire/drive/friction_to_bore_fraction", d.friction_to_bore_fraction);
  if (d.bore_node.size() != d.bore_theta_rad.size() * d.bore_z_m.size() || d.bore_node.empty()) {
    bad("sapphire drive: bore temperature grid of " + std::to_string(d.bore_node.size()) +
        " nodes for " + std::to_string(d.bore_z_m.size()) + " rows x " +
        std::to_string(d.bore_theta_rad.size()) + " angles (set_bore_temperature_grid)");
  }
  c.f64("/sapphire/drive/bore_theta_rad", std::span<const double>(d.bore_theta_rad));
  c.f64("/sapphire/drive/bore_z_m", std::span<const double>(d.bore_z_m));
  c.i32("/sapphire/drive/bore_node",
        std::vector<std::int32_t>(d.bore_node.begin(), d.bore_node.end()),
        {d.bore_z_m.size(), d.bore_theta_rad.size()});
}

void add_ring_constants(Contents& c, const models::RingTables& t) {
  c.f64("/ring/sigma_m", t.sigma_m);
  c.f64("/ring/width_m", t.width_m);
  c.f64("/ring/curvature_per_m", t.curvature_per_m);
  c.f64("/ring/below_ring_factor", t.below_ring_factor);
  c.f64("/ring/boundary_friction", t.boundary_friction);
  c.f64("/ring/regime_share", t.regime_share);
  c.f64("/ring/asperity_lambda0", t.asperity_lambda0);
  c.f64("/ring/asperity_dlambda", t.asperity_dlambda);
  c.f64("/ring/asperity_ln_N_per_m", t.asperity_ln_N_per_m);
  c.f64("/ring/viscosity_T0_K", t.viscosity_T0_K);
  c.f64("/ring/viscosity_dT_K", t.viscosity_dT_K);
  c.f64("/ring/viscosity_ln_Pa_s", t.viscosity_ln_Pa_s);
  c.f64("/ring/evaporation_T0_K", t.evaporation_T0_K);
  c.f64("/ring/evaporation_dT_K", t.evaporation_dT_K);
  c.f64("/ring/evaporation_ln_m_per_s", t.evaporation_ln_m_per_s);
}

void add_estimator(Contents& c, const models::EngineConfig& cfg,
                   const models::RingEstimatorData& d) {
  const auto& g = d.geometry;
  const auto n = static_cast<std::size_t>(g.nodes);
  const auto m = static_cast<std::size_t>(g.bore_axial_nodes);
  // The rest of the geometry is /engine: it must be the same numbers.
  const models::CrankGeometry crank{cfg.geometry.crank_radius_m(), cfg.geometry.conrod_m,
                                    cfg.geometry.pin_offset_m};
  if (g.nodes != cfg.numerics.nodes_around || g.bore_axial_nodes != cfg.numerics.bore_axial_nodes ||
      g.crank.crank_radius_m != crank.crank_radius_m ||
      g.crank.conrod_length_m != crank.conrod_length_m ||
      g.crank.pin_offset_m != crank.pin_offset_m ||
      g.top_ring_tdc_z_m != cfg.geometry.top_ring_tdc_z_m ||
      g.ring_width_m != cfg.ring.axial_width_m || g.bore_m != cfg.geometry.bore_m) {
    bad("ring estimator data: its geometry (nodes, bore cells, crank, ring z at TDC, width, "
        "bore) is not the configuration's (make_ring_estimator_data of this config)");
  }
  if (d.compliance_m_per_N_per_m.size() != n * n || d.dry_fit_clearance_m.size() != n ||
      (!d.distortion_m.empty() && d.distortion_m.size() != n * m)) {
    bad("ring estimator data: " + std::to_string(d.compliance_m_per_N_per_m.size()) +
        " compliance, " + std::to_string(d.dry_fit_clearance_m.size()) + " dry-fit and " +
        std::to_string(d.distortion_m.size()) + " distortion values for " + std::to_string(n) +
        " nodes x " + std::to_string(m) + " cells");
  }
  c.f64("/ring/estimator/compliance_m_per_N_per_m", d.compliance_m_per_N_per_m, {n, n});
  c.f64("/ring/estimator/dry_fit_clearance_m", d.dry_fit_clearance_m);
  if (!d.distortion_m.empty()) c.f64("/ring/estimator/distortion_m", d.distortion_m, {n, m});
  c.f64("/ring/estimator/elastic_pressure_Pa", g.elastic_pressure_Pa);
  c.f64("/ring/estimator/ambient_pressure_Pa", g.ambient_pressure_Pa);
  c.f64("/ring/estimator/bore_z_top_m", g.bore_z_top_m);
  c.f64("/ring/estimator/bore_z_bottom_m", g.bore_z_bottom_m);
  c.f64("/ring/estimator/ring_wear_coefficient", g.ring_wear.wear_coefficient);
  c.f64("/ring/estimator/ring_hardness_Pa", g.ring_wear.hardness_Pa);
  c.f64("/ring/estimator/bore_wear_coefficient", g.bore_wear.wear_coefficient);
  c.f64("/ring/estimator/bore_hardness_Pa", g.bore_wear.hardness_Pa);
}

void add_face(Contents& c, const std::string& group, const models::RingTables::Face& f,
              const models::FaceTableView& v) {
  const std::uint64_t nx = f.film.size(), nr = f.supply.size(), ng = f.gas.size(),
                      ns = f.squeeze.size();
  if (f.values.size() != nx * nr * ng * ns * models::kFaceQuantities ||
      f.inlet.size() != nx * ng * ns || f.detach.size() != nx * ng * ns) {
    bad(group + ": " + std::to_string(f.values.size()) + " values, " +
        std::to_string(f.inlet.size()) + " inlet and " + std::to_string(f.detach.size()) +
        " detach entries for axes of " + std::to_string(nx) + ", " + std::to_string(nr) + ", " +
        std::to_string(ng) + ", " + std::to_string(ns) + " nodes");
  }
  c.f64(group + "/film_axis", f.film);
  c.f64(group + "/supply_axis", f.supply);
  c.f64(group + "/gas_axis", f.gas);
  c.f64(group + "/squeeze_axis", f.squeeze);
  c.add(group + "/axis_uniform", ElementType::kUInt8, {4}).u8 = {
      static_cast<std::uint8_t>(v.film.uniform), static_cast<std::uint8_t>(v.supply.uniform),
      static_cast<std::uint8_t>(v.gas.uniform), static_cast<std::uint8_t>(v.squeeze.uniform)};
  c.add(group + "/values", ElementType::kFloat32, {nx, nr, ng, ns, models::kFaceQuantities}).f32 =
      f.values;
  c.f64(group + "/flooded_inlet", f.inlet, {nx, ng, ns});
  c.f64(group + "/detach_psi", f.detach, {nx, ng, ns});
}

std::string join_axes(const models::DatasetSpec& s) {
  std::string out;
  for (const auto a : s.axes) {
    if (a.empty()) continue;
    if (!out.empty()) out += ", ";
    out += std::string(a);
  }
  return out;
}

// ---- HDF5 (C API behind RAII).
[[noreturn]] void h5fail(const std::string& file, const std::string& what) {
  throw std::runtime_error("HDF5 " + file + ": " + what);
}

template <herr_t (*Close)(hid_t)>
class Id {
 public:
  explicit Id(hid_t id = -1) : id_(id) {}
  ~Id() {
    if (id_ >= 0) Close(id_);
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool ok() const { return id_ >= 0; }
  hid_t release() {
    const hid_t i = id_;
    id_ = -1;
    return i;
  }

 private:
  hid_t id_;
};
using H5File = Id<H5Fclose>;
using H5Set = Id<H5Dclose>;
using H5Type = Id<H5Tclose>;
using H5Space = Id<H5Sclose>;
using H5Attr = Id<H5Aclose>;
using H5Plist = Id<H5Pclose>;
using H5Object = Id<H5Oclose>;

hid_t native_type(ElementType t) {
  switch (t) {
    case ElementType::kFloat64:
      return H5T_NATIVE_DOUBLE;
    case ElementType::kInt32:
      return H5T_NATIVE_INT32;
    case ElementType::kUInt8:
      return H5T_NATIVE_UINT8;
    case ElementType::kFloat32:
      return H5T_NATIVE_FLOAT;
  }
  return H5T_NATIVE_DOUBLE;
}

// Little-endian file types: the file is the same bytes on every host.
hid_t file_type(ElementType t) {
  switch (t) {
    case ElementType::kFloat64:
      return H5T_IEEE_F64LE;
    case ElementType::kInt32:
      return H5T_STD_I32LE;
    case ElementType::kUInt8:
      return H5T_STD_U8LE;
    case ElementType::kFloat32:
      return H5T_IEEE_F32LE;
  }
  return H5T_IEEE_F64LE;
}

const void* data_of(const ArtefactDataset& d) {
  switch (d.type) {
    case ElementType::kFloat64:
      return d.f64.data();
    case ElementType::kInt32:
      return d.i32.data();
    case ElementType::kUInt8:
      return d.u8.data();
    case ElementType::kFloat32:
      return d.f32.data();
  }
  return nullptr;
}

void string_attribute(const std::string& file, hid_t obj, const std::string& name,
                      const std::string& value) {
  const H5Type type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), value.empty() ? 1 : value.size());
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  const H5Space space(H5Screate(H5S_SCALAR));
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  const H5Attr attr(
      H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.ok() || H5Awrite(attr.get(), type.get(), value.c_str()) < 0) {
    h5fail(file, "cannot write attribute " + name);
  }
}

// Writes d at `path` (intermediate groups created) with string attributes.
void write_set(const std::string& file, hid_t f, const std::string& path, const ArtefactDataset& d,
               const std::vector<std::pair<std::string, std::string>>& attrs) {
  std::vector<hsize_t> hd(d.dims.begin(), d.dims.end());
  if (d.values().size() != d.values().count()) {
    h5fail(file, path + ": " + std::to_string(d.values().size()) + " values for dims " +
                     models::format_dims(d.dims));
  }
  const H5Space space(H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr));
  const H5Plist lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  const H5Set set(H5Dcreate2(f, path.c_str(), file_type(d.type), space.get(), lcpl.get(),
                             H5P_DEFAULT, H5P_DEFAULT));
  if (!set.ok()) h5fail(file, "cannot create dataset " + path);
  if (d.values().count() > 0 &&
      H5Dwrite(set.get(), native_type(d.type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data_of(d)) < 0) {
    h5fail(file, "cannot write dataset " + path);
  }
  for (const auto& [k, v] : attrs) string_attribute(file, set.get(), k, v);
}

hid_t create_file(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by exceptions
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) h5fail(path, "cannot create the file (directory missing or not writable?)");
  return f;
}

[[noreturn]] void shard_refuse(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

void close_file(const std::string& path, H5File& f) {
  const hid_t id = f.release();
  if (H5Fflush(id, H5F_SCOPE_GLOBAL) < 0 || H5Fclose(id) < 0) h5fail(path, "cannot flush/close");
}

bool read_string_attribute(hid_t obj, const char* name, std::string& out) {
  if (H5Aexists(obj, name) <= 0) return false;
  const H5Attr attr(H5Aopen(obj, name, H5P_DEFAULT));
  const H5Type type(H5Aget_type(attr.get()));
  if (!attr.ok() || !type.ok() || H5Tget_class(type.get()) != H5T_STRING) return false;
  if (H5Tis_variable_str(type.get()) > 0) {
    const H5Type mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* p = nullptr;
    if (H5Aread(attr.get(), mem.get(), &p) < 0) return false;
    out = p != nullptr ? p : "";
    if (p != nullptr) H5free_memory(p);
    return true;
  }
  std::string buf(H5Tget_size(type.get()) + 1, '\0');
  if (H5Aread(attr.get(), type.get(), buf.data()) < 0) return false;
  out = buf.substr(0, std::strlen(buf.c_str()));
  return true;
}

// Every dataset of an open file: (path, contents, its "checksum" attribute text).
struct ReadSet {
  ArtefactDataset d;
  std::string checksum;
};

std::vector<ReadSet> read_all(const std::string& file, hid_t f) {
  std::vector<std::string> paths;
  const auto visit = [](hid_t g, const char* name, const H5L_info_t*, void* data) -> herr_t {
    const H5Object o(H5Oopen(g, name, H5P_DEFAULT));
    if (o.ok() && H5Iget_type(o.get()) == H5I_DATASET) {
      static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
    }
    return 0;
  };
  if (H5Lvisit(f, H5_INDEX_NAME, H5_ITER_INC, visit, &paths) < 0) {
    throw std::invalid_argument(file + ": cannot list the datasets (damaged file)");
  }
  std::vector<ReadSet> out;
  for (const auto& p : paths) {
    const H5Set set(H5Dopen2(f, p.c_str(), H5P_DEFAULT));
    const H5Type type(H5Dget_type(set.get()));
    const H5Space space(H5Dget_space(set.get()));
    if (!set.ok() || !type.ok() || !space.ok()) {
      throw std::invalid_argument(file + ": " + p + " cannot be opened (damaged file)");
    }
    ReadSet r;
    r.d.path = p;
    const std::size_t size = H5Tget_size(type.get());
    const H5T_class_t cls = H5Tget_class(type.get());
    if (cls == H5T_FLOAT && size == 8) {
      r.d.type = ElementType::kFloat64;
    } else if (cls == H5T_FLOAT && size == 4) {
      r.d.type = ElementType::kFloat32;
    } else if (cls == H5T_INTEGER && size == 4 && H5Tget_sign(type.get()) == H5T_SGN_2) {
      r.d.type = ElementType::kInt32;
    } else if (cls == H5T_INTEGER && size == 1 && H5Tget_sign(type.get()) == H5T_SGN_NONE) {
      r.d.type = ElementType::kUInt8;
    } else {
      throw std::invalid_argument(file + ": " + p + " has an element type a shard does not hold");
    }
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0 || rank > 8) throw std::invalid_argument(file + ": " + p + ": bad dataspace");
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    r.d.dims.assign(dims.begin(), dims.end());
    std::uint64_t n = 1;
    for (const auto x : r.d.dims) n *= x;
    switch (r.d.type) {
      case ElementType::kFloat64:
        r.d.f64.resize(n);
        break;
      case ElementType::kInt32:
        r.d.i32.resize(n);
        break;
      case ElementType::kUInt8:
        r.d.u8.resize(n);
        break;
      case ElementType::kFloat32:
        r.d.f32.resize(n);
        break;
    }
    if (n > 0 && H5Dread(set.get(), native_type(r.d.type), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                         const_cast<void*>(data_of(r.d))) < 0) {
      throw std::invalid_argument(file + ": " + p + " cannot be read (truncated or damaged)");
    }
    (void)read_string_attribute(set.get(), "units", r.d.units);
    (void)read_string_attribute(set.get(), "checksum", r.checksum);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> root_attributes(const std::string& schema_name,
                                                                 const std::string& schema_version,
                                                                 const ArtefactMetadata& meta,
                                                                 const std::string& settings) {
  return {
      {"schema", schema_name},
      {"schema_version", schema_version},
      {"generator", meta.generator},
      {"generator_version", meta.generator_version},
      {"config_hash", meta.config_hash},
      {"solver_settings", settings},
      {"created_utc", meta.created_utc.empty() ? utc_now_iso8601() : meta.created_utc},
      {"checksum_algorithm", std::string(models::kArtefactChecksumAlgorithm)},
  };
}

void check_meta(const ArtefactMetadata& meta) {
  check_text("config_hash", meta.config_hash, false);
  check_text("solver_settings", meta.solver_settings, true);
  check_text("generator", meta.generator, false);
  check_text("generator_version", meta.generator_version, false);
  check_text("created_utc", meta.created_utc, true);
}

std::vector<double> grid_numbers(const RingTableGrid& g) {
  return {g.film_log_min,
          g.film_log_max,
          static_cast<double>(g.film_nodes),
          static_cast<double>(g.supply_nodes),
          static_cast<double>(g.gas_intervals),
          static_cast<double>(g.squeeze_intervals),
          static_cast<double>(g.asperity_nodes),
          g.temperature_min_K,
          g.temperature_max_K,
          g.temperature_step_K};
}

}  // namespace

models::DatasetValues ArtefactDataset::values() const {
  models::DatasetValues v;
  v.type = type;
  v.dims = dims;
  v.f64 = f64;
  v.i32 = i32;
  v.u8 = u8;
  v.f32 = f32;
  v.units = units;
  return v;
}

std::string utc_now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void set_bore_temperature_grid(SapphireDrive& d, const CylinderThermalFe& fe,
                               const ThermalRom& rom) {
  const auto& g = fe.geometry();
  // FE node → (angle index, row index) for the inner surface (k_r = 0).
  std::map<int, std::pair<int, int>> inner;
  for (int j = 0; j <= g.n_z; ++j) {
    for (int i = 0; i < g.n_theta; ++i) inner[fe.node_index(i, j, 0)] = {i, j};
  }
  std::map<int, std::map<int, int>> by_row;  // row → angle → node output
  for (std::size_t k = 0; k < rom.node_output_fe_node.size(); ++k) {
    const auto it = inner.find(rom.node_output_fe_node[k]);
    if (it != inner.end()) by_row[it->second.second][it->second.first] = static_cast<int>(k);
  }
  if (by_row.empty()) {
    throw std::invalid_argument(
        "bore temperature grid: the reduced model has no node output "
        "on the inner bore surface");
  }
  d.bore_theta_rad.clear();
  d.bore_z_m.clear();
  d.bore_node.clear();
  const std::map<int, int>& first = by_row.begin()->second;
  for (const auto& [i, k] : first) d.bore_theta_rad.push_back(fe.node_theta_rad(i));
  for (const auto& [j, row] : by_row) {
    if (row.size() != first.size() ||
        !std::equal(row.begin(), row.end(), first.begin(),
                    [](const auto& a, const auto& b) { return a.first == b.first; })) {
      throw std::invalid_argument(
          "bore temperature grid: row " + std::to_string(j) + " has " + std::to_string(row.size()) +
          " node outputs at other angles than row " + std::to_string(by_row.begin()->first) + " (" +
          std::to_string(first.size()) + "): not a full grid");
    }
    d.bore_z_m.push_back(fe.node_z_m(j));
    for (const auto& [i, k] : row) d.bore_node.push_back(k);
  }
}

SapphireDrive sapphire_drive(const BoreZoneLayout& zones, const CylinderThermalFe& fe,
                             const ThermalRom& rom, double friction_to_bore_fraction) {
  SapphireDrive d;
  const double length_m = fe.geometry().length_m;
  d.zones_around = zones.n_theta;
  d.zones_axial = zones.n_z;
  d.theta_start_rad = zones.theta_start_rad;
  const bool full = !(zones.z_max_m > zones.z_min_m);  // BoreZoneLayout: the full length
  d.z_min_m = full ? 0.0 : zones.z_min_m;
  d.z_max_m = full ? length_m : zones.z_max_m;
  d.pattern_input = !zones.pattern_W_per_m2.empty();
  d.pattern_design_W_per_m2 = pattern_scale_W_per_m2(zones);
  d.friction_to_bore_fraction = friction_to_bore_fraction;
  set_bore_temperature_grid(d, fe, rom);
  return d;
}

SapphireDrive sapphire_drive(const models::EngineConfig& cfg, const SapphireModel& m) {
  SapphireDrive d =
      sapphire_drive(m.setup.zones, *m.fe, m.rom, cfg.sapphire.friction_to_bore_fraction);
  d.mesh_z_offset_m = cfg.sapphire.top_end_z_m;
  // The value the model itself applies at the design point (build_sapphire_model).
  if (d.pattern_input && m.gas_zone_flux_W_per_m2.size() > 0) {
    d.pattern_design_W_per_m2 = m.gas_zone_flux_W_per_m2[m.gas_zone_flux_W_per_m2.size() - 1];
  }
  return d;
}

std::vector<ArtefactDataset> artefact_common_datasets(
    const models::EngineConfig& config, const ThermalRomOnline& sapphire, int camera_period_steps,
    const SapphireDrive& drive, const models::RingTables& ring,
    const models::RingEstimatorData& estimator, const ArtefactTableOptions& tables) {
  {
    const auto issues = models::validate(config);
    if (!issues.empty()) {
      bad(models::issues_text(issues));
    }
  }
  const models::SapphireRomView view = sapphire.view();
  if (models::validate(view) != models::SapphireStatus::kOk) {
    bad("the sapphire reduced model fails models::validate (sizes, indices, tables or limits)");
  }
  if (camera_period_steps < 1) {
    bad("camera_period_steps = " + std::to_string(camera_period_steps) + " (accepted: >= 1)");
  }
  Contents c;
  add_engine(c, config);
  add_lubricant(c, config, tables);
  add_sapphire(c, view, camera_period_steps);
  add_drive(c, drive, view.zone_count);
  add_ring_constants(c, ring);
  add_estimator(c, config, estimator);
  return c.take();
}

std::vector<ArtefactDataset> ring_face_datasets(const models::RingTables& ring) {
  const models::RingTablesView v = ring.view();
  Contents c;
  add_face(c, "/ring/upstroke", ring.upstroke, v.upstroke);
  add_face(c, "/ring/downstroke", ring.downstroke, v.downstroke);
  return c.take();
}

std::string artefact_settings_text(const ArtefactMetadata& meta, const models::EngineConfig& config,
                                   const ArtefactTableOptions& tables) {
  return meta.solver_settings + (meta.solver_settings.empty() ? "" : "; ") +
         "lubricant tables: viscosity every " + num(tables.viscosity_spacing_K) + " K over [" +
         num(config.oil.lubricant.valid_min_K) + ", " + num(config.oil.lubricant.valid_max_K) +
         "] K, evaporation every " + num(tables.evaporation_spacing_K) + " K over [" +
         num(tables.evaporation_min_K) + ", " + num(tables.evaporation_max_K) + "] K";
}

ArtefactWriteSummary write_artefact_datasets(const std::string& path,
                                             const std::vector<ArtefactDataset>& datasets,
                                             const ArtefactMetadata& meta) {
  check_meta(meta);
  const models::ArtefactSchema& schema = models::artefact_schema();
  std::vector<models::NamedDataset> named;
  named.reserve(datasets.size());
  for (const ArtefactDataset& d : datasets) named.push_back({d.path, d.values()});
  const models::SchemaFinding f =
      models::check_datasets(schema, schema.version.minor, named, /*refuse_unknown=*/true);
  if (f.fault != models::SchemaFault::kNone) {
    bad(std::string("contents refused by the schema (") + models::to_string(f.fault) +
        "): " + f.message);
  }
  const auto attrs = root_attributes(std::string(schema.name), models::to_string(schema.version),
                                     meta, meta.solver_settings);

  ArtefactWriteSummary summary;
  H5File file(create_file(path));
  // Schema order, so that h5dump lists the groups as the schema does.
  for (const auto& spec : schema.datasets) {
    std::size_t k = 0;
    while (k < named.size() && named[k].path != spec.path) ++k;
    if (k == named.size()) continue;  // optional and absent (check_datasets passed)
    const std::string p(spec.path);
    const std::uint64_t sum = models::dataset_checksum(p, named[k].values);
    std::vector<std::pair<std::string, std::string>> a{
        {"units", std::string(spec.units)},
        {"description", std::string(spec.description)},
        {"checksum", models::checksum_hex(sum)}};
    if (spec.is_axis) a.emplace_back("extrapolation", models::to_string(spec.extrapolation));
    if (const std::string ax = join_axes(spec); !ax.empty()) a.emplace_back("axes", ax);
    if (!spec.uncertainty.empty()) a.emplace_back("uncertainty", std::string(spec.uncertainty));
    write_set(path, file.get(), p, datasets[k], a);
    summary.dataset_checksums.emplace_back(p, sum);
    summary.data_bytes += named[k].values.count() * models::element_size(datasets[k].type);
  }
  summary.checksum = models::root_checksum(summary.dataset_checksums, attrs);
  for (const auto& [name, value] : attrs) string_attribute(path, file.get(), name, value);
  string_attribute(path, file.get(), "checksum", models::checksum_hex(summary.checksum));
  close_file(path, file);
  return summary;
}

ArtefactWriteSummary write_artefact(const std::string& path, const models::EngineConfig& config,
                                    const ThermalRomOnline& sapphire, int camera_period_steps,
                                    const SapphireDrive& drive, const models::RingTables& ring,
                                    const models::RingEstimatorData& estimator,
                                    const ArtefactMetadata& meta,
                                    const ArtefactTableOptions& tables) {
  check_meta(meta);
  std::vector<ArtefactDataset> sets = artefact_common_datasets(
      config, sapphire, camera_period_steps, drive, ring, estimator, tables);
  for (ArtefactDataset& d : ring_face_datasets(ring)) sets.push_back(std::move(d));
  ArtefactMetadata m = meta;
  m.solver_settings = artefact_settings_text(meta, config, tables);
  return write_artefact_datasets(path, sets, m);
}

// ---- Shards.

void write_table_shard(const std::string& path, const RingTablePart& part,
                       const RingTableGrid& grid, const ArtefactMetadata& meta,
                       const std::vector<ArtefactDataset>& common) {
  check_meta(meta);
  if (part.count < 1 || part.index < 0 || part.index >= part.count) {
    bad("table shard: part " + std::to_string(part.index) + " of " + std::to_string(part.count));
  }
  if ((part.index == 0) == common.empty()) {
    bad("table shard: part 0 carries the common datasets, the others none");
  }
  std::vector<ArtefactDataset> sets;
  const auto add = [&sets](std::string p, ElementType t, std::vector<std::uint64_t> dims,
                           const std::string& units) -> ArtefactDataset& {
    ArtefactDataset& d = sets.emplace_back();
    d.path = std::move(p);
    d.type = t;
    d.dims = std::move(dims);
    d.units = units;
    return d;
  };
  add("/shard/grid", ElementType::kFloat64, {10}, "1").f64 = grid_numbers(grid);
  add("/shard/values", ElementType::kFloat32, {part.values.size()}, "1").f32 = part.values;
  add("/shard/flooded_inlet", ElementType::kFloat64, {part.inlet.size()}, "1").f64 = part.inlet;
  add("/shard/detach_psi", ElementType::kFloat64, {part.detach.size()}, "1").f64 = part.detach;
  add("/shard/columns", ElementType::kFloat64, {1}, "1").f64 = {static_cast<double>(part.columns)};
  add("/shard/solves", ElementType::kFloat64, {2}, "1").f64 = {static_cast<double>(part.solves),
                                                               static_cast<double>(part.warnings)};
  std::vector<std::pair<std::string, std::uint64_t>> sums;
  H5File file(create_file(path));
  for (const ArtefactDataset& d : sets) {
    const std::uint64_t sum = models::dataset_checksum(d.path, d.values());
    write_set(path, file.get(), d.path, d,
              {{"units", d.units}, {"checksum", models::checksum_hex(sum)}});
    sums.emplace_back(d.path, sum);
  }
  for (const ArtefactDataset& d : common) {
    // Checksummed as the artefact dataset it is (its artefact path), stored under /common.
    const std::uint64_t sum = models::dataset_checksum(d.path, d.values());
    write_set(path, file.get(), "/common" + d.path, d,
              {{"units", d.units}, {"checksum", models::checksum_hex(sum)}});
    sums.emplace_back("/common" + d.path, sum);
  }
  auto attrs = root_attributes(std::string(kTableShardSchemaName),
                               std::string(kTableShardSchemaVersion), meta, meta.solver_settings);
  attrs.emplace_back("grid", ring_table_grid_text(grid));
  attrs.emplace_back("shard_index", std::to_string(part.index));
  attrs.emplace_back("shard_count", std::to_string(part.count));
  for (const auto& [name, value] : attrs) string_attribute(path, file.get(), name, value);
  string_attribute(path, file.get(), "checksum",
                   models::checksum_hex(models::root_checksum(sums, attrs)));
  close_file(path, file);
}

TableShard read_table_shard(const std::string& path) {
  const auto refuse = [&path](const std::string& what) { shard_refuse(path, what); };
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    refuse("not a readable HDF5 file (missing, unreadable, truncated or not HDF5)");
  }
  const H5File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.ok()) refuse("HDF5 cannot open it (truncated or damaged)");
  std::map<std::string, std::string> attrs;
  for (const char* name : {"schema", "schema_version", "generator", "generator_version",
                           "config_hash", "solver_settings", "created_utc", "checksum_algorithm",
                           "checksum", "grid", "shard_index", "shard_count"}) {
    std::string v;
    if (read_string_attribute(file.get(), name, v)) attrs[name] = v;
  }
  const auto attr = [&](const char* name) -> const std::string& {
    const auto it = attrs.find(name);
    if (it == attrs.end()) refuse(std::string("root attribute ") + name + " missing");
    return it->second;
  };
  if (attrs.count("schema") != 0 && attrs["schema"] == models::kArtefactSchemaName) {
    refuse("an artefact, not a table shard (already merged; `ringguard inspect` it)");
  }
  if (attrs.count("schema") == 0 || attrs["schema"] != kTableShardSchemaName) {
    refuse("not a ring-table shard (root attribute schema = " +
           (attrs.count("schema") != 0 ? "\"" + attrs["schema"] + "\"" : std::string("absent")) +
           ", expected \"" + std::string(kTableShardSchemaName) + "\")");
  }
  if (attr("schema_version") != kTableShardSchemaVersion) {
    refuse("shard schema version " + attr("schema_version") + ", this build reads " +
           std::string(kTableShardSchemaVersion));
  }
  TableShard s;
  s.path = path;
  s.config_hash = attr("config_hash");
  s.generator = attr("generator");
  s.generator_version = attr("generator_version");
  s.solver_settings = attr("solver_settings");
  s.grid_text = attr("grid");
  s.created_utc = attrs.count("created_utc") != 0 ? attrs["created_utc"] : std::string();
  const auto to_int = [&](const char* name) {
    const std::string& t = attr(name);
    if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos) {
      refuse(std::string("root attribute ") + name + " = \"" + t + "\" is not a whole number");
    }
    return std::stoi(t);
  };
  s.part.index = to_int("shard_index");
  s.part.count = to_int("shard_count");
  if (s.part.count < 1 || s.part.index >= s.part.count) {
    refuse("shard " + std::to_string(s.part.index) + "/" + std::to_string(s.part.count) +
           " (accepted: index < count)");
  }
  std::vector<ReadSet> sets = read_all(path, file.get());
  std::vector<std::pair<std::string, std::uint64_t>> sums;
  for (const ReadSet& r : sets) {
    const bool common = r.d.path.rfind("/common/", 0) == 0;
    const std::string sum_path = common ? r.d.path.substr(7) : r.d.path;
    const std::uint64_t computed = models::dataset_checksum(sum_path, r.d.values());
    std::uint64_t stored = 0;
    if (!models::parse_checksum_hex(r.checksum, stored) || stored != computed) {
      refuse(r.d.path + ": checksum mismatch (stored \"" + r.checksum + "\", computed " +
             models::checksum_hex(computed) + "): the shard was damaged after it was written");
    }
    sums.emplace_back(r.d.path, stored);
  }
  std::vector<std::pair<std::string, std::string>> root(attrs.begin(), attrs.end());
  std::uint64_t stored_root = 0;
  if (!models::parse_checksum_hex(attr("checksum"), stored_root) ||
      stored_root != models::root_checksum(sums, root)) {
    refuse("root checksum mismatch (a dataset or root attribute changed, was added or removed)");
  }
  const auto find = [&](const std::string& p) -> ArtefactDataset& {
    for (ReadSet& r : sets) {
      if (r.d.path == p) return r.d;
    }
    shard_refuse(path, "dataset " + p + " missing");
  };
  const ArtefactDataset& g = find("/shard/grid");
  if (g.type != ElementType::kFloat64 || g.f64.size() != 10) refuse("/shard/grid: not 10 float64");
  s.grid.film_log_min = g.f64[0];
  s.grid.film_log_max = g.f64[1];
  s.grid.film_nodes = static_cast<int>(g.f64[2]);
  s.grid.supply_nodes = static_cast<int>(g.f64[3]);
  s.grid.gas_intervals = static_cast<int>(g.f64[4]);
  s.grid.squeeze_intervals = static_cast<int>(g.f64[5]);
  s.grid.asperity_nodes = static_cast<int>(g.f64[6]);
  s.grid.temperature_min_K = g.f64[7];
  s.grid.temperature_max_K = g.f64[8];
  s.grid.temperature_step_K = g.f64[9];
  if (ring_table_grid_text(s.grid) != s.grid_text) {
    refuse("/shard/grid does not match the grid attribute \"" + s.grid_text + "\"");
  }
  ArtefactDataset& v = find("/shard/values");
  ArtefactDataset& in = find("/shard/flooded_inlet");
  ArtefactDataset& de = find("/shard/detach_psi");
  const ArtefactDataset& co = find("/shard/columns");
  const ArtefactDataset& so = find("/shard/solves");
  if (v.type != ElementType::kFloat32 || in.type != ElementType::kFloat64 ||
      de.type != ElementType::kFloat64 || co.f64.size() != 1 || so.f64.size() != 2) {
    refuse("shard datasets of the wrong type or size");
  }
  s.part.values = std::move(v.f32);
  s.part.inlet = std::move(in.f64);
  s.part.detach = std::move(de.f64);
  s.part.columns = static_cast<std::size_t>(co.f64[0]);
  s.part.solves = static_cast<std::size_t>(so.f64[0]);
  s.part.warnings = static_cast<std::size_t>(so.f64[1]);
  for (ReadSet& r : sets) {
    if (r.d.path.rfind("/common/", 0) == 0) {
      r.d.path = r.d.path.substr(7);
      s.common.push_back(std::move(r.d));
    }
  }
  if ((s.part.index == 0) == s.common.empty()) {
    refuse(s.part.index == 0 ? "shard 0 without the common datasets (/common)"
                             : "a shard other than 0 with common datasets");
  }
  return s;
}

ArtefactWriteSummary merge_table_shards(const std::vector<std::string>& shard_paths,
                                        const std::string& output, const std::string& created_utc) {
  const auto refuse = [](const std::string& what) {
    throw std::invalid_argument("tables merge: " + what);
  };
  if (shard_paths.empty()) refuse("no shard files given");
  std::vector<TableShard> shards;
  for (const auto& p : shard_paths) shards.push_back(read_table_shard(p));
  const TableShard& first = shards.front();
  for (const TableShard& s : shards) {
    const auto differ = [&](const char* what, const std::string& a, const std::string& b) {
      if (a != b) {
        refuse(std::string(what) + " differs: " + first.path + " has \"" + a + "\", " + s.path +
               " has \"" + b + "\" (all shards must come from one `ringguard tables` set-up)");
      }
    };
    differ("config hash", first.config_hash, s.config_hash);
    differ("grid", first.grid_text, s.grid_text);
    differ("generator version", first.generator_version, s.generator_version);
    differ("generator", first.generator, s.generator);
    differ("solver settings", first.solver_settings, s.solver_settings);
    differ("shard count", std::to_string(first.part.count), std::to_string(s.part.count));
  }
  const int n = first.part.count;
  std::vector<const TableShard*> by_index(static_cast<std::size_t>(n), nullptr);
  for (const TableShard& s : shards) {
    const TableShard*& slot = by_index[static_cast<std::size_t>(s.part.index)];
    if (slot != nullptr) {
      refuse("shard " + std::to_string(s.part.index) + "/" + std::to_string(n) +
             " given twice: " + slot->path + " and " + s.path);
    }
    slot = &s;
  }
  std::string missing;
  for (int i = 0; i < n; ++i) {
    if (by_index[static_cast<std::size_t>(i)] == nullptr) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(n);
    }
  }
  if (!missing.empty()) refuse("shard(s) " + missing + " missing");

  models::RingTables tables = ring_table_layout(first.grid);
  std::vector<RingTablePart> parts;
  for (const TableShard& s : shards) parts.push_back(s.part);
  assemble_ring_tables(parts, tables);
  std::vector<ArtefactDataset> sets = by_index[0]->common;
  for (ArtefactDataset& d : ring_face_datasets(tables)) sets.push_back(std::move(d));
  ArtefactMetadata meta;
  meta.config_hash = first.config_hash;
  meta.solver_settings = first.solver_settings;
  meta.generator = first.generator;
  meta.generator_version = first.generator_version;
  meta.created_utc = created_utc;
  return write_artefact_datasets(output, sets, meta);
}

}  // namespace ringguard::offline
