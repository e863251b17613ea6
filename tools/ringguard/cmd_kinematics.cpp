// `ringguard kinematics`: piston motion over the four-stroke cycle.
#include <cmath>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "ringguard/models/kinematics.hpp"

namespace ringguard::cli {

namespace {
struct KinematicsOptions {
  double stroke_m = 0.090;  // optical engine, PHYSICS.md
  double rod_m = 0.1692;
  double pin_offset_m = 0.0;
  double speed_rpm = 1500.0;
  double step_deg = 10.0;
  bool json = false;
};

// Avoids printing "-0.0000" for values that are zero up to round-off.
double clean(double x) { return std::abs(x) < 1e-12 ? 0.0 : x; }

int run(const KinematicsOptions& o) {
  models::CrankGeometry g{o.stroke_m / 2.0, o.rod_m, o.pin_offset_m};
  if (!models::is_valid(g)) {
    std::fprintf(stderr,
                 "ringguard kinematics: geometry cannot turn: need stroke > 0 and rod length "
                 "> stroke/2 + |pin offset| (got stroke %g m, rod %g m, offset %g m)\n",
                 o.stroke_m, o.rod_m, o.pin_offset_m);
    return 2;
  }
  const double omega = models::rpm_to_rad_per_s(o.speed_rpm);
  const int n = static_cast<int>(std::floor(720.0 / o.step_deg + 1e-9)) + 1;
  if (o.json) {
    std::printf("{\"stroke_m\": %.9g, \"speed_rpm\": %.9g, \"rows\": [", models::stroke_m(g),
                o.speed_rpm);
  } else {
    std::printf("stroke %.4f mm (nominal %.4f), rod %.4f mm, pin offset %.4f mm, %.0f rpm\n",
                models::stroke_m(g) * 1e3, o.stroke_m * 1e3, o.rod_m * 1e3, o.pin_offset_m * 1e3,
                o.speed_rpm);
    std::printf("%9s %12s %12s %14s %12s\n", "crank_deg", "position_mm", "velocity_m/s",
                "accel_m/s2", "conrod_deg");
  }
  for (int i = 0; i < n; ++i) {
    const double deg = i * o.step_deg;
    const auto m = models::piston_motion(g, deg, omega);
    if (o.json) {
      std::printf(
          "%s{\"crank_deg\": %.9g, \"position_m\": %.9g, \"velocity_m_per_s\": %.9g, "
          "\"acceleration_m_per_s2\": %.9g, \"conrod_angle_rad\": %.9g}",
          i == 0 ? "" : ", ", deg, m.position_m, m.velocity_m_per_s, m.acceleration_m_per_s2,
          m.conrod_angle_rad);
    } else {
      std::printf("%9.1f %12.4f %12.4f %14.1f %12.4f\n", deg, clean(m.position_m) * 1e3,
                  clean(m.velocity_m_per_s), m.acceleration_m_per_s2,
                  clean(m.conrod_angle_rad) * 57.29577951308232);
    }
  }
  if (o.json) std::printf("]}\n");
  return 0;
}
}  // namespace

void add_kinematics(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<KinematicsOptions>();
  auto* cmd =
      app.add_subcommand("kinematics",
                         "Piston position, velocity, acceleration and conrod angle over 0–720° "
                         "(0 = TDC intake). Defaults: the optical engine at 1500 rpm.");
  cmd->add_option("--stroke-m", opts->stroke_m, "nominal stroke = 2 × crank radius (m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--rod-m", opts->rod_m, "conrod length (m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--pin-offset-m", opts->pin_offset_m,
                  "piston-pin offset (m), positive towards where the crank pin moves after TDC")
      ->capture_default_str();
  cmd->add_option("--speed-rpm", opts->speed_rpm, "crank speed (rpm), 0–20000")
      ->check(CLI::Range(0.0, 20000.0))
      ->capture_default_str();
  cmd->add_option("--step-deg", opts->step_deg, "crank-angle step of the table (deg), 0.01–90")
      ->check(CLI::Range(0.01, 90.0))
      ->capture_default_str();
  cmd->add_flag("--json", opts->json, "print JSON instead of a table");
  cmd->callback([opts, &exit_code] { exit_code = run(*opts); });
}

}  // namespace ringguard::cli
