// `ringguard tables`: the artefact (offline/artefact_writer.hpp, schema in
// models/artefact_schema.hpp) of one engine configuration — the ring tables over the
// operating envelope (offline/ring_tables.hpp), the estimator's ring data, the lubricant
// tables and the sapphire reduced model with its drive — and `ringguard tables merge`, which
// joins the shards of `ringguard tables --shard i/n` into the same artefact.
//
// Parallel with TBB (all cores unless --threads). Deterministic: the same configuration,
// grid and version give the same dataset bytes and checksums (only created_utc differs).
// With --shard i/n only part i of the face-table work is done (offline::RingTablePart: the
// columns c ≡ i mod n) and a shard file written; shard 0 also computes the sapphire model,
// the estimator data and every other non-face dataset once and carries them, so `merge`
// needs no configuration. Files are written to "<output>.partial" and renamed when
// complete. Exit codes: 0 done; 2 bad configuration, options or shard set; 3 output not
// writable; 4 a solve failed.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "commands.hpp"
#include "config/engine_config_toml.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "ringguard/models/artefact_checksum.hpp"
#include "ringguard/models/artefact_schema.hpp"
#include "ringguard/offline/artefact_writer.hpp"
#include "ringguard/offline/ring_tables.hpp"
#include "ringguard/offline/sapphire_model.hpp"
#include "ringguard/offline/thermal_loads.hpp"
#include "ringguard/version.hpp"
#include "table_grid.hpp"

