// ringguard_can_tool — the C++ side of the CAN cross-checks (not a unit test; a driver the
// Python tests run).
//
//   ringguard_can_tool encode-vectors OUT.log OUT.json
//       encodes every DBC message with known physical values (nominal, NaN, beyond range,
//       every multiplexer group) into a candump -L log, and writes the inputs per line as
//       JSON (DBC signal name → value; null = NaN / "none"). Used by
//       tests/integration/test_can_dbc_crosscheck.py: canmatrix decodes the log from the DBC.
//   ringguard_can_tool decode-log IN.log OUT.json
//       reads a candump -L log with bus/candump_log and decodes every frame with
//       bus/can_codec; writes status and physical values per line (the reverse check, and
//       the HIL capture check).
//   ringguard_can_tool copy-log IN.log OUT.log
//       reads with bus/candump_log and writes it back (the file python-can must read).
//   ringguard_can_tool hil IFACE OUTDIR
//       inside the CAN microVM (tests/hil/can_hil.py): SocketCAN send / receive of every
//       message, receive filters, the outbox, injected error frames → controller state, an
//       FD frame when the interface allows; writes OUTDIR/sent.json and OUTDIR/ours.log.
//   ringguard_can_tool inputs OUT.log SECONDS
//       the test cell's input frames for the daemon HIL test (tests/hil/test_daemon_can.py).
//   ringguard_can_tool play IN.log IFACE
//       plays a candump -L log onto IFACE with bus/can_replay's absolute-time pacing.
// Exit status 0 when everything it checks itself passed, 1 otherwise, 2 on usage errors.
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "ringguard/bus/can_codec.hpp"
#include "ringguard/bus/can_outbox.hpp"
#include "ringguard/bus/can_replay.hpp"
#include "ringguard/bus/candump_log.hpp"
#include "ringguard/bus/socketcan.hpp"

namespace {

using namespace ringguard::bus;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- a minimal JSON object writer ----
class Json {
 public:
  void key(const char* k) {
    sep();
    s_ += '"';
    s_ += k;
    s_ += "\":";
    fresh_ = true;
  }
  void num(double v) {
    sep();
    if (std::isnan(v)) {
      s_ += "null";
    } else if (std::isinf(v)) {
      s_ += v > 0 ? "Infinity" : "-Infinity";  // Python's json reads these
    } else {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      s_ += buf;
    }
  }
  void integer(long long v) {
    sep();
    s_ += std::to_string(v);
  }
  void str(const std::string& v) {
    sep();
    s_ += '"';
    for (char c : v) {
      if (c == '"' || c == '\\') s_ += '\\';
      s_ += c;
    }
    s_ += '"';
  }
  /// Inserts an already rendered JSON value.
  void raw(const std::string& json) {
    sep();
    s_ += json;
  }
  void open(char c) {
    sep();
    s_ += c;
    fresh_ = true;
  }
  void close(char c) {
    s_ += c;
    fresh_ = false;
  }
  void field(const char* k, double v) {
    key(k);
    num(v);
  }
  void field_int(const char* k, long long v) {
    key(k);
    integer(v);
  }
  [[nodiscard]] const std::string& text() const { return s_; }

