// Thermal loads on the sapphire cylinder (the "sapphire thermal risk" issue): what the
// hollow-cylinder FE (thermal_fe.hpp) needs on its surfaces from the engine — the gas-side heat
// transfer of the motored cylinder, the top ring's friction heat (from a cycle solve,
// cycle.hpp) — and the outer and end conditions of the [sapphire] configuration.
//
// Gas side. The instantaneous coefficient h(θ) of the motored cylinder, in W/(m²·K), by one of
//   Hohenberg (1979, SAE 790825):    h = 130 V^−0.06 p^0.8 T^−0.4 (c_m + 1.4)^0.8,
//       V the instantaneous cylinder volume in m³, p in bar, T in K, c_m in m/s;
//   Woschni (1967, SAE 670931) in the form of Heywood, Internal Combustion Engine
//   Fundamentals §12.4:              h = 3.26 B^−0.2 p^0.8 T^−0.55 w^0.8,
//       B the bore in m, p in kPa, T in K, w = C1·c_m in m/s with C1 = 6.18 in gas exchange and
//       2.28 with the valves closed; motored, so without the combustion term (p − p_motored).
//   (Woschni's own paper has 130 with p in bar and T^−0.53; 3.26 = 130·100^−0.8 carries the
//   bar → kPa change, and −0.55 is Heywood's exponent.) c_m = 2·S·n is the mean piston speed,
//   S the actual stroke (kinematics.hpp), n in rev/s.
// Gas state: p(θ) is models::modelled_cylinder_pressure_Pa(), V(θ) = V_c + A·s(θ) with the piston
// travel s of kinematics.hpp and V_c = A·S/(ε − 1), as the pressure model uses them. The gas
// temperature is the ideal-gas law with the mass trapped at intake-valve closing (BDC, 180°):
// m = p(180°)·V(180°)/(R·T_intake), T = p·V/(m·R), while the valves are closed (180° … 540°,
// the pressure model's closed phase); in gas exchange the cylinder holds charge at
// T_intake (sapphire.intake_temperature_K, an assumption). R = 287.05 J/(kg·K), dry air.
//
// Cycle mean. The wall's diffusion time (≈ w²/α ≈ 14 s for 12 mm of sapphire) is far longer
// than one cycle (0.08 s at 1500 rpm), so the thermal model sees the gas through the usual
// cycle averages: h̄ = (1/t_cycle)∮ h dt and the h-weighted gas temperature
// T̄ = ∮ h T dt / ∮ h dt, which carry the same mean heat flux h̄ (T̄ − T_wall) for any constant
// wall temperature. Quadrature: the midpoint rule on `samples` equal crank-angle intervals
// (constant speed: crank angle ∝ time).
//
// Which bore sees the gas (an assumption). A bore point at z sees the chamber gas while it lies
// above the top ring's top edge, z < z_ring(θ) — the top-land crevice counted as gas side, with
// the chamber's h (which overstates the crevice's heat transfer: conservative for heating).
// Below the ring's top edge the bore is covered by ring, lands and skirt: no gas h there (the
// piston's own heat exchange with the liner through the oil film is not modelled; the ring's
// friction heat is the separate flux below). Per axial position, the covered part of the cycle
// simply drops out of the averages: h̄(z) = (1/t_cycle)∫_exposed h dt, T̄(z) = ∫_exposed h T dt /
// ∫_exposed h dt. A position never exposed (below the band at BDC) gets h̄ = 0 and, as a
// placeholder without effect, the whole-cycle T̄.
//
// Friction heat. From a CycleResult: per step s and ring node i the frictional power per unit
// circumference P_si = |f_si|·|U_s| (W/m; f = friction_N_per_m, U = ring_velocity_m_per_s),
// spread uniformly over the ring's axial width b at the ring's position,
// [ring_z_m[s], ring_z_m[s] + b] in bore z, and multiplied by the share that enters the bore,
// sapphire.friction_to_bore_fraction. Around the bore P is the periodic piecewise-linear
// interpolant of the ring nodes φ_i = 2π i/nodes. The flux on the FE's bore nodes is the
// lumped L2 projection of that source: q_aj = ∫ s N_a M_j dA / ∫ N_a M_j dA, with N_a, M_j
// the FE's own hat functions in θ and z (exact integrals: both factors are piecewise linear).
// Because the hats sum to one, Σ q_aj ∫ N_a M_j dA — which is exactly what the FE's 2×2 Gauss
// face quadrature of the bilinearly interpolated nodal flux gives (CylinderThermalFe::
// heat_flows) — equals the source's integral: the mapping conserves energy to rounding.
// At equal ring and mesh grids the projection is the (1, 4, 1)/6 filter around the bore (it
// keeps means and linear variations); along z it spreads the band over the hats it touches
// (a 1.2 mm ring on 2 mm elements feeds two or three node rows).
// The cycle mean weights every step equally (run_cycles() makes equal time steps), so its
// integral over the bore is split × (1/steps) Σ_s Σ_i P_si·R·2π/nodes, R = bore/2.
//
// The thermal mesh is the config's: sapphire_geometry(cfg), bore node order j_z·n_theta +
// i_theta, θ_i = 2π i/n_theta (= the bore φ from the thrust side), mesh z_j = j·L/n_z = bore z −
// sapphire.top_end_z_m.
//
// Offline only: allocates; throws std::invalid_argument for bad input, the message naming the
// value and the accepted range.
#pragma once