namespace ringguard::cli {

namespace {

struct TablesOptions {
  std::string config;
  std::string output;
  int threads{0};
  std::string shard;  // "i/n"
  std::string grid;   // "X,ETA,G,S"
  bool json{false};
  bool quiet{false};
};

struct MergeOptions {
  std::vector<std::string> shards;
  std::string output;
  bool json{false};
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// "i/n" with 0 ≤ i < n ≤ 100000.
bool parse_shard(const std::string& text, int& index, int& count) {
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) return false;
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  for (const std::string* s : {&a, &b}) {
    if (s->size() > 6 || s->find_first_not_of("0123456789") != std::string::npos) return false;
  }
  index = std::stoi(a);
  count = std::stoi(b);
  return count >= 1 && count <= 100000 && index < count;
}

std::string settings_text(const models::EngineConfig& cfg, const offline::RingTableGrid& grid) {
  const offline::SapphireModelOptions so;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "ring tables: %s; sections: %d face nodes, %s boundary, tolerance %.6g; "
                "sapphire reduced model: mesh %d x %d x %d, zones %d x %d on the ring band + gas "
                "pattern, grid stride %d, wall stride %d, step %.6g s, error target %.6g, "
                "T_ref at the design point",
                offline::ring_table_grid_text(grid).c_str(), cfg.numerics.nodes_across,
                cfg.numerics.boundary.c_str(), cfg.numerics.tolerance, cfg.sapphire.mesh_n_theta,
                cfg.sapphire.mesh_n_z, cfg.sapphire.mesh_n_r, so.zones.n_theta, so.zones.n_z,
                so.grid_stride, so.wall_stride, so.rom.step_s, so.rom.error_target);
  return buf;
}

// Fails now, not after the solves, if the output cannot be written.
bool writable(const std::string& partial) {
  std::FILE* f = std::fopen(partial.c_str(), "wb");
  if (f == nullptr) return false;
  std::fclose(f);
  return true;
}

int run_tables(const TablesOptions& o) {
  const char* me = "ringguard tables";
  if (o.config.empty() || o.output.empty()) {
    std::fprintf(stderr, "%s: --config and --output are required (or `tables merge`)\n", me);
    return 2;
  }
  models::EngineConfig cfg;
  if (!load_config(me, o.config, cfg)) return 2;
  if (!cfg.sapphire.enabled) {
    std::fprintf(stderr,
                 "%s: %s has no sapphire cylinder ([sapphire] enabled = true is needed: the "
                 "artefact carries its reduced thermal model; tools/config/README.md)\n",
                 me, o.config.c_str());
    return 2;
  }
  int index = 0, count = 1;
  const bool sharded = !o.shard.empty();
  if (sharded && !parse_shard(o.shard, index, count)) {
    std::fprintf(stderr, "%s: --shard %s (accepted: i/n, whole numbers, 0 <= i < n <= 100000)\n",
                 me, o.shard.c_str());
    return 2;
  }
  offline::RingTableGrid grid;
  if (!o.grid.empty() && !parse_table_grid(o.grid, grid)) {
    std::fprintf(stderr, "%s: --grid %s (accepted: %s)\n", me, o.grid.c_str(),
                 table_grid_accepted().c_str());
    return 2;
  }
  if (o.threads < 0 || o.threads > 1024) {
    std::fprintf(stderr, "%s: --threads %d (accepted: 0 = all cores, 1 … 1024)\n", me, o.threads);
    return 2;
  }
  const std::string hash = config::config_hash(cfg);
  const std::string partial = o.output + ".partial";
  if (!writable(partial)) {
    std::fprintf(stderr, "%s: cannot write %s (folder missing or not writable)\n", me,
                 partial.c_str());
    return 3;
  }
  const auto drop_partial = [&partial] { std::remove(partial.c_str()); };

  offline::ArtefactMetadata meta;
  meta.config_hash = hash;
  meta.solver_settings = settings_text(cfg, grid);
  meta.generator = "ringguard tables";
  meta.generator_version = kVersion;
  const auto t_start = Clock::now();
  double tables_s = 0.0, sapphire_s = 0.0;
  offline::RingTablePart part;
  models::RingTables tables;
  std::vector<offline::ArtefactDataset> common;
  int stage = 2;
  try {
    tables = offline::ring_table_layout(grid);  // checks the grid
    offline::ring_table_constants(cfg, grid, tables);
    stage = 4;
    Progress bar(!o.quiet, sharded ? "ring tables, shard " + o.shard : std::string("ring tables"),
                 5);
    const auto t0 = Clock::now();
    part = offline::generate_ring_table_part(
        cfg, grid, index, count,
        [&bar](const offline::RingTableProgress& p) { bar(p.done, p.total); }, o.threads);
    bar(part.solves, part.solves);
    tables_s = seconds_since(t0);
    if (index == 0) {
      const auto t1 = Clock::now();
      Progress notes(!o.quiet, "");
      notes.note("sapphire model: cycle-averaged gas side");
      const offline::GasSideCycle gas = offline::gas_side_cycle(cfg);
      offline::SapphireModel model = offline::build_sapphire_model(
          offline::sapphire_model_setup(cfg, gas),
          [&notes](const std::string& s) { notes.note("sapphire model: " + s); });
      notes.note("ring estimator data: ring FE compliance, dry fit, distortion");
      const models::RingEstimatorData est = offline::make_ring_estimator_data(cfg);
      common = offline::artefact_common_datasets(cfg, *model.online, model.rom.camera_period_steps,
                                                 offline::sapphire_drive(cfg, model), tables, est);
      sapphire_s = seconds_since(t1);
    }
  } catch (const std::exception& e) {
    drop_partial();
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return stage;
  }
  offline::ArtefactWriteSummary summary;
  try {
    meta.solver_settings = offline::artefact_settings_text(meta, cfg);
    if (sharded) {
      offline::write_table_shard(partial, part, grid, meta, common);
    } else {
      offline::assemble_ring_tables(std::span<const offline::RingTablePart>(&part, 1), tables);
      for (auto& d : offline::ring_face_datasets(tables)) common.push_back(std::move(d));
      summary = offline::write_artefact_datasets(partial, common, meta);
    }
    std::filesystem::rename(partial, o.output);
  } catch (const std::exception& e) {
    drop_partial();
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return 3;
  }
  const auto file_bytes = std::filesystem::file_size(o.output);
  const double wall_s = seconds_since(t_start);
  if (o.json) {
    std::printf(
        "{\"output\": \"%s\", \"kind\": \"%s\", \"config\": \"%s\", \"config_hash\": \"%s\", "
        "\"shard\": [%d, %d], \"grid\": \"%s\", \"solves\": %zu, \"warnings\": %zu, "
        "\"file_bytes\": %ju, \"data_bytes\": %ju, \"checksum\": \"%s\", "
        "\"timing_s\": {\"ring_tables\": %.3f, \"sapphire_and_rest\": %.3f, \"total\": %.3f}}\n",
        o.output.c_str(), sharded ? "shard" : "artefact", o.config.c_str(), hash.c_str(), index,
        count, offline::ring_table_grid_text(grid).c_str(), part.solves, part.warnings,
        static_cast<std::uintmax_t>(file_bytes), static_cast<std::uintmax_t>(summary.data_bytes),
        sharded ? "" : models::checksum_hex(summary.checksum).c_str(), tables_s, sapphire_s,
        wall_s);
    return 0;
  }
  std::printf("%s (%s): %s %s\n", cfg.name.c_str(), hash.c_str(),
              sharded ? "ring-table shard" : "artefact", o.output.c_str());
  if (sharded)
    std::printf("  shard             %d/%d%s\n", index, count,
                index == 0 ? " (carries the sapphire model and the common data)" : "");
  std::printf("  ring tables       %s\n", offline::ring_table_grid_text(grid).c_str());
  std::printf("  section solves    %zu (%zu not converged, values used), %.1f s\n", part.solves,
              part.warnings, tables_s);
  if (index == 0) std::printf("  sapphire etc.     %.1f s\n", sapphire_s);
  std::printf("  file              %ju bytes (%.2f MiB)%s\n",
              static_cast<std::uintmax_t>(file_bytes), static_cast<double>(file_bytes) / 1048576.0,
              sharded ? "" : (", checksum " + models::checksum_hex(summary.checksum)).c_str());
  std::printf("  wall time         %.1f s\n", wall_s);
  return 0;
}

int run_merge(const MergeOptions& o) {
  const char* me = "ringguard tables merge";
  const std::string partial = o.output + ".partial";
  if (!writable(partial)) {
    std::fprintf(stderr, "%s: cannot write %s (folder missing or not writable)\n", me,
                 partial.c_str());
    return 3;
  }
  offline::ArtefactWriteSummary summary;
  try {
    summary = offline::merge_table_shards(o.shards, partial);
  } catch (const std::invalid_argument& e) {
    std::remove(partial.c_str());
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::remove(partial.c_str());
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return 3;
  }
  try {
    std::filesystem::rename(partial, o.output);
  } catch (const std::exception& e) {
    std::remove(partial.c_str());
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return 3;
  }
  const auto file_bytes = std::filesystem::file_size(o.output);
  if (o.json) {
    std::printf(
        "{\"output\": \"%s\", \"kind\": \"artefact\", \"shards\": %zu, \"file_bytes\": %ju, "
        "\"data_bytes\": %ju, \"checksum\": \"%s\"}\n",
        o.output.c_str(), o.shards.size(), static_cast<std::uintmax_t>(file_bytes),
        static_cast<std::uintmax_t>(summary.data_bytes),
        models::checksum_hex(summary.checksum).c_str());
    return 0;
  }
  std::printf("artefact %s from %zu shards: %ju bytes (%.2f MiB), checksum %s\n", o.output.c_str(),
              o.shards.size(), static_cast<std::uintmax_t>(file_bytes),
              static_cast<double>(file_bytes) / 1048576.0,
              models::checksum_hex(summary.checksum).c_str());
  return 0;
}

}  // namespace