 private:
  void sep() {
    if (!fresh_ && !s_.empty() && s_.back() != '[' && s_.back() != '{') s_ += ',';
    fresh_ = false;
  }
  std::string s_;
  bool fresh_{true};
};

// ---- message → DBC signal names (the same mapping serves inputs and decoded outputs) ----
template <class E>
long long code(E e) {
  return static_cast<long long>(e);
}

void signals(const GuardStateMsg& m, Json& j) {
  static const char* names[kCanQuantityCount] = {
      "GS_L_FilmRatio",          "GS_L_AsperityShare",    "GS_L_WearRate",
      "GS_L_SurfaceTemperature", "GS_L_ThroughWallDelta", "GS_L_StressRatio",
      "GS_L_HeatingRate",        "GS_L_InCrankAngle",     "GS_L_InSpeed",
      "GS_L_InCylinderPressure", "GS_L_InOilTemperature", "GS_L_InCoolantTemperature",
      "GS_L_InIrZones",          "GS_L_InSuppliedFilm",   "GS_L_LoopHealth"};
  j.field_int("GS_Level", code(m.overall));
  j.field_int("GS_Latched", m.latched ? 1 : 0);
  j.field_int("GS_Changed", m.changed ? 1 : 0);
  for (std::size_t i = 0; i < kCanQuantityCount; ++i) j.field_int(names[i], code(m.level[i]));
  j.field_int("GS_WorstQuantity", m.worst_quantity);
  j.field_int("GS_WorstReason", m.worst_reason);
  j.field_int("GS_ResetStatus", code(m.last_reset));
  j.field_int("GS_CommandSeq", m.command_sequence_lsb);
}
void signals(const HeartbeatMsg& m, Json& j) {
  j.field_int("HB_LoopState", code(m.loop_state));
  j.field_int("HB_Escalated", m.escalated ? 1 : 0);
  j.field_int("HB_Overruns", static_cast<long long>(m.overruns));
  j.field("HB_LatencyP99", m.latency_p99_s);
  j.field("HB_ComputeP99", m.compute_p99_s);
  j.field_int("HB_CanState", code(m.can_state));
}
void signals(const FilmSummaryMsg& m, Json& j) {
  j.field_int("FS_Regime", m.regime);
  j.field_int("FS_FilmNode", m.film_ratio_node);
  j.field("FS_FilmRatioMin", m.film_ratio_min);
  j.field("FS_FilmMin", m.film_min_m);
  j.field("FS_AsperityShare", m.asperity_share);
  j.field("FS_FrictionPower", m.friction_power_W);
}
void signals(const SapphireRiskMsg& m, Json& j) {
  j.field_int("SR_Criterion", m.criterion);
  j.field("SR_RiskIndex", m.risk_index);
  j.field_int("SR_RiskNode", m.risk_node < 0 ? 65535 : m.risk_node);  // VAL_ 65535 "none"
  j.field("SR_HeatingRate", m.heating_rate_K_per_s);
}
void signals(const SapphireThermalMsg& m, Json& j) {
  j.field_int("ST_ThermalStatus", m.thermal_status);
  j.field("ST_SurfaceTempMax", m.surface_temperature_max_K);
  j.field("ST_ThroughWallDelta", m.through_wall_delta_K);
  j.field("ST_StressRatio", m.stress_ratio);
}
void signals(const WearMsg& m, Json& j) {
  j.field("WR_BoreWearRateMax", m.bore_wear_rate_max_m_per_s);
  j.field("WR_BoreWearMax", m.bore_wear_max_m);
  j.field("WR_RingWear", m.ring_wear_m);
}
void signals(const EngineStateMsg& m, Json& j) {
  j.field("ES_CrankAngle", m.crank_deg);
  j.field("ES_Speed", m.speed_rpm);
}
void signals(const PressuresMsg& m, Json& j) {
  j.field("PR_CylinderPressure", m.cylinder_pressure_Pa);
  j.field("PR_IntakePressure", m.intake_pressure_Pa);
  j.field("PR_RingBackPressure", m.ring_back_pressure_Pa);
}
void signals(const OilFilmMsg& m, Json& j) { j.field("OF_SuppliedFilm", m.supplied_film_m); }
void signals(const TemperaturesMsg& m, Json& j) {
  j.field_int("TT_Group", code(m.group));
  switch (m.group) {
    case TemperatureGroup::kFluids:
      j.field("TT_OilTemperature", m.oil_K);
      j.field("TT_CoolantTemperature", m.coolant_K);
      j.field("TT_IntakeAirTemperature", m.intake_air_K);
      break;
    case TemperatureGroup::kIrZones:
      j.field_int("TT_IrFirstZone", m.first_index);
      j.field("TT_IrZoneA", m.zone_K[0]);
      j.field("TT_IrZoneB", m.zone_K[1]);
      j.field("TT_IrZoneC", m.zone_K[2]);
      break;
    case TemperatureGroup::kBore:
      j.field_int("TT_BoreFirst", m.first_index);
      j.field("TT_BoreA", m.zone_K[0]);
      j.field("TT_BoreB", m.zone_K[1]);
      j.field("TT_BoreC", m.zone_K[2]);
      break;
    default:
      break;
  }
}
void signals(const OperatorCommandMsg& m, Json& j) {
  j.field_int("OC_Command", code(m.command));
  j.field_int("OC_Sequence", m.sequence);
}

// ---- the vectors: every message, several cases each ----
struct Vector {
  CanFrame frame;
  CanStatus status{CanStatus::kOk};
  std::string input_json;  // the "input" object
  std::uint8_t counter{0};
};

template <class Msg>
void add(std::vector<Vector>& out, Msg m, std::uint8_t counter) {
  m.counter = counter;
  Vector v;
  v.counter = counter;
  v.status = encode(m, v.frame);
  Json j;
  j.open('{');
  signals(m, j);
  j.close('}');
  v.input_json = j.text();
  out.push_back(v);
}

std::vector<Vector> make_vectors() {
  std::vector<Vector> v;
  std::uint8_t c = 0;
  const auto next = [&c] { return c = static_cast<std::uint8_t>((c + 1) & 15); };
  {
    GuardStateMsg m;
    add(v, m, next());
    m.overall = CanLevel::kShutdown;
    m.latched = true;
    m.changed = true;
    for (std::size_t i = 0; i < kCanQuantityCount; ++i)
      m.level[i] = static_cast<CanLevel>((i * 7) % 4);
    m.worst_quantity = 3;
    m.worst_reason = 2;
    m.last_reset = CanResetStatus::kCausePersists;
    m.command_sequence_lsb = 0xA5;
    add(v, m, next());
    m.level.fill(CanLevel::kWarn);
    m.overall = CanLevel::kWarn;
    m.worst_quantity = 14;
    m.worst_reason = 8;
    m.last_reset = CanResetStatus::kAccepted;
    add(v, m, next());
  }
  {
    HeartbeatMsg m;
    m.loop_state = CanLoopState::kActive;
    m.overruns = 17;
    m.latency_p99_s = 37.0e-6;
    m.compute_p99_s = 412.0e-6;
    m.can_state = ControllerState::kErrorWarning;
    add(v, m, next());
    m.escalated = true;
    m.overruns = 99999;      // saturates at 65535
    m.latency_p99_s = 0.2;   // saturates at 65.534 ms
    m.compute_p99_s = kNaN;  // invalid
    m.loop_state = CanLoopState::kError;
    add(v, m, next());
  }
  {
    FilmSummaryMsg m;
    m.regime = 3;
    m.film_ratio_node = 24;
    m.film_ratio_min = 1.2345;
    m.film_min_m = 0.4321e-6;
    m.asperity_share = 0.0871;
    m.friction_power_W = 37.584;
    add(v, m, next());
    m.regime = 5;
    m.film_ratio_node = 90;
    m.film_ratio_min = 32.39;  // saturates at 20.44
    m.film_min_m = 1e-3;       // saturates at 81.88 µm
    m.asperity_share = 1.0;
    m.friction_power_W = -5.0;  // saturates at 0
    add(v, m, next());
    add(v, FilmSummaryMsg{}, next());  // all invalid
  }
  {
    SapphireRiskMsg m;
    m.criterion = 0;
    m.risk_index = 0.775656;
    m.risk_node = 12345;
    m.heating_rate_K_per_s = 2.345;
    add(v, m, next());
    m.criterion = 4;
    m.risk_index = std::numeric_limits<double>::infinity();  // saturates at 6.5534
    m.risk_node = -1;
    m.heating_rate_K_per_s = kNaN;
    add(v, m, next());
  }
  {
    SapphireThermalMsg m;
    m.thermal_status = 0;
    m.surface_temperature_max_K = 328.218879;
    m.through_wall_delta_K = 12.345;
    m.stress_ratio = 3.04193969e-05;
    add(v, m, next());
    m.thermal_status = 5;
    m.surface_temperature_max_K = 1500.0;  // saturates at 1310.68
    m.through_wall_delta_K = 69.99;
    m.stress_ratio = 1.0;
    add(v, m, next());
  }
  {
    WearMsg m;
    m.bore_wear_rate_max_m_per_s = 2.0e-12;
    m.bore_wear_max_m = 7.3e-9;
    m.ring_wear_m = 0.25e-6;
    add(v, m, next());
    m.bore_wear_rate_max_m_per_s = 1e-9;  // saturates
    m.bore_wear_max_m = kNaN;
    m.ring_wear_m = 65.0e-6;
    add(v, m, next());
  }
  {
    EngineStateMsg m;
    m.crank_deg = 39.0;
    m.speed_rpm = 1500.0;
    add(v, m, next());
    m.crank_deg = 719.99;
    m.speed_rpm = 2999.75;
    add(v, m, next());
    m.crank_deg = kNaN;
    m.speed_rpm = 20000.0;  // saturates at 16383.5
    add(v, m, next());
  }
  {
    PressuresMsg m;
    m.cylinder_pressure_Pa = 115114.5;
    m.intake_pressure_Pa = 101325.0;
    m.ring_back_pressure_Pa = 250000.0;
    add(v, m, next());
    m.cylinder_pressure_Pa = 2.1e6;
    m.intake_pressure_Pa = 1e6;  // saturates at 655.34 kPa
    m.ring_back_pressure_Pa = kNaN;
    add(v, m, next());
  }
  {
    OilFilmMsg m;
    m.supplied_film_m = 0.3e-6;
    add(v, m, next());
    m.supplied_film_m = 1e-3;  // saturates at 65.534 µm
    add(v, m, next());
    m.supplied_film_m = kNaN;
    add(v, m, next());
  }
  {
    TemperaturesMsg m;
    m.group = TemperatureGroup::kFluids;
    m.oil_K = 353.15;
    m.coolant_K = 333.15;
    m.intake_air_K = 300.15;
    add(v, m, next());
    m.group = TemperatureGroup::kIrZones;
    m.first_index = 0;
    m.zone_K = {343.2, 344.9, 345.05};
    add(v, m, next());
    m.first_index = 78;
    m.zone_K = {401.3, 900.0, kNaN};  // 900 K saturates at 819.0; the third zone does not exist
    add(v, m, next());
    m.group = TemperatureGroup::kBore;
    m.first_index = 3;
    m.zone_K = {400.0, 410.5, 420.7};
    add(v, m, next());
  }
  {
    OperatorCommandMsg m;
    m.command = OperatorCommandCode::kReset;
    m.sequence = 1;
    add(v, m, next());
    m.command = OperatorCommandCode::kAckAlarm;
    m.sequence = 4000000000U;
    add(v, m, next());
  }
  return v;
}

std::string decode_json(const CanFrame& f, CanStatus& status) {
  Json j;
  j.open('{');
  const auto emit = [&](auto m) {
    status = decode(f, m);
    j.field_int("counter", m.counter);
    j.key("signals");
    j.open('{');
    if (status == CanStatus::kOk || status == CanStatus::kOutOfRange) signals(m, j);
    j.close('}');
  };
  switch (f.standard_data() ? f.id() : 0xFFFFFFFFU) {
    case kIdGuardState:
      emit(GuardStateMsg{});
      break;
    case kIdHeartbeat:
      emit(HeartbeatMsg{});
      break;
    case kIdFilmSummary:
      emit(FilmSummaryMsg{});
      break;
    case kIdSapphireRisk:
      emit(SapphireRiskMsg{});
      break;
    case kIdSapphireThermal:
      emit(SapphireThermalMsg{});
      break;
    case kIdWear:
      emit(WearMsg{});
      break;
    case kIdEngineState:
      emit(EngineStateMsg{});
      break;
    case kIdPressures:
      emit(PressuresMsg{});
      break;
    case kIdOilFilm:
      emit(OilFilmMsg{});
      break;
    case kIdTemperatures:
      emit(TemperaturesMsg{});
      break;
    case kIdOperatorCommand:
      emit(OperatorCommandMsg{});
      break;
    default:
      status = CanStatus::kWrongId;
      j.key("signals");
      j.open('{');
      j.close('}');
      break;
  }
  j.key("status");
  j.str(can_status_name(status));
  j.close('}');
  return j.text();
}

bool write_text(const std::string& path, const std::string& text) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    std::fprintf(stderr, "cannot write %s: %s\n", path.c_str(), std::strerror(errno));
    return false;
  }
  std::fwrite(text.data(), 1, text.size(), f);
  return std::fclose(f) == 0;
}

