// The configured cylinder and ring back pressures (PHYSICS.md "Operating point"): what the
// offline solvers drive the ring with, and what the real-time loop falls back to when no
// measured cylinder pressure is available (rt/loop.hpp says which it used).
//
// Cylinder pressure p(θ), absolute: operating.pressure_model = table → the table at θ;
// motored_polytropic → the ideal motored cycle: intake stroke (θ < 180°) at the intake
// pressure, closed valves from BDC 180° to 540° polytropic p V^n = p_intake V_BDC^n with
// V(θ) = V_c + A s(θ) (V_c = V_d / (ε − 1), s from models/kinematics.hpp), exhaust stroke
// (θ ≥ 540°) at ambient. θ is wrapped into [0, 720).
//
// Ring back pressure, absolute: operating.back_pressure_Pa (table) when given, not below
// ambient; otherwise ambient + back_pressure_factor × max(p − ambient, 0).
//
// Pure functions of a validated configuration (models::validate); noexcept, no allocation.
#pragma once

#include "ringguard/models/engine_config.hpp"

namespace ringguard::models {

/// Cylinder pressure (Pa, absolute) at crank angle θ (deg, any finite value) for the
/// configured pressure model.
[[nodiscard]] double modelled_cylinder_pressure_Pa(const EngineConfig& cfg,
                                                   double crank_deg) noexcept;

/// Ring back (groove) pressure (Pa, absolute) at θ (deg) with the cylinder at
/// `cylinder_pressure_Pa` (absolute; measured or modelled).
[[nodiscard]] double ring_back_pressure_Pa(const OperatingPoint& op, double cylinder_pressure_Pa,
                                           double crank_deg) noexcept;

}  // namespace ringguard::models