void add_tables(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<TablesOptions>();
  auto merge = std::make_shared<MergeOptions>();
  CLI::App* sub = app.add_subcommand(
      "tables",
      "Generate the artefact the daemon loads (HDF5, schema " +
          std::string(models::kArtefactSchemaName) + " " +
          std::to_string(models::kArtefactSchemaMajor) + "." +
          std::to_string(models::kArtefactSchemaMinor) +
          ", layout in models/include/ringguard/models/artefact_schema.hpp): the ring tables "
          "over the operating envelope, the estimator's ring data, lubricant tables and the "
          "sapphire reduced model. Parallel on all cores (TBB); progress with ETA on stderr; "
          "the same inputs give the same datasets. With --shard i/n only part i of n of the "
          "ring-table work, written as a shard file (not loadable by the daemon) for `tables "
          "merge`; shard 0 also computes the sapphire model and the rest once.\n"
          "Exit codes: 0 done, 2 bad configuration or options, 3 output not writable, 4 a "
          "solve failed.");
  sub->add_option("-c,--config", opts->config,
                  "engine configuration TOML with [sapphire] enabled (tools/config/README.md)")
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opts->output, "artefact (or shard) HDF5 file to write");
  sub->add_option("--threads", opts->threads,
                  "worker threads, 1 … 1024 (default 0: all cores); the contents do not depend "
                  "on it");
  sub->add_option("--shard", opts->shard,
                  "i/n: compute part i (0-based) of n of the ring tables, e.g. 0/4 … 3/4, and "
                  "write a shard file");
  sub->add_option("--grid", opts->grid,
                  "ring-table grid film_nodes,supply_nodes,gas_intervals,squeeze_intervals "
                  "(default " +
                      table_grid_text(offline::RingTableGrid{}) +
                      "; offline/ring_tables.hpp RingTableGrid)");
  sub->add_flag("--json", opts->json, "print the summary as JSON on stdout");
  sub->add_flag("-q,--quiet", opts->quiet, "no progress on stderr");

  CLI::App* m = sub->add_subcommand(
      "merge",
      "Join the shard files of `ringguard tables --shard i/n` (every i of one n exactly once, "
      "same configuration hash, grid and version) into the artefact, dataset for dataset what "
      "the unsharded run writes.\n"
      "Exit codes: 0 done, 2 shards missing, doubled, damaged or from different set-ups "
      "(the message says which), 3 output not writable.");
  m->add_option("shards", merge->shards, "shard files, any order")
      ->required()
      ->check(CLI::ExistingFile);
  m->add_option("-o,--output", merge->output, "artefact HDF5 file to write")->required();
  m->add_flag("--json", merge->json, "print the summary as JSON on stdout");
  m->callback([merge, &exit_code] { exit_code = run_merge(*merge); });

  sub->callback([opts, m, &exit_code] {
    if (m->parsed()) return;
    exit_code = run_tables(*opts);
  });
}

}  // namespace ringguard::cli