LogRecord as_record(const CanFrame& f, std::int64_t t_ns, const char* iface) {
  LogRecord r;
  r.time_ns = t_ns;
  r.set_interface(iface);
  r.frame = f;
  return r;
}

std::string vectors_json(const std::vector<Vector>& v) {
  Json j;
  j.open('[');
  for (std::size_t i = 0; i < v.size(); ++i) {
    j.open('{');
    j.field_int("line", static_cast<long long>(i + 1));
    j.field_int("id", v[i].frame.id());
    j.key("message");
    j.str(can_message_name(v[i].frame.id()));
    j.field_int("counter", v[i].counter);
    j.key("encode_status");
    j.str(can_status_name(v[i].status));
    std::string data;
    for (std::size_t k = 0; k < v[i].frame.len; ++k) {
      char hex[3];
      std::snprintf(hex, sizeof hex, "%02X", v[i].frame.data[k]);
      data += hex;
    }
    j.key("data");
    j.str(data);
    j.key("input");
    j.raw(v[i].input_json);
    j.close('}');
  }
  j.close(']');
  return j.text();
}

int cmd_encode_vectors(const std::string& log_path, const std::string& json_path) {
  const std::vector<Vector> v = make_vectors();
  std::vector<LogRecord> recs;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i].status != CanStatus::kOk && v[i].status != CanStatus::kSaturated) {
      std::fprintf(stderr, "vector %zu: encode failed: %s\n", i, can_status_name(v[i].status));
      return 1;
    }
    recs.push_back(as_record(v[i].frame,
                             1'700'000'000'000'000'000LL + static_cast<std::int64_t>(i) * 1'000'000,
                             "vcan0"));
  }
  std::string err;
  if (!write_candump_file(log_path, recs, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 1;
  }
  return write_text(json_path, vectors_json(v) + "\n") ? 0 : 1;
}

