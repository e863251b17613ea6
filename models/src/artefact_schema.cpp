// The artefact schema's entries and checks: see artefact_schema.hpp.
#include "ringguard/models/artefact_schema.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace ringguard::models {
namespace {

using ET = ElementType;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Shape helpers: a named extent, a fixed one, and the shape arrays.
constexpr Extent dim(std::string_view name, std::int64_t scale = 1, std::int64_t offset = 0) {
  return Extent{name, scale, offset};
}
constexpr Extent fixed(std::int64_t n) { return Extent{std::string_view{}, 1, n}; }
constexpr std::array<Extent, kMaxRank> shape(Extent a) {
  return {a, Extent{}, Extent{}, Extent{}, Extent{}};
}
constexpr std::array<Extent, kMaxRank> shape(Extent a, Extent b) {
  return {a, b, Extent{}, Extent{}, Extent{}};
}
constexpr std::array<Extent, kMaxRank> shape(Extent a, Extent b, Extent c) {
  return {a, b, c, Extent{}, Extent{}};
}
constexpr std::array<Extent, kMaxRank> shape(Extent a, Extent b, Extent c, Extent d, Extent e) {
  return {a, b, c, d, e};
}
constexpr std::array<std::string_view, kMaxRank> axis(std::string_view a) {
  return {a, {}, {}, {}, {}};
}

constexpr RootAttributeSpec kAttributes[] = {
    {"schema", "schema name, \"ringguard.artefact\"", true, 0},
    {"schema_version", "\"major.minor\" of the schema the file follows", true, 0},
    {"generator", "program that wrote the file, e.g. \"ringguard tables\"", true, 0},
    {"generator_version", "its version (the project version, tools/version.hpp)", true, 0},
    {"config_hash",
     "hash of the engine configuration the artefact was made from; the daemon "
     "refuses an artefact whose hash differs from its configuration's",
     true, 0},
    {"solver_settings", "the solver and reduction settings that made the contents, as text", true,
     0},
    {"created_utc", "creation time, UTC, ISO 8601 (not part of the checksum)", false, 0},
    {"checksum_algorithm", "\"crc64-xz\" (artefact_checksum.hpp)", true, 0},
    {"checksum", "root checksum, 16 lower-case hex digits (artefact_checksum.hpp)", false, 0},
};

constexpr DimensionSpec kDimensions[] = {
    {"ring_nodes", DimensionSource::kValue, "/engine/ring_nodes", 0, 0, 12,
     "top-ring nodes round the bore"},
    {"bore_axial_cells", DimensionSource::kLength, "/engine/bore_z_m", 0, 0, 2,
     "bore grid cells along the swept band"},
    {"viscosity_points", DimensionSource::kLength, "/lubricant/viscosity_temperature_K", 0, 0, 2,
     "points of the viscosity table"},
    {"evaporation_points", DimensionSource::kLength, "/lubricant/evaporation_temperature_K", 0, 0,
     2, "points of the vapour-pressure / evaporation tables"},
    {"order", DimensionSource::kValue, "/sapphire/order", 0, 0, 1,
     "state dimension of the sapphire reduced model"},
    {"zone_count", DimensionSource::kValue, "/sapphire/zone_count", 0, 0, 1, "heat-input zones"},
    {"node_count", DimensionSource::kValue, "/sapphire/node_count", 0, 0, 1, "node outputs"},
    {"camera_count", DimensionSource::kValue, "/sapphire/camera_count", 0, 0, 0, "IR-camera zones"},
    {"stress_point_count", DimensionSource::kValue, "/sapphire/stress_point_count", 0, 0, 0,
     "critical stress points (3 stress rows each)"},
    {"ambient_inputs",
     DimensionSource::kFixed,
     {},
     0,
     4,
     4,
     "film inputs: inner bore, outer surface, end z = 0, end z = L"},
    {"surface_node_count", DimensionSource::kLength, "/sapphire/surface_nodes", 0, 0, 1,
     "monitoring-grid nodes"},
    {"wall_pair_count", DimensionSource::kLength, "/sapphire/wall_inner_nodes", 0, 0, 0,
     "through-wall node pairs"},
    {"stress_correction_count", DimensionSource::kLength, "/sapphire/stress_corr_node", 0, 0, 0,
     "stress transform-correction entries (CSR)"},
    {"transform_points", DimensionSource::kLength, "/sapphire/transform_V_K", 0, 0, 2,
     "points of the V(T) table"},
    {"inverse_points", DimensionSource::kLength, "/sapphire/inverse_T_K", 0, 0, 2,
     "points of the T(V) table"},
    {"strength_points", DimensionSource::kLength, "/sapphire/limits/strength_temps_K", 0, 0, 2,
     "points of the tensile-strength table"},
    // ---- since 1.1
    {"up_film_nodes", DimensionSource::kLength, "/ring/upstroke/film_axis", 0, 0, 2,
     "film axis X nodes of the upstroke face (top edge leads)"},
    {"up_supply_nodes", DimensionSource::kLength, "/ring/upstroke/supply_axis", 0, 0, 1,
     "supply axis eta nodes of the upstroke face (top edge leads)"},
    {"up_gas_nodes", DimensionSource::kLength, "/ring/upstroke/gas_axis", 0, 0, 2,
     "gas-share axis G nodes of the upstroke face (top edge leads)"},
    {"up_squeeze_nodes", DimensionSource::kLength, "/ring/upstroke/squeeze_axis", 0, 0, 2,
     "squeeze-share axis S nodes of the upstroke face (top edge leads)"},
    {"down_film_nodes", DimensionSource::kLength, "/ring/downstroke/film_axis", 0, 0, 2,
     "film axis X nodes of the downstroke face (bottom edge leads)"},
    {"down_supply_nodes", DimensionSource::kLength, "/ring/downstroke/supply_axis", 0, 0, 1,
     "supply axis eta nodes of the downstroke face (bottom edge leads)"},
    {"down_gas_nodes", DimensionSource::kLength, "/ring/downstroke/gas_axis", 0, 0, 2,
     "gas-share axis G nodes of the downstroke face (bottom edge leads)"},
    {"down_squeeze_nodes", DimensionSource::kLength, "/ring/downstroke/squeeze_axis", 0, 0, 2,
     "squeeze-share axis S nodes of the downstroke face (bottom edge leads)"},
    {"face_quantities",
     DimensionSource::kFixed,
     {},
     0,
     4,
     4,
     "quantities per face-table node: f_load, f_fric, f_x1, f_q (models::FaceQuantity)"},
    {"axis_count", DimensionSource::kFixed, {}, 0, 4, 4, "axes of a face table"},
    {"asperity_points", DimensionSource::kLength, "/ring/asperity_ln_N_per_m", 0, 0, 2,
     "points of the asperity-load table"},
    {"ring_viscosity_points", DimensionSource::kLength, "/ring/viscosity_ln_Pa_s", 0, 0, 2,
     "points of the ring tables' viscosity table"},
    {"ring_evaporation_points", DimensionSource::kLength, "/ring/evaporation_ln_m_per_s", 0, 0, 2,
     "points of the ring tables' evaporation table"},
    // ---- since 1.2
    {"bore_grid_angles", DimensionSource::kLength, "/sapphire/drive/bore_theta_rad", 0, 0, 1,
     "angles of the bore temperature grid"},
    {"bore_grid_rows", DimensionSource::kLength, "/sapphire/drive/bore_z_m", 0, 0, 1,
     "axial positions of the bore temperature grid"},
};

constexpr DatasetSpec kDatasets[] = {
    // ---- /engine: the geometry the loop needs (models/engine_config.hpp, kinematics.hpp)
    {.path = "/engine/ring_nodes",
     .type = ET::kInt32,
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "top-ring nodes round the bore (numerics.nodes_around; the estimator's 91)",
     .min_value = 12,
     .max_value = 361},
    {.path = "/engine/bore_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "bore diameter",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/engine/stroke_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "nominal stroke, 2 x crank radius (kinematics.hpp)",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/engine/conrod_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "connecting-rod length, pin to pin",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/engine/pin_offset_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "piston-pin offset, sign as in kinematics.hpp"},
    {.path = "/engine/top_ring_tdc_z_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "top edge of the top ring at TDC, down from the deck",
     .min_value = 0},
    {.path = "/engine/ring_axial_width_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "top-ring axial width b",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/engine/bore_phi_rad",
     .shape = shape(dim("ring_nodes")),
     .units = "rad",
     .description = "bore grid / ring node angle from the thrust side, 2 pi i / ring_nodes",
     .min_value = 0,
     .max_value = kTwoPi,
     .is_axis = true,
     .extrapolation = Extrapolation::kPeriodic},
    {.path = "/engine/bore_z_m",
     .shape = shape(dim("bore_axial_cells")),
     .units = "m",
     .description = "bore grid cell centres over the swept band [z_tdc, z_tdc + actual stroke + "
                    "b], z down from the deck (as the cycle solver's bore grid)",
     .min_value = 0,
     .is_axis = true,
     .extrapolation = Extrapolation::kRefuse},

    // ---- /lubricant: tables vs temperature (models/lubricant.hpp, evaporation.hpp)
    {.path = "/lubricant/density_kg_per_m3",
     .shape = shape(fixed(1)),
     .units = "kg/m^3",
     .description = "oil density (temperature-independent, PHYSICS.md)",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/lubricant/viscosity_temperature_K",
     .shape = shape(dim("viscosity_points")),
     .units = "K",
     .description = "viscosity table axis: the viscosity law's validity range",
     .min_value = 0,
     .min_exclusive = true,
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp},
    {.path = "/lubricant/dynamic_viscosity_Pa_s",
     .shape = shape(dim("viscosity_points")),
     .units = "Pa s",
     .description = "dynamic viscosity mu(T) of the configured law (Vogel or Walther)",
     .min_value = 0,
     .min_exclusive = true,
     .axes = axis("/lubricant/viscosity_temperature_K"),
     .uncertainty = "linear interpolation within 0.1 % of the law (0.5 K grid); the law itself: "
                    "Vogel and Walther fits differ by 1-3 % over 20-150 C (lubricant.hpp)"},
    {.path = "/lubricant/evaporation_temperature_K",
     .shape = shape(dim("evaporation_points")),
     .units = "K",
     .description = "evaporation table axis (film = bore temperature)",
     .min_value = 0,
     .min_exclusive = true,
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp},
    {.path = "/lubricant/vapour_pressure_Pa",
     .shape = shape(dim("evaporation_points")),
     .units = "Pa",
     .description = "saturation vapour pressure of the evaporating species (Antoine, "
                    "Clausius-Clapeyron outside its range; lubricant.hpp)",
     .min_value = 0,
     .axes = axis("/lubricant/evaporation_temperature_K"),
     .uncertainty = "linear interpolation within 0.5 % of the law (0.5 K grid); the species is "
                    "a stand-in (squalane for 11-methylnonacosane, PHYSICS.md) and outside "
                    "the Antoine range an extrapolation"},
    {.path = "/lubricant/evaporation_film_rate_m_per_s",
     .shape = shape(dim("evaporation_points")),
     .units = "m/s",
     .description = "film thinning rate m''/rho of eq. (23) at the configured gas side",
     .min_value = 0,
     .axes = axis("/lubricant/evaporation_temperature_K"),
     .uncertainty = "as vapour_pressure_Pa; h_D by the Chilton-Colburn analogy (assumption)"},
    {.path = "/lubricant/mass_transfer_coefficient_m_per_s",
     .shape = shape(fixed(1)),
     .units = "m/s",
     .description = "gas-side mass-transfer coefficient h_D (Chilton-Colburn, evaporation.hpp)",
     .min_value = 0,
     .min_exclusive = true},

    // ---- /sapphire: models::SapphireRomView (sapphire_risk.hpp), from
    //      offline::ThermalRomOnline::view(). State z in K (V - T_ref = basis z).
    {.path = "/sapphire/order",
     .type = ET::kInt32,
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "state dimension",
     .min_value = 1},
    {.path = "/sapphire/zone_count",
     .type = ET::kInt32,
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "heat-input zones",
     .min_value = 1},
    {.path = "/sapphire/node_count",
     .type = ET::kInt32,
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "node outputs",
     .min_value = 1},
    {.path = "/sapphire/camera_count",
     .type = ET::kInt32,
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "IR-camera zones",
     .min_value = 0},
    {.path = "/sapphire/stress_point_count",
     .type = ET::kInt32,
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "critical stress points",
     .min_value = 0},
    {.path = "/sapphire/camera_period_steps",
     .type = ET::kInt32,
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "model steps between the camera frames the Kalman gain was designed for "
                    "(offline::ThermalRom::camera_period_steps; default 4 of 10 ms = 40 ms): "
                    "call correct() at that cadence",
     .min_value = 1},
    {.path = "/sapphire/step_s",
     .shape = shape(fixed(1)),
     .units = "s",
     .description = "step of the discrete model (offline::ThermalRomOptions::step_s, default "
                    "0.01); the real-time loop needs a whole number of its own step",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/sapphire/reference_temp_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "T_ref of the transform V(T)",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/sapphire/transition",
     .rank = 2,
     .shape = shape(dim("order"), dim("order")),
     .units = "1",
     .description = "A_d, order x order, row-major [rows, cols]",
     .memory = MemoryLayout::kColumnMajor},
    {.path = "/sapphire/input",
     .rank = 2,
     .shape = shape(dim("order"), dim("zone_count", 1, 4)),
     .units = "K/(W/m^2); ambient columns 1",
     .description = "B_d, order x (zone_count + 4), row-major; columns: zone fluxes, then "
                    "V(T_inf) - T_ref of the inner, outer, z = 0, z = L films",
     .memory = MemoryLayout::kColumnMajor},
    {.path = "/sapphire/uniform_coords",
     .shape = shape(dim("order")),
     .units = "1",
     .description = "state of the uniform field V - T_ref = 1 K"},
    {.path = "/sapphire/node_output",
     .rank = 2,
     .shape = shape(dim("node_count"), dim("order")),
     .units = "1",
     .description = "node_count x order, row-major: V - T_ref at each node output",
     .memory = MemoryLayout::kColumnMajor},
    {.path = "/sapphire/node_fe_index",
     .type = ET::kInt32,
     .shape = shape(dim("node_count")),
     .units = "1",
     .description = "FE node of each node output",
     .min_value = 0},
    {.path = "/sapphire/surface_nodes",
     .type = ET::kInt32,
     .shape = shape(dim("surface_node_count")),
     .units = "1",
     .description = "monitoring grid (node-output indices)",
     .index_into = "node_count"},
    {.path = "/sapphire/wall_inner_nodes",
     .type = ET::kInt32,
     .shape = shape(dim("wall_pair_count")),
     .units = "1",
     .description = "through-wall pairs, inner node (node-output indices)",
     .index_into = "node_count"},
    {.path = "/sapphire/wall_outer_nodes",
     .type = ET::kInt32,
     .shape = shape(dim("wall_pair_count")),
     .units = "1",
     .description = "through-wall pairs, outer node (node-output indices)",
     .index_into = "node_count"},
    {.path = "/sapphire/camera_output",
     .rank = 2,
     .shape = shape(dim("camera_count"), dim("order")),
     .units = "1",
     .description = "H, camera_count x order, row-major: zone means of V - T_ref",
     .memory = MemoryLayout::kColumnMajor},
    {.path = "/sapphire/kalman_gain",
     .rank = 2,
     .shape = shape(dim("order"), dim("camera_count")),
     .units = "1",
     .description = "steady-state gain K, order x camera_count, row-major (state K per K of "
                    "V-innovation)",
     .memory = MemoryLayout::kColumnMajor},
    {.path = "/sapphire/stress_output",
     .rank = 2,
     .shape = shape(dim("stress_point_count", 3), dim("order")),
     .units = "Pa/K",
     .description = "S, 3 points x order, row-major: (sigma_a, sigma_b, tau_ab) per point",
     .memory = MemoryLayout::kColumnMajor},
    {.path = "/sapphire/stress_offset_Pa",
     .shape = shape(dim("stress_point_count", 3)),
     .units = "Pa",
     .description = "stresses at the uniform field T_ref"},
    {.path = "/sapphire/stress_corr_row_begin",
     .type = ET::kInt32,
     .shape = shape(dim("stress_point_count", 3, 1)),
     .units = "1",
     .description = "CSR row starts of the stress transform correction",
     .min_value = 0,
     .order = ValueOrder::kNonDecreasing},
    {.path = "/sapphire/stress_corr_node",
     .type = ET::kInt32,
     .shape = shape(dim("stress_correction_count")),
     .units = "1",
     .description = "CSR columns: node-output indices",
     .index_into = "node_count"},
    {.path = "/sapphire/stress_corr_Pa_per_K",
     .shape = shape(dim("stress_correction_count")),
     .units = "Pa/K",
     .description = "CSR values: stress per K of (T - V) at the node"},
    {.path = "/sapphire/stress_temperature_node",
     .type = ET::kInt32,
     .shape = shape(dim("stress_point_count")),
     .units = "1",
     .description = "per point the node output whose temperature sets its allowable stress",
     .index_into = "node_count"},
    {.path = "/sapphire/transform_t0_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "V table at T = t0 + i dt: t0"},
    {.path = "/sapphire/transform_dt_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "V table spacing dt",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/sapphire/transform_V_K",
     .shape = shape(dim("transform_points")),
     .units = "K",
     .description = "V(T) on the uniform T grid (linear extrapolation online, flagged)",
     .order = ValueOrder::kStrictlyIncreasing},
    {.path = "/sapphire/inverse_v0_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "T table at V = v0 + i dv: v0"},
    {.path = "/sapphire/inverse_dv_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "T table spacing dv",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/sapphire/inverse_T_K",
     .shape = shape(dim("inverse_points")),
     .units = "K",
     .description = "T(V) on the uniform V grid (linear extrapolation online, flagged)",
     .order = ValueOrder::kStrictlyIncreasing},
    {.path = "/sapphire/ambient_K",
     .shape = shape(dim("ambient_inputs")),
     .units = "K",
     .description = "default film temperatures: inner bore, outer, end z = 0, end z = L",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/sapphire/film_wall_K",
     .shape = shape(dim("ambient_inputs")),
     .units = "K",
     .description = "wall temperature per surface about which the film law is linearised "
                    "(0: the film temperature itself; models::SapphireRomView::film_wall_K)",
     .min_value = 0},
    {.path = "/sapphire/limits/surface_temp_limit_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "surface temperature limit (models::SapphireRiskLimits)",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/sapphire/limits/temp_ratio_base_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "base of the temperature ratio (T - base)/(limit - base)",
     .min_value = 0},
    {.path = "/sapphire/limits/wall_dT_limit_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "through-wall temperature difference limit",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/sapphire/limits/heating_rate_limit_K_per_s",
     .shape = shape(fixed(1)),
     .units = "K/s",
     .description = "heating-rate limit",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/sapphire/limits/heating_rate_window_s",
     .shape = shape(fixed(1)),
     .units = "s",
     .description = "time constant of the heating-rate history",
     .min_value = 0,
     .min_exclusive = true},
    {.path = "/sapphire/limits/safety_factor",
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "allowable stress = strength(T) / safety factor",
     .min_value = 1},
    {.path = "/sapphire/limits/strength_temps_K",
     .shape = shape(dim("strength_points")),
     .units = "K",
     .description = "tensile-strength table axis",
     .min_value = 0,
     .min_exclusive = true,
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp},
    {.path = "/sapphire/limits/strength_Pa",
     .shape = shape(dim("strength_points")),
     .units = "Pa",
     .description = "design tensile strength of sapphire vs temperature",
     .min_value = 0,
     .min_exclusive = true,
     .axes = axis("/sapphire/limits/strength_temps_K"),
     .uncertainty = "design minima (PHYSICS.md: 400 MPa at 20 C, 275 MPa at 500 C); the "
                    "safety factor covers the scatter of a brittle part"},

    // ---- /sapphire/drive (since 1.1): what the loop needs to feed the reduced model's
    //      inputs (offline::BoreZoneLayout of the model, offline/sapphire_model.hpp): the
    //      friction heat per zone as the area mean over the zone's bore patch, the gas
    //      side's axial variation as the last input with the design-point value.
    {.path = "/sapphire/drive/zones_around",
     .type = ET::kInt32,
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "heat-input zone columns round the bore (zone index j * zones_around + c)",
     .min_value = 1,
     .since_minor = 1},
    {.path = "/sapphire/drive/zones_axial",
     .type = ET::kInt32,
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "heat-input zone rows along the bore",
     .min_value = 1,
     .since_minor = 1},
    {.path = "/sapphire/drive/theta_start_rad",
     .shape = shape(fixed(1)),
     .units = "rad",
     .description = "angle of the first zone column boundary from the thrust side (bore phi)",
     .since_minor = 1},
    {.path = "/sapphire/drive/z_min_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "upper edge of the first zone row, mesh z (mesh z = deck z - mesh_z_offset_m)",
     .since_minor = 1},
    {.path = "/sapphire/drive/z_max_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "lower edge of the last zone row, mesh z (> z_min_m)",
     .since_minor = 1},
    {.path = "/sapphire/drive/mesh_z_offset_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "deck z of the mesh z = 0 (sapphire.top_end_z_m)",
     .min_value = 0,
     .since_minor = 1},
    {.path = "/sapphire/drive/pattern_input",
     .type = ET::kInt32,
     .shape = shape(fixed(1)),
     .units = "1",
     .description =
         "1: the last input column is the gas-side pattern input (zone_count = zones_around * "
         "zones_axial + 1); 0: none (zone_count = zones_around * zones_axial)",
     .min_value = 0,
     .max_value = 1,
     .since_minor = 1},
    {.path = "/sapphire/drive/pattern_design_W_per_m2",
     .shape = shape(fixed(1)),
     .units = "W/m^2",
     .description =
         "value of the pattern input at the design point (max |q_gas| of the cycle-averaged gas "
         "side, offline::pattern_scale_W_per_m2; 0 without a pattern)",
     .uncertainty = "the cycle-averaged gas side of offline/thermal_loads.hpp (Woschni); the "
                    "pattern reproduces its axial shape exactly",
     .since_minor = 1},
    {.path = "/sapphire/drive/friction_to_bore_fraction",
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "share of the ring friction power that heats the bore "
                    "(sapphire.friction_to_bore_fraction)",
     .min_value = 0,
     .max_value = 1,
     .since_minor = 1},
    // since 1.2: where the loop reads the bore temperature the ring sees (the film
    // temperature at each node and the bore cells' evaporation temperature): node outputs of
    // the reduced model on the inner bore surface, a full angle x row grid.
    {.path = "/sapphire/drive/bore_theta_rad",
     .shape = shape(dim("bore_grid_angles")),
     .units = "rad",
     .description = "angles of the bore temperature grid from the thrust side, [0, 2 pi); "
                    "periodic (interpolated across 2 pi)",
     .min_value = 0,
     .max_value = kTwoPi,
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp,
     .since_minor = 2},
    {.path = "/sapphire/drive/bore_z_m",
     .shape = shape(dim("bore_grid_rows")),
     .units = "m",
     .description = "axial positions of the bore temperature grid rows, mesh z (deck z - "
                    "mesh_z_offset_m); held at the end rows outside",
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp,
     .since_minor = 2},
    {.path = "/sapphire/drive/bore_node",
     .type = ET::kInt32,
     .rank = 2,
     .shape = shape(dim("bore_grid_rows"), dim("bore_grid_angles")),
     .units = "1",
     .description = "rows x angles, row-major: node output (index into node_output) at each "
                    "grid point",
     .index_into = "node_count",
     .since_minor = 2},

    // ---- /ring (since 1.1): models::RingTablesView (ring_tables.hpp), from
    //      offline::generate_ring_tables; the estimator's ring data below.
    {.path = "/ring/sigma_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "composite roughness sigma the tables were made for",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/width_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "ring axial width b of the tables",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/curvature_per_m",
     .shape = shape(fixed(1)),
     .units = "1/m",
     .description = "alpha = 4 delta_eff / b^2 of the load scales (ring_tables.hpp)",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/below_ring_factor",
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "r = p_bottom / p_top baked into the face tables",
     .min_value = 0,
     .since_minor = 1},
    {.path = "/ring/boundary_friction",
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "mu_b of the asperity friction",
     .min_value = 0,
     .max_value = 1,
     .since_minor = 1},
    {.path = "/ring/regime_share",
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "load share below which a load component is absent (regime)",
     .min_value = 0,
     .max_value = 1,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/upstroke/film_axis",
     .shape = shape(dim("up_film_nodes")),
     .units = "1",
     .description = "upstroke face (top edge leads, ring moving towards the head): X = ln(h/sigma "
                    "- 1); clamped outside (held, "
                    "flagged out of range); h <= sigma carries no hydrodynamic load",
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp,
     .since_minor = 1},
    {.path = "/ring/upstroke/supply_axis",
     .shape = shape(dim("up_supply_nodes")),
     .units = "1",
     .description = "upstroke face: eta = (psi - psi_det)/(1 - psi_det), psi = U h_bar / q_fl; "
                    "covers [0, 1] (psi >= 1 flooded, psi < psi_det detached: exact, not "
                    "extrapolated)",
     .min_value = 0,
     .max_value = 1,
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp,
     .since_minor = 1},
    {.path = "/ring/upstroke/gas_axis",
     .shape = shape(dim("up_gas_nodes")),
     .units = "1",
     .description = "upstroke face: G = g/N, gas share of the source, nodes (k/K)^3; covers [0, 1]",
     .min_value = 0,
     .max_value = 1,
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp,
     .since_minor = 1},
    {.path = "/ring/upstroke/squeeze_axis",
     .shape = shape(dim("up_squeeze_nodes")),
     .units = "1",
     .description = "upstroke face: S = (c/N)/(1 - G), signed squeeze share, nodes +-(j/J)^3; "
                    "covers [-1, 1]",
     .min_value = -1,
     .max_value = 1,
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp,
     .since_minor = 1},
    {.path = "/ring/upstroke/axis_uniform",
     .type = ET::kUInt8,
     .shape = shape(dim("axis_count")),
     .units = "1",
     .description = "per axis (film, supply, gas, squeeze) 1 when its nodes are equally spaced "
                    "(O(1) lookup by division), else 0 (bisection); the loader checks it",
     .min_value = 0,
     .max_value = 1,
     .since_minor = 1},
    {.path = "/ring/upstroke/values",
     .type = ET::kFloat32,
     .rank = 5,
     .shape = shape(dim("up_film_nodes"), dim("up_supply_nodes"), dim("up_gas_nodes"),
                    dim("up_squeeze_nodes"), dim("face_quantities")),
     .units = "1",
     .description = "upstroke face table, C order [X, eta, G, S, q]: q = f_load = F_h/N, "
                    "f_fric = F_visc/N, f_x1 = x1/b, f_q = film_left a/(N h) (ring_tables.hpp)",
     .axes = {"/ring/upstroke/film_axis",
              "/ring/upstroke/supply_axis",
              "/ring/upstroke/gas_axis",
              "/ring/upstroke/squeeze_axis",
              {}},
     .uncertainty =
         "multilinear interpolation between section solves: off-grid film p95 2.4 %, starved "
         "friction 2 %, film at firing TDC 0.3 % on the default grid "
         "(offline/ring_tables.hpp RingTableGrid); float32 storage 6e-8 relative",
     .since_minor = 1},
    {.path = "/ring/upstroke/flooded_inlet",
     .rank = 3,
     .shape = shape(dim("up_film_nodes"), dim("up_gas_nodes"), dim("up_squeeze_nodes")),
     .units = "1",
     .description =
         "upstroke face: f_in = mu q_fl/(N h), the flooded inlet flux, C order [X, G, S]",
     .axes = {"/ring/upstroke/film_axis",
              "/ring/upstroke/gas_axis",
              "/ring/upstroke/squeeze_axis",
              {},
              {}},
     .uncertainty = "as the face values (interpolation between section solves)",
     .since_minor = 1},
    {.path = "/ring/upstroke/detach_psi",
     .rank = 3,
     .shape = shape(dim("up_film_nodes"), dim("up_gas_nodes"), dim("up_squeeze_nodes")),
     .units = "1",
     .description = "upstroke face: psi_det = min q(x1)/q_fl, below it no attached film, C order "
                    "[X, G, S]",
     .min_value = 0,
     .max_value = 1,
     .axes = {"/ring/upstroke/film_axis",
              "/ring/upstroke/gas_axis",
              "/ring/upstroke/squeeze_axis",
              {},
              {}},
     .uncertainty = "minimum by 48 samples + golden section (offline/ring_tables.cpp)",
     .since_minor = 1},
    {.path = "/ring/downstroke/film_axis",
     .shape = shape(dim("down_film_nodes")),
     .units = "1",
     .description = "downstroke face (bottom edge leads, ring moving towards the crankcase): X = "
                    "ln(h/sigma - 1); clamped outside (held, "
                    "flagged out of range); h <= sigma carries no hydrodynamic load",
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp,
     .since_minor = 1},
    {.path = "/ring/downstroke/supply_axis",
     .shape = shape(dim("down_supply_nodes")),
     .units = "1",
     .description = "downstroke face: eta = (psi - psi_det)/(1 - psi_det), psi = U h_bar / q_fl; "
                    "covers [0, 1] (psi >= 1 flooded, psi < psi_det detached: exact, not "
                    "extrapolated); one node (1): the downstroke is always flooded",
     .min_value = 0,
     .max_value = 1,
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp,
     .since_minor = 1},
    {.path = "/ring/downstroke/gas_axis",
     .shape = shape(dim("down_gas_nodes")),
     .units = "1",
     .description =
         "downstroke face: G = g/N, gas share of the source, nodes (k/K)^3; covers [0, 1]",
     .min_value = 0,
     .max_value = 1,
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp,
     .since_minor = 1},
    {.path = "/ring/downstroke/squeeze_axis",
     .shape = shape(dim("down_squeeze_nodes")),
     .units = "1",
     .description = "downstroke face: S = (c/N)/(1 - G), signed squeeze share, nodes +-(j/J)^3; "
                    "covers [-1, 1]",
     .min_value = -1,
     .max_value = 1,
     .is_axis = true,
     .extrapolation = Extrapolation::kClamp,
     .since_minor = 1},
    {.path = "/ring/downstroke/axis_uniform",
     .type = ET::kUInt8,
     .shape = shape(dim("axis_count")),
     .units = "1",
     .description = "per axis (film, supply, gas, squeeze) 1 when its nodes are equally spaced "
                    "(O(1) lookup by division), else 0 (bisection); the loader checks it",
     .min_value = 0,
     .max_value = 1,
     .since_minor = 1},
    {.path = "/ring/downstroke/values",
     .type = ET::kFloat32,
     .rank = 5,
     .shape = shape(dim("down_film_nodes"), dim("down_supply_nodes"), dim("down_gas_nodes"),
                    dim("down_squeeze_nodes"), dim("face_quantities")),
     .units = "1",
     .description = "downstroke face table, C order [X, eta, G, S, q]: q = f_load = F_h/N, "
                    "f_fric = F_visc/N, f_x1 = x1/b, f_q = film_left a/(N h) (ring_tables.hpp)",
     .axes = {"/ring/downstroke/film_axis",
              "/ring/downstroke/supply_axis",
              "/ring/downstroke/gas_axis",
              "/ring/downstroke/squeeze_axis",
              {}},
     .uncertainty =
         "multilinear interpolation between section solves: off-grid film p95 2.4 %, starved "
         "friction 2 %, film at firing TDC 0.3 % on the default grid "
         "(offline/ring_tables.hpp RingTableGrid); float32 storage 6e-8 relative",
     .since_minor = 1},
    {.path = "/ring/downstroke/flooded_inlet",
     .rank = 3,
     .shape = shape(dim("down_film_nodes"), dim("down_gas_nodes"), dim("down_squeeze_nodes")),
     .units = "1",
     .description =
         "downstroke face: f_in = mu q_fl/(N h), the flooded inlet flux, C order [X, G, S]",
     .axes = {"/ring/downstroke/film_axis",
              "/ring/downstroke/gas_axis",
              "/ring/downstroke/squeeze_axis",
              {},
              {}},
     .uncertainty = "as the face values (interpolation between section solves)",
     .since_minor = 1},
    {.path = "/ring/downstroke/detach_psi",
     .rank = 3,
     .shape = shape(dim("down_film_nodes"), dim("down_gas_nodes"), dim("down_squeeze_nodes")),
     .units = "1",
     .description = "downstroke face: psi_det = min q(x1)/q_fl, below it no attached film, C order "
                    "[X, G, S]",
     .min_value = 0,
     .max_value = 1,
     .axes = {"/ring/downstroke/film_axis",
              "/ring/downstroke/gas_axis",
              "/ring/downstroke/squeeze_axis",
              {},
              {}},
     .uncertainty = "minimum by 48 samples + golden section (offline/ring_tables.cpp)",
     .since_minor = 1},
    {.path = "/ring/asperity_lambda0",
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "lambda = h/sigma of the first asperity-table point",
     .since_minor = 1},
    {.path = "/ring/asperity_dlambda",
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "asperity-table spacing in lambda",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/asperity_ln_N_per_m",
     .shape = shape(dim("asperity_points")),
     .units = "ln(N/m)",
     .description =
         "Greenwood-Tripp asperity load ln F_a (eqs. 11, 14) against lambda = h/sigma; below "
         "lambda0 continued with the first slope, beyond the table 0; uniform grid x0 + i dx",
     .uncertainty = "the section solver's own quadrature; ln-linear interpolation",
     .since_minor = 1},
    {.path = "/ring/viscosity_T0_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "temperature of the first viscosity-table point",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/viscosity_dT_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "viscosity-table spacing",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/viscosity_ln_Pa_s",
     .shape = shape(dim("ring_viscosity_points")),
     .units = "ln(Pa s)",
     .description = "ln mu(T) of the configured law; held at the end values outside (flagged); "
                    "uniform grid x0 + i dx",
     .uncertainty =
         "ln-linear interpolation on the grid; the law: Vogel and Walther differ by 1-3 %",
     .since_minor = 1},
    {.path = "/ring/evaporation_T0_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "temperature of the first evaporation-table point",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/evaporation_dT_K",
     .shape = shape(fixed(1)),
     .units = "K",
     .description = "evaporation-table spacing",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/evaporation_ln_m_per_s",
     .shape = shape(dim("ring_evaporation_points")),
     .units = "ln(m/s)",
     .description = "ln of the film evaporation rate m''/rho (eq. 23) at the configured gas side; "
                    "held at the end values outside (flagged); uniform grid x0 + i dx",
     .uncertainty = "as /lubricant/evaporation_film_rate_m_per_s",
     .since_minor = 1},

    // ---- /ring/estimator (since 1.1): models::RingEstimatorDataView (ring_estimator.hpp),
    //      from offline::make_ring_estimator_data; the rest of its geometry is /engine.
    {.path = "/ring/estimator/compliance_m_per_N_per_m",
     .rank = 2,
     .shape = shape(dim("ring_nodes"), dim("ring_nodes")),
     .units = "m/(N/m)",
     .description = "ring bending compliance C, N x N row-major (rigid modes projected out; "
                    "the ring FE of offline/ring_fe.hpp as the cycle solve uses it)",
     .uncertainty = "the ring FE's discretisation (curved beam, one element per node pair)",
     .since_minor = 1},
    {.path = "/ring/estimator/dry_fit_clearance_m",
     .shape = shape(dim("ring_nodes")),
     .units = "m",
     .description = "ring in the bore at top-ring reversal, no oil: clearance per node",
     .since_minor = 1},
    {.path = "/ring/estimator/distortion_m",
     .rank = 2,
     .shape = shape(dim("ring_nodes"), dim("bore_axial_cells")),
     .units = "m",
     .description = "bore distortion d(phi_i, z_k) at the bore cell centres, N x M row-major; "
                    "absent: a round bore",
     .required = false,
     .since_minor = 1},
    {.path = "/ring/estimator/elastic_pressure_Pa",
     .shape = shape(fixed(1)),
     .units = "Pa",
     .description = "p_e of the ring tension (eq. 16)",
     .min_value = 0,
     .since_minor = 1},
    {.path = "/ring/estimator/ambient_pressure_Pa",
     .shape = shape(fixed(1)),
     .units = "Pa",
     .description = "crankcase reference pressure, absolute",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/estimator/bore_z_top_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "top of the swept band (the bore film grid), z down from the deck",
     .min_value = 0,
     .since_minor = 1},
    {.path = "/ring/estimator/bore_z_bottom_m",
     .shape = shape(fixed(1)),
     .units = "m",
     .description = "bottom of the swept band, z down from the deck (> bore_z_top_m)",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/estimator/ring_wear_coefficient",
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "Archard k of the ring face (eq. 1)",
     .min_value = 0,
     .uncertainty = "calibration input (PHYSICS.md): only k/H matters",
     .since_minor = 1},
    {.path = "/ring/estimator/ring_hardness_Pa",
     .shape = shape(fixed(1)),
     .units = "Pa",
     .description = "hardness H of the ring face (eq. 1)",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
    {.path = "/ring/estimator/bore_wear_coefficient",
     .shape = shape(fixed(1)),
     .units = "1",
     .description = "Archard k of the bore (eq. 1)",
     .min_value = 0,
     .uncertainty = "calibration input (PHYSICS.md): only k/H matters",
     .since_minor = 1},
    {.path = "/ring/estimator/bore_hardness_Pa",
     .shape = shape(fixed(1)),
     .units = "Pa",
     .description = "hardness H of the bore (eq. 1)",
     .min_value = 0,
     .min_exclusive = true,
     .since_minor = 1},
};

constexpr ArtefactSchema kSchema{kArtefactSchemaName,
                                 {kArtefactSchemaMajor, kArtefactSchemaMinor},
                                 kAttributes,
                                 kDimensions,
                                 kDatasets};

// A number for a message. models/ may not use <cstdio> or <charconv>: integers exactly,
// others from std::to_string (fixed, 6 decimals) with trailing zeros trimmed, or as
// mantissa·10^e outside [1e-3, 1e9).
std::string trim_zeros(std::string s) {
  if (s.find('.') == std::string::npos) return s;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == std::trunc(v) && std::abs(v) < 1e15) {
    return std::to_string(static_cast<long long>(v));
  }
  if (std::abs(v) < 1e-3 || std::abs(v) >= 1e9) {
    const int e = static_cast<int>(std::floor(std::log10(std::abs(v))));
    return trim_zeros(std::to_string(v / std::pow(10.0, e))) + "e" + std::to_string(e);
  }
  return trim_zeros(std::to_string(v));
}

// Multi-index "[i, j]" of flat index k in C order.
std::string index_text(std::span<const std::uint64_t> dims, std::uint64_t k) {
  if (dims.size() <= 1) {
    // Appended, not "[" + …: GCC 12 at -O3 warns falsely (-Wrestrict, bug 105329) on that.
    std::string out("[");
    out.append(std::to_string(k));
    out.push_back(']');
    return out;
  }
  std::vector<std::uint64_t> idx(dims.size());
  for (std::size_t a = dims.size(); a-- > 0;) {
    idx[a] = dims[a] == 0 ? 0 : k % dims[a];
    k = dims[a] == 0 ? 0 : k / dims[a];
  }
  return format_dims(idx);
}

const NamedDataset* lookup(std::span<const NamedDataset> sets, std::string_view path) {
  for (const auto& d : sets) {
    if (d.path == path) return &d;
  }
  return nullptr;
}

double element(const DatasetValues& v, std::size_t k) {
  switch (v.type) {
    case ET::kFloat64:
      return v.f64[k];
    case ET::kInt32:
      return v.i32[k];
    case ET::kUInt8:
      return v.u8[k];
    case ET::kFloat32:
      return v.f32[k];
  }
  return 0.0;
}

std::string range_text(const DatasetSpec& s) {
  return std::string(s.min_exclusive ? "(" : "[") + num(s.min_value) + ", " + num(s.max_value) +
         "]";
}

SchemaFinding fault(SchemaFault f, std::string_view path, const std::string& msg) {
  return {f, std::string(path), std::string(path) + ": " + msg};
}

bool expected(const DatasetSpec& s, int file_minor) { return s.since_minor <= file_minor; }

}  // namespace

bool parse_schema_version(std::string_view text, SchemaVersion& out) noexcept {
  const auto dot = text.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 >= text.size()) return false;
  const auto parse = [](std::string_view t, int& v) {
    if (t.empty() || t.size() > 6) return false;
    int x = 0;
    for (const char c : t) {
      if (c < '0' || c > '9') return false;
      x = 10 * x + (c - '0');
    }
    v = x;
    return true;
  };
  int ma = 0, mi = 0;
  if (!parse(text.substr(0, dot), ma) || !parse(text.substr(dot + 1), mi)) return false;
  out = {ma, mi};
  return true;
}

std::string to_string(SchemaVersion v) {
  return std::to_string(v.major) + "." + std::to_string(v.minor);
}

const char* to_string(ElementType t) noexcept {
  switch (t) {
    case ET::kFloat64:
      return "float64";
    case ET::kInt32:
      return "int32";
    case ET::kUInt8:
      return "uint8";
    case ET::kFloat32:
      return "float32";
  }
  return "?";
}

std::size_t element_size(ElementType t) noexcept {
  switch (t) {
    case ET::kFloat64:
      return 8;
    case ET::kInt32:
      return 4;
    case ET::kUInt8:
      return 1;
    case ET::kFloat32:
      return 4;
  }
  return 0;
}

const char* to_string(Extrapolation e) noexcept {
  switch (e) {
    case Extrapolation::kClamp:
      return "clamp";
    case Extrapolation::kLinear:
      return "linear";
    case Extrapolation::kRefuse:
      return "refuse";
    case Extrapolation::kPeriodic:
      return "periodic";
  }
  return "?";
}

const char* to_string(SchemaFault f) noexcept {
  switch (f) {
    case SchemaFault::kNone:
      return "none";
    case SchemaFault::kMissingDataset:
      return "missing_dataset";
    case SchemaFault::kUnknownDataset:
      return "unknown_dataset";
    case SchemaFault::kWrongType:
      return "wrong_type";
    case SchemaFault::kWrongShape:
      return "wrong_shape";
    case SchemaFault::kWrongUnits:
      return "wrong_units";
    case SchemaFault::kNonFinite:
      return "non_finite";
    case SchemaFault::kOutOfRange:
      return "out_of_range";
    case SchemaFault::kNonMonotonic:
      return "non_monotonic";
  }
  return "?";
}

const ArtefactSchema& artefact_schema() noexcept { return kSchema; }

const DatasetSpec* find_dataset(const ArtefactSchema& s, std::string_view path) noexcept {
  for (const auto& d : s.datasets) {
    if (d.path == path) return &d;
  }
  return nullptr;
}

const DimensionSpec* find_dimension(const ArtefactSchema& s, std::string_view name) noexcept {
  for (const auto& d : s.dimensions) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

int required_minor(const ArtefactSchema& s) noexcept {
  int m = 0;
  for (const auto& d : s.datasets) {
    if (d.required) m = std::max(m, d.since_minor);
  }
  for (const auto& a : s.attributes) m = std::max(m, a.since_minor);
  return m;
}

std::uint64_t DatasetValues::count() const noexcept {
  std::uint64_t n = 1;
  for (const auto d : dims) n *= d;
  return n;
}

std::size_t DatasetValues::size() const noexcept {
  switch (type) {
    case ET::kFloat64:
      return f64.size();
    case ET::kInt32:
      return i32.size();
    case ET::kUInt8:
      return u8.size();
    case ET::kFloat32:
      return f32.size();
  }
  return 0;
}

std::string format_dims(std::span<const std::uint64_t> dims) {
  std::string s = "[";
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(dims[i]);
  }
  return s + "]";
}

SchemaFinding check_datasets(const ArtefactSchema& schema, int file_minor,
                             std::span<const NamedDataset> datasets, bool refuse_unknown,
                             std::vector<ResolvedDimension>* resolved) {
  // 0. (writer) nothing outside the schema, nothing twice.
  for (std::size_t i = 0; i < datasets.size(); ++i) {
    if (refuse_unknown && find_dataset(schema, datasets[i].path) == nullptr) {
      return fault(
          SchemaFault::kUnknownDataset, datasets[i].path,
          "not defined by schema " + std::string(schema.name) + " " + to_string(schema.version));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (datasets[j].path == datasets[i].path) {
        return fault(SchemaFault::kUnknownDataset, datasets[i].path, "given twice");
      }
    }
  }
  // 1. presence.
  for (const auto& s : schema.datasets) {
    if (s.required && expected(s, file_minor) && lookup(datasets, s.path) == nullptr) {
      return fault(SchemaFault::kMissingDataset, s.path,
                   "required dataset missing (schema " + to_string(schema.version) + ", since " +
                       std::to_string(schema.version.major) + "." + std::to_string(s.since_minor) +
                       ": " + std::string(s.description) + ")");
    }
  }
  // 2. element type, and a span that holds what the dims say.
  for (const auto& s : schema.datasets) {
    const NamedDataset* d = lookup(datasets, s.path);
    if (d == nullptr) continue;
    if (d->values.type != s.type) {
      return fault(SchemaFault::kWrongType, s.path,
                   std::string("element type ") + to_string(d->values.type) + ", expected " +
                       to_string(s.type));
    }
    if (d->values.size() != d->values.count()) {
      return fault(
          SchemaFault::kWrongShape, s.path,
          std::to_string(d->values.size()) + " values for dims " + format_dims(d->values.dims));
    }
  }
  // 3. dimensions, then shapes.
  std::vector<ResolvedDimension> dims;
  for (const auto& dm : schema.dimensions) {
    ResolvedDimension r{dm.name, -1};
    if (dm.source == DimensionSource::kFixed) {
      r.size = dm.fixed;
    } else {
      const NamedDataset* d = lookup(datasets, dm.dataset);
      if (d != nullptr) {
        const auto& v = d->values;
        if (dm.source == DimensionSource::kValue) {
          if (v.type != ET::kInt32 || v.dims.size() != 1 || v.dims[0] != 1) {
            return fault(SchemaFault::kWrongShape, dm.dataset,
                         "gives dimension " + std::string(dm.name) +
                             ": expected int32 [1], found " + to_string(v.type) + " " +
                             format_dims(v.dims));
          }
          r.size = v.i32[0];
        } else {
          if (v.dims.size() <= static_cast<std::size_t>(dm.axis)) {
            return fault(SchemaFault::kWrongShape, dm.dataset,
                         "gives dimension " + std::string(dm.name) + " by its axis " +
                             std::to_string(dm.axis) + ", found rank " +
                             std::to_string(v.dims.size()));
          }
          r.size = static_cast<std::int64_t>(v.dims[static_cast<std::size_t>(dm.axis)]);
        }
        if (r.size < dm.min_size) {
          return fault(SchemaFault::kOutOfRange, dm.dataset,
                       "dimension " + std::string(dm.name) + " = " + std::to_string(r.size) +
                           ", accepted >= " + std::to_string(dm.min_size));
        }
      }
    }
    dims.push_back(r);
  }
  const auto size_of = [&](std::string_view name) -> std::int64_t {
    for (const auto& r : dims) {
      if (r.name == name) return r.size;
    }
    return -2;  // not a schema dimension: a schema bug, reported below
  };
  for (const auto& s : schema.datasets) {
    const NamedDataset* d = lookup(datasets, s.path);
    if (d == nullptr) continue;
    std::vector<std::uint64_t> want;
    std::string rule;
    for (int a = 0; a < s.rank; ++a) {
      const Extent& e = s.shape[static_cast<std::size_t>(a)];
      std::int64_t n = e.offset;
      std::string term = std::to_string(e.offset);
      if (!e.dimension.empty()) {
        const std::int64_t m = size_of(e.dimension);
        if (m < 0) {
          return fault(SchemaFault::kWrongShape, s.path,
                       "dimension " + std::string(e.dimension) +
                           (m == -2 ? " is not defined by the schema"
                                    : " is unbound (its source dataset is absent)"));
        }
        n += e.scale * m;
        term = (e.scale != 1 ? std::to_string(e.scale) + " " : std::string()) +
               std::string(e.dimension) +
               (e.offset != 0 ? " + " + std::to_string(e.offset) : std::string());
      }
      want.push_back(static_cast<std::uint64_t>(n));
      rule += (a > 0 ? " x " : "") + term;
    }
    if (d->values.dims != want) {
      return fault(SchemaFault::kWrongShape, s.path,
                   "expected shape " + format_dims(want) + " (" + rule + "), found " +
                       format_dims(d->values.dims));
    }
  }
  // 4. units.
  for (const auto& s : schema.datasets) {
    const NamedDataset* d = lookup(datasets, s.path);
    if (d != nullptr && d->values.units != s.units) {
      return fault(SchemaFault::kWrongUnits, s.path,
                   "units \"" + d->values.units + "\", expected \"" + std::string(s.units) + "\"");
    }
  }
  // 5. values, per dataset: finite, range, indices, ordering.
  for (const auto& s : schema.datasets) {
    const NamedDataset* d = lookup(datasets, s.path);
    if (d == nullptr) continue;
    const DatasetValues& v = d->values;
    const std::size_t n = v.size();
    if (v.type == ET::kFloat64 || v.type == ET::kFloat32) {
      for (std::size_t k = 0; k < n; ++k) {
        const double x = element(v, k);
        if (!std::isfinite(x)) {
          return fault(SchemaFault::kNonFinite, s.path,
                       "non-finite value " + num(x) + " at index " + index_text(v.dims, k));
        }
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      const double x = element(v, k);
      const bool low = s.min_exclusive ? !(x > s.min_value) : !(x >= s.min_value);
      if (low || !(x <= s.max_value)) {
        return fault(SchemaFault::kOutOfRange, s.path,
                     "value " + num(x) + " at index " + index_text(v.dims, k) + " outside " +
                         range_text(s) + " " + std::string(s.units));
      }
    }
    if (!s.index_into.empty()) {
      const std::int64_t m = size_of(s.index_into);
      for (std::size_t k = 0; k < n; ++k) {
        const double x = element(v, k);
        if (x < 0 || x >= static_cast<double>(m)) {
          return fault(SchemaFault::kOutOfRange, s.path,
                       "index " + num(x) + " at " + index_text(v.dims, k) + " outside [0, " +
                           std::string(s.index_into) + " = " + std::to_string(m) + ")");
        }
      }
    }
    const ValueOrder order = s.is_axis ? ValueOrder::kStrictlyIncreasing : s.order;
    if (order != ValueOrder::kAny) {
      for (std::size_t k = 1; k < n; ++k) {
        const double a = element(v, k - 1), b = element(v, k);
        const bool ok = order == ValueOrder::kStrictlyIncreasing ? b > a : b >= a;
        if (!ok) {
          return fault(SchemaFault::kNonMonotonic, s.path,
                       std::string(s.is_axis ? "axis" : "values") + " not " +
                           (order == ValueOrder::kStrictlyIncreasing ? "strictly increasing"
                                                                     : "non-decreasing") +
                           " at index " + std::to_string(k) + ": [" + std::to_string(k - 1) +
                           "] = " + num(a) + ", [" + std::to_string(k) + "] = " + num(b));
        }
      }
    }
  }
  if (resolved != nullptr) *resolved = std::move(dims);
  return {};
}

}  // namespace ringguard::models
