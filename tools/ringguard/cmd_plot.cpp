// `ringguard plot`: figures of a `ringguard cycle` result or a `ringguard thermal` file, drawn by
// tools/plot/ringguard_plot.py with matplotlib through /usr/bin/python3 (Debian's
// python3-matplotlib/h5py/numpy are visible to that interpreter only). The script's path is
// compiled in (the source tree's tools/plot/); RINGGUARD_PLOT_SCRIPT overrides it.
// Exit codes: the script's (0 written, 2 bad input), 3 when Python or the script is missing.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "commands.hpp"

namespace ringguard::cli {

namespace {

struct PlotOptions {
  std::string input;
  std::string output_dir;
  double crank_deg = -1.0;
};

int run_plot(const PlotOptions& o) {
  const char* python = "/usr/bin/python3";
  const char* env = std::getenv("RINGGUARD_PLOT_SCRIPT");
  const std::string script = env != nullptr ? env : RINGGUARD_PLOT_SCRIPT;
  if (access(python, X_OK) != 0) {
    std::fprintf(stderr, "ringguard plot: %s not found (run tools/setup)\n", python);
    return 3;
  }
  if (access(script.c_str(), R_OK) != 0) {
    std::fprintf(stderr, "ringguard plot: plot script %s not found (set RINGGUARD_PLOT_SCRIPT)\n",
                 script.c_str());
    return 3;
  }
  std::vector<std::string> args{python, script, o.input, "-o", o.output_dir};
  if (o.crank_deg >= 0.0) {
    args.emplace_back("--crank-deg");
    args.emplace_back(std::to_string(o.crank_deg));
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("ringguard plot: fork");
    return 3;
  }
  if (pid == 0) {
    execv(python, argv.data());
    std::perror("ringguard plot: exec /usr/bin/python3");
    _exit(3);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 3;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 3;
}

}  // namespace

void add_plot(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<PlotOptions>();
  CLI::App* sub = app.add_subcommand(
      "plot",
      "PNG figures (matplotlib via /usr/bin/python3) of a `ringguard cycle` result: film vs "
      "crank angle, film around the ring, regime map, bore wear map, bore film at top-ring "
      "reversal; or of a `ringguard thermal` file: FE vs reduced-model histories, bore "
      "temperature, through-wall dT and stress maps.");
  sub->add_option("input", opts->input, "HDF5 file of `ringguard cycle` or `ringguard thermal`")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opts->output_dir, "folder to write the PNG files into")
      ->required();
  sub->add_option("--crank-deg", opts->crank_deg,
                  "crank angle (deg, 0-720) of the film-around-the-ring figure; default: where "
                  "the cycle's minimum film is")
      ->check(CLI::Range(0.0, 720.0));
  sub->callback([opts, &exit_code] { exit_code = run_plot(*opts); });
}

}  // namespace ringguard::cli