int cmd_copy_log(const std::string& in, const std::string& out) {
  std::vector<LogRecord> recs;
  LogFileError err;
  if (!read_candump_file(in, recs, err)) {
    std::fprintf(stderr, "%s\n", err.message.c_str());
    return 1;
  }
  std::string werr;
  if (!write_candump_file(out, recs, werr)) {
    std::fprintf(stderr, "%s\n", werr.c_str());
    return 1;
  }
  return 0;
}

int cmd_decode_log(const std::string& log_path, const std::string& json_path) {
  std::vector<LogRecord> recs;
  LogFileError err;
  if (!read_candump_file(log_path, recs, err)) {
    std::fprintf(stderr, "%s\n", err.message.c_str());
    return 1;
  }
  std::string out = "[";
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const LogRecord& r = recs[i];
    CanStatus s = CanStatus::kOk;
    const std::string obj = decode_json(r.frame, s);
    std::string data;
    for (std::size_t k = 0; k < r.frame.len; ++k) {
      char hex[3];
      std::snprintf(hex, sizeof hex, "%02X", r.frame.data[k]);
      data += hex;
    }
    Json j;
    j.open('{');
    j.field_int("index", static_cast<long long>(i));
    j.field_int("time_ns", r.time_ns);
    j.key("interface");
    j.str(std::string(r.interface_name()));
    j.field_int("can_id", r.frame.can_id);
    j.key("error_frame");
    j.raw(r.frame.error() ? "true" : "false");
    j.field_int("len", r.frame.len);
    j.field_int("fd", r.frame.fd ? 1 : 0);
    j.field_int("fd_flags", r.frame.fd_flags);
    j.key("data");
    j.str(data);
    j.key("direction");
    j.str(r.direction ? std::string(1, r.direction) : std::string());
    j.key("decoded");
    j.raw(obj);
    j.close('}');
    out += (i ? "," : "");
    out += j.text();
  }
  out += "]\n";
  return write_text(json_path, out) ? 0 : 1;
}

