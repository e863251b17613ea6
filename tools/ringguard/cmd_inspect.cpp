// `ringguard inspect`: loads an artefact exactly as the daemon does (rt/artefact.hpp: every
// check of the loader — file, root attributes, schema version, every dataset's type, shape,
// units, values and ordering, the checksums, the models' own validation) and prints its
// summary: schema, generator, config hash, creation time, the key figures of every group
// (ring-table grids, sapphire model, drive) and every dataset with type, shape, units, bytes
// and checksum. With --config the artefact's config hash is checked against that
// configuration's, as the daemon checks its own.
//
// Exit codes: 0 valid; 1 not a valid artefact (the loader's error code and message: stdout
// with --json, else stderr); 2 bad options or configuration.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "config/engine_config_toml.hpp"
#include "ringguard/rt/artefact.hpp"

namespace ringguard::cli {

namespace {

struct InspectOptions {
  std::string path;
  std::string config;
  bool json{false};
};

int run_inspect(const InspectOptions& o) {
  const char* me = "ringguard inspect";
  rt::ArtefactLoadResult r;
  if (o.config.empty()) {
    r = rt::load_artefact_for_inspection(o.path);
  } else {
    std::string hash;
    try {
      hash = config::config_hash(config::load_engine_config(o.config));
    } catch (const config::ConfigError& e) {
      std::fprintf(stderr, "%s: %s\n", me, e.what());
      return 2;
    }
    r = rt::load_artefact(o.path, hash);
  }
  if (o.json) {
    std::printf("%s\n", rt::load_result_json(r).c_str());
    return r.ok() ? 0 : 1;
  }
  if (!r.ok()) {
    std::fprintf(stderr, "%s: invalid artefact (%s): %s\n", me, rt::to_string(r.error),
                 r.message.c_str());
    return 1;
  }
  std::printf("%s", rt::artefact_summary_text(*r.artefact).c_str());
  std::printf(
      "  valid             every check of the daemon's loader passed%s\n",
      o.config.empty() ? " (config hash not checked: no --config)" : " (config hash matches)");
  return 0;
}

}  // namespace

void add_inspect(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<InspectOptions>();
  CLI::App* sub = app.add_subcommand(
      "inspect",
      "Validate an artefact with the daemon's own loader (file, schema version, every "
      "dataset's type, shape, units, values and axes, checksums, the models' validation) and "
      "print its summary: schema, generator, config hash, creation time, table grids, "
      "datasets with shapes, units and sizes.\n"
      "Exit codes: 0 valid, 1 invalid (the loader's error code and message), 2 bad options "
      "or configuration.");
  sub->add_option("artefact", opts->path, "artefact HDF5 file (ringguard tables)")->required();
  sub->add_option("-c,--config", opts->config,
                  "also check the artefact was made from this engine configuration (its hash)")
      ->check(CLI::ExistingFile);
  sub->add_flag("--json", opts->json,
                "print {\"ok\": true, \"artefact\": {…}} or {\"ok\": false, \"error\": code, "
                "\"message\": …} on stdout");
  sub->callback([opts, &exit_code] { exit_code = run_inspect(*opts); });
}

}  // namespace ringguard::cli
