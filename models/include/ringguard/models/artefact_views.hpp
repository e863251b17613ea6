// Const views over a loaded artefact's /engine and /lubricant groups (artefact_schema.hpp)
// for the real-time code, and the table lookup that honours an axis's extrapolation policy.
// The sapphire group is viewed as models::SapphireRomView (sapphire_risk.hpp). The memory
// belongs to the loader (rt/artefact.hpp) and must outlive the views.
//
// Lookups are noexcept and allocate nothing.
#pragma once

#include <span>

#include "ringguard/models/artefact_schema.hpp"
#include "ringguard/models/kinematics.hpp"

namespace ringguard::models {

/// A table value and whether the query was inside the axis range.
struct TableLookup {
  double value{0.0};     ///< the interpolated value; NaN for kRefuse outside, a NaN query,
                         ///< or a table with fewer than 2 points / sizes that differ
  bool in_range{false};  ///< x[0] ≤ xq ≤ x[n−1] (always true for kPeriodic and finite xq)
};

/// y(xq) on the strictly increasing axis x, linear between points, outside by `policy`:
/// kClamp the end value, kLinear the end interval's line, kRefuse NaN, kPeriodic wraps xq
/// into [x[0], x[0] + 2π) and interpolates across the seam from x[n−1] to x[0] + 2π.
/// Bisection: O(log n).
[[nodiscard]] TableLookup interpolate(std::span<const double> x, std::span<const double> y,
                                      double xq, Extrapolation policy) noexcept;

/// /engine: geometry and the bore grid.
struct EngineArtefactView {
  double bore_m{0.0};
  double stroke_m{0.0};  ///< nominal, 2 × crank radius
  double conrod_m{0.0};
  double pin_offset_m{0.0};
  double top_ring_tdc_z_m{0.0};  ///< ring top edge at TDC, down from the deck
  double ring_axial_width_m{0.0};
  int ring_nodes{0};                     ///< N (91 in the optical engine)
  std::span<const double> bore_phi_rad;  ///< N node angles from the thrust side (periodic)
  std::span<const double> bore_z_m;      ///< bore grid cell centres (refuse outside)

  /// The slider crank of kinematics.hpp.
  [[nodiscard]] CrankGeometry crank() const noexcept {
    return {0.5 * stroke_m, conrod_m, pin_offset_m};
  }
};

/// /lubricant: viscosity and evaporation tables vs temperature.
struct LubricantArtefactView {
  double density_kg_per_m3{0.0};
  double mass_transfer_coefficient_m_per_s{0.0};  ///< h_D
  std::span<const double> viscosity_temperature_K;
  std::span<const double> dynamic_viscosity_Pa_s;
  Extrapolation viscosity_extrapolation{Extrapolation::kClamp};  ///< from the schema
  std::span<const double> evaporation_temperature_K;
  std::span<const double> vapour_pressure_Pa;
  std::span<const double> evaporation_film_rate_m_per_s;
  Extrapolation evaporation_extrapolation{Extrapolation::kClamp};  ///< from the schema

  /// μ(T) (Pa·s).
  [[nodiscard]] TableLookup viscosity_Pa_s(double temp_K) const noexcept {
    return interpolate(viscosity_temperature_K, dynamic_viscosity_Pa_s, temp_K,
                       viscosity_extrapolation);
  }
  /// Film thinning rate by evaporation (m/s) at film temperature T, eq. (23).
  [[nodiscard]] TableLookup film_rate_m_per_s(double temp_K) const noexcept {
    return interpolate(evaporation_temperature_K, evaporation_film_rate_m_per_s, temp_K,
                       evaporation_extrapolation);
  }
};

/// /sapphire/drive (schema 1.1): how the loop feeds models::SapphireRiskModel's zone inputs
/// (offline::BoreZoneLayout of the model it was built with). Zone index j·zones_around + c
/// of the bore patch θ ∈ [θ0 + c·2π/zones_around, …), mesh z ∈ [z_min + j·Δ, …), Δ =
/// (z_max − z_min)/zones_axial, the last row closed at z_max; mesh z = deck z −
/// mesh_z_offset_m. With pattern_input the last input (index zones_around·zones_axial) is
/// the gas side's axial pattern, pattern_design_W_per_m2 at the design point.
struct SapphireDriveView {
  int zones_around{0};
  int zones_axial{0};
  double theta_start_rad{0.0};
  double z_min_m{0.0};  ///< mesh z
  double z_max_m{0.0};  ///< mesh z, > z_min_m
  double mesh_z_offset_m{0.0};
  bool pattern_input{false};
  double pattern_design_W_per_m2{0.0};
  double friction_to_bore_fraction{0.0};  ///< share of the ring friction power into the bore
  /// The bore temperature grid (since 1.2): angles (rad, increasing in [0, 2π)), rows (mesh
  /// z, m, increasing) and the node output at each point, [row·angles + angle].
  std::span<const double> bore_theta_rad;
  std::span<const double> bore_z_m;
  std::span<const int> bore_node;

  /// Inputs of the model: zones_around·zones_axial (+ 1 with the pattern).
  [[nodiscard]] int input_count() const noexcept {
    return zones_around * zones_axial + (pattern_input ? 1 : 0);
  }
  /// Zone of the bore point at angle φ (rad, any finite value: wrapped) and deck z (m);
  /// −1 outside the zones' z range or for non-finite inputs. No allocation.
  [[nodiscard]] int zone_of(double phi_rad, double deck_z_m) const noexcept;
};

}  // namespace ringguard::models