// ---- hil ----
struct Failures {
  int n{0};
  void check(bool ok, const std::string& what) {
    std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
    if (!ok) ++n;
  }
};

bool receive_one(SocketCan& s, TimedFrame& out, int timeout_ms = 1000) {
  if (s.receive(out) == RxStatus::kOk) return true;
  return s.wait_readable(timeout_ms) && s.receive(out) == RxStatus::kOk;
}

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

int cmd_hil(const std::string& iface, const std::string& outdir) {
  Failures F;
  SocketCan tx, all, filtered, no_errors;
  SocketCanOptions o;
  o.interface = iface;
  o.enable_fd = true;
  SocketCanError e = tx.open(o);
  F.check(e == SocketCanError::kOk, std::string("open tx on ") + iface + ": " +
                                        socketcan_error_name(e) + " " +
                                        std::strerror(tx.last_errno()));
  e = all.open(o);
  F.check(e == SocketCanError::kOk, "open receiver (all frames, all error classes)");
  // Filters: RG_GuardState exactly, 0x100…0x10F (engine state, pressures), the command.
  const CanFilter filters[] = {exact_standard_filter(kIdGuardState),
                               CanFilter{0x100, kCanEffFlag | kCanRtrFlag | 0x7F0},
                               exact_standard_filter(kIdOperatorCommand)};
  SocketCanOptions fo;
  fo.interface = iface;
  fo.filters = filters;
  fo.error_mask = 0;
  e = filtered.open(fo);
  F.check(e == SocketCanError::kOk, "open filtered receiver (3 filters, no error frames)");
  SocketCanOptions bo;
  bo.interface = iface;
  bo.error_mask = kCanErrBusOff;  // only bus-off error frames
  e = no_errors.open(bo);
  F.check(e == SocketCanError::kOk, "open receiver with error mask = bus-off only");
  SocketCan bad;
  SocketCanOptions xo;
  xo.interface = "nosuchcan9";
  F.check(bad.open(xo) == SocketCanError::kNoSuchInterface, "open of a missing interface fails");
  if (F.n > 0) return 1;
  std::printf("FD frames: %s\n", tx.fd_enabled() ? "enabled (MTU 72)" : "not available");

  std::vector<LogRecord> ours;
  const std::vector<Vector> v = make_vectors();
  std::vector<std::size_t> sent_index;
  int matched = 0, ts_ok = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const TxStatus s = tx.send(v[i].frame);
    if (s != TxStatus::kOk) {
      F.check(false, "send vector " + std::to_string(i) + ": " + tx_status_name(s));
      continue;
    }
    sent_index.push_back(i);
    const std::int64_t t_send = realtime_ns();
    TimedFrame tf;
    if (!receive_one(all, tf)) {
      F.check(false, "receive vector " + std::to_string(i));
      continue;
    }
    if (tf.frame == v[i].frame) ++matched;
    if (std::llabs(tf.time_ns - t_send) < 1'000'000'000LL) ++ts_ok;
    ours.push_back(as_record(tf.frame, tf.time_ns, iface.c_str()));
  }
  F.check(matched == static_cast<int>(v.size()), "every message sent and received unchanged (" +
                                                     std::to_string(matched) + "/" +
                                                     std::to_string(v.size()) + ")");
  F.check(ts_ok == matched, "receive timestamps (SO_TIMESTAMPNS) within 1 s of CLOCK_REALTIME");

  // Filters: exactly the frames of the filtered identifiers, in order, no error frames.
  std::vector<std::uint32_t> want, got;
  for (const Vector& x : v) {
    const std::uint32_t id = x.frame.id();
    if (id == kIdGuardState || id == kIdOperatorCommand || (id & 0x7F0) == 0x100) {
      want.push_back(id);
    }
  }
  TimedFrame tf;
  while (receive_one(filtered, tf, 200)) got.push_back(tf.frame.can_id);
  F.check(got == want, "filtered receiver got exactly the " + std::to_string(want.size()) +
                           " frames its filters pass (got " + std::to_string(got.size()) + ")");
  while (no_errors.receive(tf) == RxStatus::kOk) {
  }

  // The outbox on the real socket: 10 cycles, guard counters 0…9 on the wire.
  {
    CanOutbox box(tx);
    CounterMonitor mon;
    int guard_ok = 0;
    for (int cycle = 0; cycle < 10; ++cycle) {
      GuardStateMsg g;
      g.overall = cycle < 5 ? CanLevel::kOk : CanLevel::kWarn;
      g.changed = cycle == 5;
      box.post(g);
      HeartbeatMsg hb;
      hb.loop_state = CanLoopState::kActive;
      box.post(hb);
      const FlushResult r = box.flush();
      F.check(r.guard_status == TxStatus::kOk && r.telemetry_sent == 1,
              "outbox cycle " + std::to_string(cycle) + " sent guard + heartbeat");
      for (int k = 0; k < 2; ++k) {
        if (!receive_one(all, tf)) break;
        ours.push_back(as_record(tf.frame, tf.time_ns, iface.c_str()));
        if (tf.frame.can_id == kIdGuardState) {
          GuardStateMsg m;
          if (decode_checked(tf.frame, m, mon) == CanStatus::kOk && m.counter == cycle) ++guard_ok;
        }
      }
    }
    F.check(guard_ok == 10, "outbox guard frames arrived with counters 0..9 in sequence");
    F.check(box.counters().telemetry_dropped == 0, "no telemetry dropped on vcan");
  }

  // Injected error frames (CAN_ERR_FLAG) → controller state of the receiving sockets.
  struct Step {
    CanFrame f;
    ControllerState expect;
    const char* what;
  };
  const Step steps[] = {
      {make_error_frame(kCanErrCrtl, kCanErrCrtlTxWarning), ControllerState::kErrorWarning,
       "CRTL tx-warning"},
      {make_error_frame(kCanErrCrtl, kCanErrCrtlRxPassive), ControllerState::kErrorPassive,
       "CRTL rx-passive"},
      {make_error_frame(kCanErrProt | kCanErrBusError), ControllerState::kErrorPassive,
       "bus error (no state change)"},
      {make_error_frame(kCanErrBusOff), ControllerState::kBusOff, "bus-off"},
      {make_error_frame(kCanErrRestarted), ControllerState::kErrorActive, "restarted"},
      {make_error_frame(kCanErrCnt, 0, 130, 2), ControllerState::kErrorPassive,
       "error counters tx 130"},
      {make_error_frame(kCanErrCrtl, kCanErrCrtlActive), ControllerState::kErrorActive,
       "CRTL back to error active"},
  };
  int error_frames_seen = 0;
  for (const Step& s : steps) {
    const TxStatus st = tx.send(s.f);
    F.check(st == TxStatus::kOk,
            std::string("send error frame (") + s.what + "): " + tx_status_name(st));
    if (receive_one(all, tf) && tf.frame.error() && tf.frame == s.f) {
      ++error_frames_seen;
      ours.push_back(as_record(tf.frame, tf.time_ns, iface.c_str()));
    }
    F.check(all.controller_state() == s.expect,
            std::string("after ") + s.what + ": controller state " +
                controller_state_name(all.controller_state()) + ", expected " +
                controller_state_name(s.expect));
  }
  F.check(error_frames_seen == static_cast<int>(std::size(steps)),
          "every injected error frame received as an error frame (CAN_RAW_ERR_FILTER)");
  F.check(
      all.error_counters().bus_off == 1 && all.error_counters().error_frames == std::size(steps),
      "error frame counters: 7 frames, 1 bus-off");
  int filtered_errors = 0, filtered_guard = 0;
  while (receive_one(filtered, tf, 100)) {
    if (tf.frame.error()) ++filtered_errors;
    if (tf.frame.can_id == kIdGuardState) ++filtered_guard;
  }
  F.check(filtered_errors == 0, "receiver with error mask 0 got no error frame");
  F.check(filtered_guard == 10, "filtered receiver got the 10 outbox guard frames, no heartbeat");
  int busoff_only = 0, other = 0;
  while (receive_one(no_errors, tf, 100)) {
    if (tf.frame.error() && (tf.frame.id() & kCanErrBusOff) != 0) {
      ++busoff_only;
    } else if (tf.frame.error()) {
      ++other;
    }
  }
  F.check(busoff_only == 1 && other == 0, "error mask = bus-off receives only the bus-off frame");
  F.check(no_errors.controller_state() == ControllerState::kBusOff,
          "its state is bus-off (it never saw the restart)");

  // CAN FD (optional): a 64-byte frame with BRS when the MTU allows.
  if (tx.fd_enabled() && all.fd_enabled()) {
    CanFrame fd;
    fd.can_id = 0x1F0;
    fd.fd = true;
    fd.fd_flags = kCanFdBrs;
    fd.len = 64;
    for (int k = 0; k < 64; ++k) fd.data[k] = static_cast<std::uint8_t>(k * 3);
    F.check(tx.send(fd) == TxStatus::kOk, "send a 64-byte CAN FD frame");
    const bool got_fd = receive_one(all, tf);
    CanFrame seen = tf.frame;
    const bool fdf = (seen.fd_flags & kCanFdFdf) != 0;
    seen.fd_flags &= static_cast<std::uint8_t>(~kCanFdFdf);
    F.check(got_fd && seen == fd, "receive it unchanged as FD");
    std::printf("kernel sets CANFD_FDF on received FD frames: %s\n", fdf ? "yes" : "no");
    ours.push_back(as_record(tf.frame, tf.time_ns, iface.c_str()));
  } else {
    CanFrame fd;
    fd.fd = true;
    fd.len = 12;
    F.check(tx.send(fd) == TxStatus::kNotSupported, "FD frame refused without FD");
  }
  F.check(tx.counters().tx_failed == 0 || !tx.fd_enabled(), "no failed sends");

  std::string err;
  if (!write_candump_file(outdir + "/ours.log", ours, err)) F.check(false, err);
  // sent.json: the vectors, as the capture must show them.
  if (!write_text(outdir + "/sent.json", vectors_json(v) + "\n")) F.check(false, "write sent.json");
  std::printf("%d failure(s)\n", F.n);
  return F.n == 0 ? 0 : 1;
}

}  // namespace

