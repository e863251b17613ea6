// What a cycle solve reports: the summary figures (cycle minimum film and where, friction
// power, regime fractions, wear per cycle, timings) and the HDF5 result file.
//
// HDF5 layout (schema "ringguard.cycle/1"; every dataset has a "units" attribute, "1" for
// dimensionless, and a "description"; S steps of the last cycle, N ring nodes, M bore axial
// cells, C cycles run):
//   /                     attributes schema, program, program_version, config_name,
//                         config_hash, config_file, and the summary figures
//   /step/crank_deg [S], time_s, speed_rpm, ring_velocity_m_per_s, ring_z_m,
//         p_cylinder_Pa, p_back_Pa, p_below_Pa, converged (uint8), iterations (int32)
//   /node/phi_rad [N]
//   /film/h_min_m [S×N], load_hydro_N_per_m, load_asperity_N_per_m, friction_N_per_m,
//         x1_over_b, supply_m, film_left_m, regime (uint8, ring_section.hpp codes 1–5),
//         status (uint8, SectionStatus codes)
//   /bore/phi_rad [N], z_m [M], temperature_K [N×M], wear_m [N×M],
//         film_after_intake_m [N×M], film_after_power_m [N×M],
//         film_at_trr_m [S×N] (film on the cell at top-ring reversal, vs crank angle)
//   /ring/compliance_m_per_N_per_m [N×N], dry_fit_clearance_m [N], wear_m [N]
//   /mass_balance/deposited_m3 [C], evaporated_m3, picked_up_m3, stored_change_m3,
//         residual_rel
// Offline only (allocates, throws std::runtime_error naming the file on HDF5 errors).
#pragma once

#include <array>
#include <string>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/offline/cycle.hpp"

namespace ringguard::offline {

struct CycleSummary {
  double min_film_m{0};             ///< smallest h_min over converged steps × nodes (last
                                    ///< cycle; over all steps when none converged)
  double min_film_crank_deg{0};     ///< where: crank angle …
  double min_film_phi_deg{0};       ///< … and ring node angle from the thrust side
  bool min_film_uniform{false};     ///< the film at that step is the same round the ring
                                    ///< (spread ≤ 1e-6 relative): the angle means nothing
  double mean_friction_power_W{0};  ///< cycle mean of Σ_i |F_f,i · v| · 2πR/N (whole ring)
  double peak_friction_power_W{0};
  std::array<double, 5> regime_fraction{};  ///< share of step × node samples in regimes 1–5
  double bore_wear_max_m{0};                ///< deepest bore wear of the cycle (m)
  double bore_wear_volume_m3{0};            ///< bore wear volume per cycle
  double ring_wear_max_m{0};                ///< deepest ring face wear per cycle
  double mass_residual_rel{0};              ///< last cycle's mass-balance residual
};

[[nodiscard]] CycleSummary summarize(const CycleResult& r, const models::EngineConfig& cfg);

struct CycleFileInfo {
  std::string program_version;
  std::string config_hash;
  std::string config_file;
};

/// Writes the result file (layout above) to `path`, truncating it.
void write_cycle_h5(const std::string& path, const CycleResult& r, const models::EngineConfig& cfg,
                    const CycleFileInfo& info);

}  // namespace ringguard::offline
