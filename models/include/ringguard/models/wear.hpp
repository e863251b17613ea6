// Archard adhesive wear, eq. (1): Ψ = k·W_a·V/H (dissertation §3.3.1, PHYSICS.md "Wear").
//
// W_a is the asperity (boundary) load only — the Greenwood–Tripp share of the ring load,
// never the hydrodynamic part; V is the magnitude of the sliding speed; k is a dimensionless
// wear coefficient (a calibration input) and H the hardness of the surface that wears.
// The dissertation speaks of one "combined hardness" of the pair; PHYSICS.md pins one
// (k, H) per surface instead, so the bore and the ring each accumulate their own wear from
// the same asperity load. The forms here are per unit length and per unit area, as the ring
// section solver (per unit circumference, asperity load in N/m) needs them:
//   worn volume per unit contact length and time  k·w_a·|v|/H   (m³/(s·m) = m²/s)
//   wear depth rate on a surface                   k·p_a·|v|/H   (m/s)
// The second is the local form of the first: integrating p_a across the ring face gives w_a.
//
// Invalid input — a negative or non-finite load, pressure or speed, or a material that fails
// is_valid — returns NaN, so it cannot pass for a plausible wear rate; −0.0 counts as zero.
// Pure functions, noexcept, no allocation.
#pragma once

namespace ringguard::models {

/// One surface's Archard constants.
struct WearMaterial {
  double wear_coefficient;  ///< dimensionless Archard k; ≥ 0, finite (calibration input)
  double hardness_Pa;       ///< indentation hardness H (Pa); > 0, finite
};

/// Grey cast-iron liner, public default (PHYSICS.md): k = 2.5e-10, H = 250 MPa. Note: 250 is
/// numerically a typical grey-iron Brinell number (kgf/mm², ≈ 2.45 GPa as a pressure); k was
/// calibrated with H = 250 MPa, so the pair is kept as published — only k/H matters.
inline constexpr WearMaterial kGreyIronLiner{2.5e-10, 250e6};

/// Nitrided steel ring, public default (PHYSICS.md): k = 1.25e-10, H = 1200 MPa (as with the
/// liner, numerically a surface Vickers number; kept as published).
inline constexpr WearMaterial kNitridedSteelRing{1.25e-10, 1200e6};

/// Sapphire (single-crystal Al₂O₃) bore. H: Knoop hardness ≈ 2000 kgf/mm² (PHYSICS.md;
/// vendor sheets give ≈ 1800–2200 HK depending on orientation) converted to a pressure,
/// 2000 × 9.80665 MPa = 19.6 GPa. k: no published ring-on-sapphire value exists; the liner's
/// 2.5e-10 is taken as a placeholder so that the hardness alone makes the difference. Both
/// are assumptions to be replaced by a calibration on the optical engine.
inline constexpr WearMaterial kSapphireBore{2.5e-10, 2000.0 * 9.80665e6};

/// True when k is finite and ≥ 0 and H is finite and > 0.
[[nodiscard]] bool is_valid(const WearMaterial& m) noexcept;

/// Worn volume rate per unit contact length (m³/(s·m) = m²/s) for the asperity load per unit
/// length w_a ≥ 0 (N/m) and sliding speed v (m/s, sign ignored): k·w_a·|v|/H (eq. 1).
/// NaN on invalid input (see the file comment). Performs no heap allocation.
[[nodiscard]] double archard_volume_rate_m2_per_s(const WearMaterial& m,
                                                  double asperity_load_N_per_m,
                                                  double sliding_speed_m_per_s) noexcept;

/// Wear depth rate of a surface (m/s) from the local asperity pressure p_a ≥ 0 (Pa) and
/// sliding speed v (m/s, sign ignored): k·p_a·|v|/H (eq. 1 per unit area). NaN on invalid
/// input. Performs no heap allocation.
[[nodiscard]] double archard_depth_rate_m_per_s(const WearMaterial& m, double asperity_pressure_Pa,
                                                double sliding_speed_m_per_s) noexcept;

}  // namespace ringguard::models