// The test cell's input stream for the daemon HIL test: TC_EngineState every 1 ms at a
// steady 1500 rpm (crank angle starting at 30°), TC_Temperatures (fluids: oil 353.15 K,
// coolant 343.15 K) every 10 ms, for `seconds`, times from 1700000000 s, alive counters and
// CRCs by bus/can_codec; then a bus-off error frame and, 0.5 s later, a restarted one.
int cmd_inputs(const std::string& out, double seconds) {
  std::vector<LogRecord> recs;
  const std::int64_t t0 = 1'700'000'000'000'000'000;
  std::uint8_t c_engine = 0, c_temp = 0;
  const auto n = static_cast<long>(seconds / 1e-3);
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    LogRecord r;
    r.time_ns = t0 + k * 1'000'000;
    r.set_interface("vcan0");
    EngineStateMsg e;
    e.counter = c_engine;
    c_engine = static_cast<std::uint8_t>((c_engine + 1) & 0xF);
    e.crank_deg = std::fmod(6.0 * 1500.0 * t + 30.0, 720.0);
    e.speed_rpm = 1500.0;
    if (encode(e, r.frame) != CanStatus::kOk) return 1;
    recs.push_back(r);
    if (k % 10 == 0) {
      TemperaturesMsg m;
      m.counter = c_temp;
      c_temp = static_cast<std::uint8_t>((c_temp + 1) & 0xF);
      m.group = TemperatureGroup::kFluids;
      m.oil_K = 353.15;
      m.coolant_K = 343.15;
      m.intake_air_K = 303.15;
      if (encode(m, r.frame) != CanStatus::kOk) return 1;
      recs.push_back(r);
    }
  }
  // Then the guard's controller is driven bus-off by an error frame 0.3 s after the stream
  // and restarted 0.5 s later (what a real controller reports through CAN_ERR_FLAG frames).
  for (const auto& [dt_ns, cls] :
       {std::pair<std::int64_t, std::uint32_t>{300'000'000, kCanErrBusOff},
        {800'000'000, kCanErrRestarted}}) {
    LogRecord r;
    r.time_ns = t0 + n * 1'000'000 + dt_ns;
    r.set_interface("vcan0");
    r.frame = CanFrame{};
    r.frame.can_id = kCanErrFlag | cls;
    r.frame.len = 8;
    recs.push_back(r);
  }
  std::string err;
  if (!write_candump_file(out, recs, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 1;
  }
  return 0;
}

