// The messages of bus/dbc/ringguard.dbc as plain structs of physical values (SI units; the
// unit is the last part of each field name). bus/ has no models/ or rt/ dependency: the
// guard's enums are restated here as the codes the DBC value tables (VAL_) give, and rt/
// maps its records onto these structs.
//
// Every message is a classic 8-byte frame with an 11-bit identifier, Intel byte order, an E2E
// alive counter in bits 0…3 (low nibble of byte 0) and a CRC-8 SAE J1850 in byte 7 over the
// data ID (= the CAN identifier, low byte then high byte) followed by bytes 0…6 — see
// can_codec.hpp. The `counter` field of each struct is that alive counter (0…15); senders
// normally leave it to CanOutbox.
//
// Physical values: NaN means "no valid value" and travels as the signal's invalid raw value
// (all ones); a finite value outside the signal's range is clamped to it on encode (the
// ranges are in the DBC and in bus/README.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "ringguard/bus/can_controller_state.hpp"

namespace ringguard::bus {

// Identifiers (11-bit). Lower is higher priority on the bus: the safety frames first, the
// test cell's inputs next, the guard's telemetry last.
inline constexpr std::uint32_t kIdGuardState = 0x0A0;
inline constexpr std::uint32_t kIdHeartbeat = 0x0A1;
inline constexpr std::uint32_t kIdOperatorCommand = 0x0A8;
inline constexpr std::uint32_t kIdEngineState = 0x100;
inline constexpr std::uint32_t kIdPressures = 0x101;
inline constexpr std::uint32_t kIdOilFilm = 0x102;
inline constexpr std::uint32_t kIdTemperatures = 0x110;
inline constexpr std::uint32_t kIdFilmSummary = 0x180;
inline constexpr std::uint32_t kIdSapphireRisk = 0x181;
inline constexpr std::uint32_t kIdSapphireThermal = 0x182;
inline constexpr std::uint32_t kIdWear = 0x183;

inline constexpr std::uint8_t kCanMessageLen = 8;  ///< every ringguard message (bytes)
inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

/// Guard level codes (GS_Level, GS_L_*): rt::GuardLevel's values.
enum class CanLevel : std::uint8_t { kOk = 0, kWarn = 1, kAlarm = 2, kShutdown = 3 };

/// The guarded quantities in GS_L_* order (rt/guard.hpp quantity_index): 7 analog, 7 input
/// channels, loop health.
inline constexpr std::size_t kCanQuantityCount = 15;
inline constexpr std::uint8_t kNoQuantity = 15;  ///< GS_WorstQuantity when all are OK
inline constexpr std::uint8_t kNoReason = 15;    ///< GS_WorstReason when there is none

/// GS_ResetStatus: rt::ResetStatus plus "no reset command received yet".
enum class CanResetStatus : std::uint8_t {
  kAccepted = 0,
  kNothingLatched = 1,
  kCausePersists = 2,
  kNone = 3,
};

/// RG_GuardState (0x0A0, TESTCELL receives): on each change and every status period.
struct GuardStateMsg {
  std::uint8_t counter{0};          ///< E2E alive counter (0…15)
  CanLevel overall{CanLevel::kOk};  ///< the highest level of all quantities
  bool latched{false};              ///< some quantity holds a latched SHUTDOWN
  bool changed{false};              ///< sent because a level changed (else periodic)
  std::array<CanLevel, kCanQuantityCount> level{};  ///< per quantity
  std::uint8_t worst_quantity{kNoQuantity};  ///< index of the (first) highest quantity, 0…14
  std::uint8_t worst_reason{kNoReason};      ///< rt::GuardReason of its last change, 0…9
  CanResetStatus last_reset{CanResetStatus::kNone};  ///< of the newest reset command
  std::uint8_t command_sequence_lsb{0};  ///< low 8 bits of the newest command's sequence
};

/// HB_LoopState: rt::LoopState's values.
enum class CanLoopState : std::uint8_t {
  kUnconfigured = 0,
  kConfigured = 1,
  kActive = 2,
  kError = 3,
};

/// RG_Heartbeat (0x0A1): loop health every 100 ms; the controller trips on its loss.
struct HeartbeatMsg {
  std::uint8_t counter{0};
  CanLoopState loop_state{CanLoopState::kUnconfigured};
  bool escalated{false};      ///< loop statistics escalated (overruns piling up)
  std::uint64_t overruns{0};  ///< since activate (saturates at 65535 on the bus)
  double latency_p99_s{0.0};  ///< wake-up latency, 99th percentile (s), 0…65.534 ms
  double compute_p99_s{0.0};  ///< step compute time, 99th percentile (s), 0…4.094 ms
  ControllerState can_state{ControllerState::kErrorActive};  ///< the guard's CAN controller
};

/// FS_Regime codes: models::Regime (1…5), 0 not known, 7 invalid.
inline constexpr std::uint8_t kRegimeUnknown = 0;
inline constexpr std::uint8_t kRegimeInvalid = 7;
inline constexpr std::uint8_t kNodeInvalid = 127;  ///< FS_FilmNode without a node

/// RG_FilmSummary (0x180): ring film, every telemetry period (10 ms).
struct FilmSummaryMsg {
  std::uint8_t counter{0};
  std::uint8_t regime{kRegimeUnknown};         ///< models::Regime at the minimum-film node
  std::uint8_t film_ratio_node{kNodeInvalid};  ///< node of the minimum h/σ, 0…90
  double film_ratio_min{kNoValue};             ///< min h/σ (1), 0…20.44
  double film_min_m{kNoValue};                 ///< min film thickness (m), 0…81.88 µm
  double asperity_share{kNoValue};             ///< asperity load / ring load (1), 0…1
  double friction_power_W{kNoValue};           ///< ring friction power (W), 0…2046
};

/// SR_Criterion codes: models::RiskCriterion (0…3, 4 = none), 7 invalid.
inline constexpr std::uint8_t kCriterionNone = 4;
inline constexpr std::uint8_t kCriterionInvalid = 7;

/// RG_SapphireRisk (0x181): the risk index and where it is, every telemetry period.
struct SapphireRiskMsg {
  std::uint8_t counter{0};
  std::uint8_t criterion{kCriterionNone};  ///< models::RiskCriterion of the risk index
  double risk_index{kNoValue};  ///< 1 = at the limit (1), 0…6.5534; +inf saturates (alarm side)
  std::int32_t risk_node{-1};   ///< FE node of the risk, 0…65534; -1 none
  double heating_rate_K_per_s{kNoValue};  ///< highest surface |dT/dt| (K/s), 0…65.534
};

inline constexpr std::uint8_t kThermalStatusInvalid = 15;

/// RG_SapphireThermal (0x182): the sapphire's guard quantities, every telemetry period.
struct SapphireThermalMsg {
  std::uint8_t counter{0};
  std::uint8_t thermal_status{kThermalStatusInvalid};  ///< models::SapphireStatus, 0…14
  double surface_temperature_max_K{kNoValue};          ///< (K), 0…1310.68
  double through_wall_delta_K{kNoValue};  ///< largest through-wall |ΔT| (K), 0…655.34
  double stress_ratio{kNoValue};          ///< thermal stress / allowed stress (1), 0…6.5534
};

/// RG_Wear (0x183): wear, every 100 ms.
struct WearMsg {
  std::uint8_t counter{0};
  double bore_wear_rate_max_m_per_s{kNoValue};  ///< highest bore wear rate (m/s), 0…3.2767e-10
  double bore_wear_max_m{kNoValue};  ///< highest accumulated bore wear (m), 0…6.5534 µm
  double ring_wear_m{kNoValue};      ///< accumulated ring face wear (m), 0…65.534 µm
};

/// TC_EngineState (0x100, RINGGUARD receives): every 10 ms.
struct EngineStateMsg {
  std::uint8_t counter{0};
  double crank_deg{kNoValue};  ///< crank angle, 0 ≤ θ < 720 (deg); wrapped modulo 720 on encode
  double speed_rpm{kNoValue};  ///< engine speed (rpm), 0…16383.5
};

/// TC_Pressures (0x101): every 10 ms. Absolute pressures.
struct PressuresMsg {
  std::uint8_t counter{0};
  double cylinder_pressure_Pa{kNoValue};   ///< (Pa), 0…32.767 MPa
  double intake_pressure_Pa{kNoValue};     ///< intake / boost (Pa), 0…655.34 kPa
  double ring_back_pressure_Pa{kNoValue};  ///< behind the top ring (Pa), 0…32.767 MPa
};

/// TC_OilFilm (0x102): every 10 ms when the optical setup measures the bore film (LIF).
struct OilFilmMsg {
  std::uint8_t counter{0};
  double supplied_film_m{kNoValue};  ///< film just above the top ring (m), 0…65.534 µm
};

/// TT_Group: the multiplexer of TC_Temperatures.
enum class TemperatureGroup : std::uint8_t {
  kFluids = 0,   ///< oil, coolant, intake air
  kIrZones = 1,  ///< three IR camera zones from first_index on
  kBore = 2,     ///< three bore thermocouples from first_index on
};
inline constexpr std::size_t kTemperaturesPerFrame = 3;

/// TC_Temperatures (0x110): multiplexed, one frame every 2 ms round-robin over the groups.
struct TemperaturesMsg {
  std::uint8_t counter{0};
  TemperatureGroup group{TemperatureGroup::kFluids};
  // kFluids (0…655.34 K):
  double oil_K{kNoValue};
  double coolant_K{kNoValue};
  double intake_air_K{kNoValue};
  // kIrZones / kBore (0…819.0 K): zone_K[k] is zone / thermocouple first_index + k; NaN
  // marks a slot past the last zone.
  std::uint8_t first_index{0};  ///< 0…127
  std::array<double, kTemperaturesPerFrame> zone_K{kNoValue, kNoValue, kNoValue};
};

/// OC_Command codes.
enum class OperatorCommandCode : std::uint8_t {
  kNone = 0,       ///< nothing (a keep-alive)
  kReset = 1,      ///< release latched SHUTDOWN levels (refused while a cause persists)
  kAckDerate = 2,  ///< the controller acknowledges a derate request (ALARM)
  kAckAlarm = 3,   ///< the operator acknowledges a WARN/ALARM
};

/// TC_OperatorCommand (0x0A8): on each operator action.
struct OperatorCommandMsg {
  std::uint8_t counter{0};
  OperatorCommandCode command{OperatorCommandCode::kNone};
  std::uint32_t sequence{0};  ///< increments per command; echoed (low byte) in RG_GuardState
};

/// "RG_GuardState", …; nullptr for an identifier not in the DBC.
[[nodiscard]] const char* can_message_name(std::uint32_t id) noexcept;

}  // namespace ringguard::bus