#include <vector>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/thermal_fe.hpp"

namespace ringguard::offline {

/// Specific gas constant of dry air (J/(kg·K)), for the trapped mass.
inline constexpr double kAirGasConstant_J_per_kgK = 287.05;

/// Hohenberg (1979): h (W/(m²·K)) from the instantaneous volume (m³, > 0), pressure (Pa,
/// > 0; converted to bar inside), gas temperature (K, > 0) and mean piston speed (m/s, ≥ 0).
[[nodiscard]] double hohenberg_htc_W_per_m2K(double volume_m3, double pressure_Pa,
                                             double gas_temperature_K,
                                             double mean_piston_speed_m_per_s);

/// Woschni (1967), Heywood's form, no combustion term: h (W/(m²·K)) from the bore (m, > 0),
/// pressure (Pa, > 0; converted to kPa inside), gas temperature (K, > 0) and the characteristic
/// gas velocity w = C1·c_m (m/s, ≥ 0).
[[nodiscard]] double woschni_htc_W_per_m2K(double bore_m, double pressure_Pa,
                                           double gas_temperature_K, double gas_velocity_m_per_s);

/// Woschni's C1 at crank angle θ (deg, any finite value, taken modulo 720): 2.28 with the
/// valves closed (180° ≤ θ < 540°, compression and expansion), 6.18 in gas exchange.
[[nodiscard]] double woschni_c1(double crank_deg);

/// Mean piston speed 2·S·n (m/s): S the actual stroke (kinematics.hpp), n = speed_rpm/60.
[[nodiscard]] double mean_piston_speed_m_per_s(const models::EngineConfig& cfg);

/// Cylinder volume (m³) at crank angle θ (deg): V_c + A·s(θ), V_c = A·S/(ε − 1).
[[nodiscard]] double cylinder_volume_m3(const models::EngineConfig& cfg, double crank_deg);

/// The gas at one crank angle, as the correlation selected by sapphire.gas_correlation sees it.
struct GasState {
  double crank_deg{0.0};      ///< θ as asked (deg)
  double volume_m3{0.0};      ///< V(θ) (m³)
  double pressure_Pa{0.0};    ///< models::modelled_cylinder_pressure_Pa (Pa, absolute)
  double temperature_K{0.0};  ///< ideal gas with the trapped mass, or T_intake in gas exchange
  double htc_W_per_m2K{0.0};  ///< h(θ) (W/(m²·K))
  bool valves_closed{false};  ///< 180° ≤ θ mod 720 < 540°
};

/// The gas state at θ (deg). Requires a configuration that validate() accepts (throws
/// otherwise); the sapphire table need not be enabled.
[[nodiscard]] GasState gas_state(const models::EngineConfig& cfg, double crank_deg);

/// Cycle-averaged gas side of the sapphire bore.
struct GasSideCycle {
  int samples{0};                         ///< crank-angle intervals of the midpoint rule
  double mean_piston_speed_m_per_s{0.0};  ///< c_m (m/s)
  double trapped_mass_kg{0.0};            ///< m at intake-valve closing (kg)
  double htc_mean_W_per_m2K{0.0};         ///< h̄ over the whole cycle (W/(m²·K))
  double gas_temperature_K{0.0};          ///< h-weighted T̄ over the whole cycle (K)
  double htc_max_W_per_m2K{0.0};          ///< largest sampled h (W/(m²·K))
  /// Per bore node of the config's mesh, n_theta·(n_z+1), index j_z·n_theta + i_theta
  /// (axisymmetric: equal around). h̄(z) (W/(m²·K)), T̄(z) (K) and the exposed share of the
  /// cycle (0 … 1).
  std::vector<double> htc_node_W_per_m2K;
  std::vector<double> gas_temperature_node_K;
  std::vector<double> exposed_fraction_node;
};

/// The cycle averages above with `samples` midpoint intervals (≥ 8; 1440 = 0.5°). Requires
/// validate(cfg) empty and sapphire.enabled (throws otherwise).
[[nodiscard]] GasSideCycle gas_side_cycle(const models::EngineConfig& cfg, int samples = 1440);

/// The thermal mesh of the config: inner radius bore/2, outer bore/2 + wall, length and
/// n_theta × n_z × n_r from [sapphire]. Requires validate(cfg) empty and sapphire.enabled.
[[nodiscard]] CylinderGeometry sapphire_geometry(const models::EngineConfig& cfg);

/// Frictional power of the whole ring at one step (W): Σ_i |f_si|·|U_s|·R·2π/nodes, R = bore/2,
/// before the split. Throws for a malformed CycleResult or a step outside 0 … steps−1.
[[nodiscard]] double ring_friction_power_W(const CycleResult& res, double bore_m, int step);

/// (1/steps) Σ_s ring_friction_power_W(res, bore_m, s) (W): the cycle mean with equal steps.
[[nodiscard]] double cycle_mean_friction_power_W(const CycleResult& res, double bore_m);

/// Friction heat flux into the bore at step `step` (W/m², per bore node, the split applied):
/// the moving band of the ring's width at ring_z_m[step]. Throws when the band leaves the
/// cylinder, for a malformed CycleResult, or for a configuration as gas_side_cycle() refuses.
[[nodiscard]] std::vector<double> friction_flux_at_step(const models::EngineConfig& cfg,
                                                        const CycleResult& res, int step);

/// The same at any crank angle θ (deg, finite; wrapped into the cycle): ring z and every
/// node's power linear between the two bracketing steps (periodic), exactly the step's band at
/// a step's crank angle. Needs crank_deg[0] and crank_step_deg with steps × step = 720°.
[[nodiscard]] std::vector<double> friction_flux_at_crank(const models::EngineConfig& cfg,
                                                         const CycleResult& res, double crank_deg);

/// The cycle-mean friction heat flux map (W/m², per bore node): the mean of the steps' maps.
/// Its bore integral is friction_to_bore_fraction × cycle_mean_friction_power_W().
[[nodiscard]] std::vector<double> friction_flux_cycle_mean(const models::EngineConfig& cfg,
                                                           const CycleResult& res);

/// Boundary conditions of the sapphire FE from the config and the loads: bore h = the gas
/// side's h̄(z) per node; since ThermalBcs has one T∞ on the bore, T∞ = the whole-cycle T̄ and
/// the node's own T̄(z) enters as the extra flux h̄(z)·(T̄(z) − T∞) (exact at the nodes, the FE
/// interpolates h and this flux separately), plus `friction_flux_W_per_m2` (empty: none; else
/// one value per bore node). Outer surface and end faces from [sapphire] (top end = mesh z = 0).
[[nodiscard]] ThermalBcs sapphire_thermal_bcs(const models::EngineConfig& cfg,
                                              const GasSideCycle& gas,
                                              const std::vector<double>& friction_flux_W_per_m2);

}  // namespace ringguard::offline