// Plays a candump -L log onto IFACE with bus/can_replay (absolute CLOCK_MONOTONIC deadlines;
// can-utils' canplayer paces coarsely); prints the frames sent and the worst lateness.
int cmd_play(const std::string& log, const std::string& iface) {
  std::vector<LogRecord> recs;
  LogFileError err;
  if (!read_candump_file(log, recs, err)) {
    std::fprintf(stderr, "%s\n", err.message.c_str());
    return 1;
  }
  SocketCan tx;
  SocketCanOptions o;
  o.interface = iface;
  o.error_mask = 0;
  if (tx.open(o) != SocketCanError::kOk) {
    std::fprintf(stderr, "cannot open %s (errno %d)\n", iface.c_str(), tx.last_errno());
    return 1;
  }
  MonotonicClock clock;
  CanReplayer player(tx, clock);
  ReplayOptions opt;
  opt.send_error_frames = true;  // the log's error frames too (vcan passes them on)
  const ReplayResult r = player.replay(recs, opt);
  std::printf("played %zu frames, %zu failed, max lateness %.3f ms\n", r.sent, r.failed,
              static_cast<double>(r.max_lateness_ns) * 1e-6);
  return r.failed == 0 ? 0 : 1;
}

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "play" && argc == 4) return cmd_play(argv[2], argv[3]);
  if (cmd == "inputs" && argc == 4) return cmd_inputs(argv[2], std::atof(argv[3]));
  if (cmd == "encode-vectors" && argc == 4) return cmd_encode_vectors(argv[2], argv[3]);
  if (cmd == "decode-log" && argc == 4) return cmd_decode_log(argv[2], argv[3]);
  if (cmd == "copy-log" && argc == 4) return cmd_copy_log(argv[2], argv[3]);
  if (cmd == "hil" && argc == 4) return cmd_hil(argv[2], argv[3]);
  std::fprintf(
      stderr,
      "usage: %s encode-vectors OUT.log OUT.json | decode-log IN.log OUT.json | "
      "copy-log IN.log OUT.log | hil IFACE OUTDIR | inputs OUT.log SECONDS | play IN.log IFACE\n",
      argc > 0 ? argv[0] : "ringguard_can_tool");
  return 2;
}
