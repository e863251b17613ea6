// The artefact writer: see artefact_writer.hpp.
#include "ringguard/offline/artefact_writer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <deque>
#include <numbers>
#include <span>
#include <stdexcept>

#include "ringguard/models/artefact_checksum.hpp"
#include "ringguard/models/artefact_schema.hpp"
#include "ringguard/models/evaporation.hpp"
#include "ringguard/models/kinematics.hpp"
#include "ringguard/models/lubricant.hpp"
#include "ringguard/models/sapphire_risk.hpp"
#include "ringguard/offline/h5_writer.hpp"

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

// The contents before they are written: owned arrays in the file's (C) order.
struct Owned {
  std::string path;
  ElementType type{ElementType::kFloat64};
  std::vector<std::uint64_t> dims;
  std::vector<double> f64;
  std::vector<std::int32_t> i32;
};

class Contents {
 public:
  void f64(const std::string& path, std::vector<double> v, std::vector<std::uint64_t> dims) {
    Owned& o = sets_.emplace_back();
    o.path = path;
    o.dims = std::move(dims);
    o.f64 = std::move(v);
  }
  void f64(const std::string& path, double v) { f64(path, std::vector<double>{v}, {1}); }
  void f64(const std::string& path, std::span<const double> v) {
    f64(path, std::vector<double>(v.begin(), v.end()), {v.size()});
  }
  void i32(const std::string& path, std::vector<std::int32_t> v, std::vector<std::uint64_t> dims) {
    Owned& o = sets_.emplace_back();
    o.path = path;
    o.type = ElementType::kInt32;
    o.dims = std::move(dims);
    o.i32 = std::move(v);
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

  [[nodiscard]] std::vector<models::NamedDataset> named() const {
    std::vector<models::NamedDataset> out;
    for (const Owned& o : sets_) {
      models::NamedDataset n;
      n.path = o.path;
      n.values.type = o.type;
      n.values.dims = o.dims;
      n.values.f64 = o.f64;
      n.values.i32 = o.i32;
      const models::DatasetSpec* s = models::find_dataset(models::artefact_schema(), o.path);
      if (s != nullptr) n.values.units = std::string(s->units);
      out.push_back(std::move(n));
    }
    return out;
  }
  [[nodiscard]] const std::deque<Owned>& sets() const { return sets_; }

 private:
  std::deque<Owned> sets_;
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

std::string join_axes(const models::DatasetSpec& s) {
  std::string out;
  for (const auto a : s.axes) {
    if (a.empty()) continue;
    if (!out.empty()) out += ", ";
    out += std::string(a);
  }
  return out;
}

}  // namespace

std::string utc_now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

ArtefactWriteSummary write_artefact(const std::string& path, const models::EngineConfig& config,
                                    const ThermalRomOnline& sapphire, int camera_period_steps,
                                    const ArtefactMetadata& meta,
                                    const ArtefactTableOptions& tables) {
  {
    const auto issues = models::validate(config);
    if (!issues.empty()) {
      std::string msg = "invalid engine configuration:";
      for (const auto& is : issues) {
        msg += "\n  " + is.key + " = " + is.value + " (accepted: " + is.accepted + ")";
      }
      bad(msg);
    }
  }
  const models::SapphireRomView view = sapphire.view();
  if (models::validate(view) != models::SapphireStatus::kOk) {
    bad("the sapphire reduced model fails models::validate (sizes, indices, tables or limits)");
  }
  if (camera_period_steps < 1) {
    bad("camera_period_steps = " + std::to_string(camera_period_steps) + " (accepted: >= 1)");
  }
  check_text("config_hash", meta.config_hash, false);
  check_text("solver_settings", meta.solver_settings, true);
  check_text("generator", meta.generator, false);
  check_text("generator_version", meta.generator_version, false);
  check_text("created_utc", meta.created_utc, true);

  Contents c;
  add_engine(c, config);
  add_lubricant(c, config, tables);
  add_sapphire(c, view, camera_period_steps);

  const models::ArtefactSchema& schema = models::artefact_schema();
  const std::vector<models::NamedDataset> named = c.named();
  const models::SchemaFinding f =
      models::check_datasets(schema, schema.version.minor, named, /*refuse_unknown=*/true);
  if (f.fault != models::SchemaFault::kNone) {
    bad(std::string("contents refused by the schema (") + models::to_string(f.fault) +
        "): " + f.message);
  }

  const std::string settings =
      meta.solver_settings + (meta.solver_settings.empty() ? "" : "; ") +
      "lubricant tables: viscosity every " + num(tables.viscosity_spacing_K) + " K over [" +
      num(config.oil.lubricant.valid_min_K) + ", " + num(config.oil.lubricant.valid_max_K) +
      "] K, evaporation every " + num(tables.evaporation_spacing_K) + " K over [" +
      num(tables.evaporation_min_K) + ", " + num(tables.evaporation_max_K) + "] K";
  const std::vector<std::pair<std::string, std::string>> attrs{
      {"schema", std::string(schema.name)},
      {"schema_version", models::to_string(schema.version)},
      {"generator", meta.generator},
      {"generator_version", meta.generator_version},
      {"config_hash", meta.config_hash},
      {"solver_settings", settings},
      {"created_utc", meta.created_utc.empty() ? utc_now_iso8601() : meta.created_utc},
      {"checksum_algorithm", std::string(models::kArtefactChecksumAlgorithm)},
  };

  ArtefactWriteSummary summary;
  H5Writer w(path);
  // Schema order, so that h5dump lists the groups as the schema does.
  for (const auto& spec : schema.datasets) {
    const models::NamedDataset* nd = nullptr;
    const Owned* o = nullptr;
    for (std::size_t k = 0; k < named.size(); ++k) {
      if (named[k].path == spec.path) {
        nd = &named[k];
        o = &c.sets()[k];
      }
    }
    if (nd == nullptr) continue;  // optional and absent (check_datasets passed)
    const std::string p(spec.path), units(spec.units), desc(spec.description);
    if (o->type == ElementType::kInt32) {
      w.dataset(p, std::span<const std::int32_t>(o->i32), o->dims, units, desc);
    } else {
      w.dataset(p, std::span<const double>(o->f64), o->dims, units, desc);
    }
    const std::uint64_t sum = models::dataset_checksum(p, nd->values);
    w.attribute(p, "checksum", models::checksum_hex(sum));
    if (spec.is_axis) w.attribute(p, "extrapolation", models::to_string(spec.extrapolation));
    if (const std::string ax = join_axes(spec); !ax.empty()) w.attribute(p, "axes", ax);
    if (!spec.uncertainty.empty()) w.attribute(p, "uncertainty", std::string(spec.uncertainty));
    summary.dataset_checksums.emplace_back(p, sum);
    summary.data_bytes += nd->values.count() * models::element_size(o->type);
  }
  summary.checksum = models::root_checksum(summary.dataset_checksums, attrs);
  for (const auto& [name, value] : attrs) w.attribute("/", name, value);
  w.attribute("/", "checksum", models::checksum_hex(summary.checksum));
  w.close();
  return summary;
}

}  // namespace ringguard::offline
