// demcrete run [SCENARIO.toml] [--out DIR] [--set KEY=VALUE]... [--threads N] [--quiet]  (SPEC 7)
// demcrete run --restart DIR [--threads N] [--quiet]: continues a stopped run from its checkpoint.
#include <omp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/scenario.hpp"
#include "scenario/default_scenario.hpp"
#include "scenario/interrupt.hpp"
#include "scenario/scenarios.hpp"

namespace demcrete::app {

namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  int threads = 0;
  bool quiet = false;
  bool keys = false;
  std::string restart;  // a run folder (or one of its checkpoint files) to continue
};

bool empty_or_missing(const fs::path& p) {
  std::error_code ec;
  return !fs::exists(p, ec) || (fs::is_directory(p, ec) && fs::is_empty(p, ec));
}

// Never destroys earlier results: an explicit --out must be new or empty; the
// default out/<name> moves on to out/<name>-2, -3, ... and says so.
fs::path choose_output_folder(const RunOptions& o, const std::string& name, bool quiet) {
  if (!o.out.empty()) {
    if (!empty_or_missing(o.out))
      throw InputError(o.out, 0,
                       "output folder exists and is not empty; nothing was written: give a new --out or remove it");
    return o.out;
  }
  const fs::path base = fs::path("out") / name;
  if (empty_or_missing(base)) return base;
  for (int k = 2;; ++k) {
    fs::path candidate = base.string() + "-" + std::to_string(k);
    if (empty_or_missing(candidate)) {
      if (!quiet) std::printf("note: %s holds earlier results; writing to %s\n", base.c_str(), candidate.c_str());
      return candidate;
    }
  }
}

// PNG figures of the main curves (SPEC 7) by tools/plot_results.py, with
// Debian's python3-matplotlib; a missing Python is a warning, not a failure.
void make_plots(const fs::path& out, bool quiet) {
  const char* env = std::getenv("DEMCRETE_TOOLS");
  const fs::path tools = env && *env ? fs::path(env) : fs::path(DEMCRETE_TOOLS_DIR);
  const fs::path script = tools / "plot_results.py";
  std::error_code ec;
  if (!fs::exists(script, ec) || !fs::exists("/usr/bin/python3", ec)) {
    if (!quiet) std::fprintf(stderr, "warning: no plots: %s or /usr/bin/python3 not found\n", script.c_str());
    return;
  }
  const std::string command = "/usr/bin/python3 '" + script.string() + "' '" + out.string() + "'" + (quiet ? " --quiet" : "");
  if (std::system(command.c_str()) != 0 && !quiet) std::fprintf(stderr, "warning: plotting failed (%s)\n", command.c_str());
}

// The scenario as given, kept in the checkpoints so that --restart rebuilds the same run.
ScenarioSource scenario_source(const RunOptions& o) {
  ScenarioSource source;
  source.sets = o.sets;
  if (o.scenario.empty()) {
    source.text = default_scenario_toml();
    source.file = "<embedded:" + default_scenario_label() + ">";
    source.directory = fs::absolute(".").string();
    source.default_name = default_scenario_label();
    return source;
  }
  std::ifstream in(o.scenario, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  source.text = text.str();
  source.file = o.scenario;
  const fs::path parent = fs::path(o.scenario).parent_path();
  source.directory = fs::absolute(parent.empty() ? fs::path(".") : parent).string();
  source.default_name = fs::path(o.scenario).stem().string();
  return source;
}

int run(const RunOptions& o) {
  if (o.keys) {
    std::fputs(describe_parameters().c_str(), stdout);
    return 0;
  }
  try {
    const bool restart = !o.restart.empty();
    if (restart && (!o.scenario.empty() || !o.out.empty() || !o.sets.empty()))
      throw InputError("--restart", 0, "takes the scenario, its --set overrides and the folder from the checkpoint; "
                                       "give no scenario, --out or --set with it");
    std::string checkpoint;
    ScenarioSource source;
    if (restart) {
      checkpoint = latest_checkpoint(o.restart);
      source = inspect_checkpoint(checkpoint).source;
    }
    const Scenario scenario =
        restart ? load_scenario_source(source.text, source.file, source.directory, source.default_name, source.sets)
        : o.scenario.empty() ? load_scenario_text(default_scenario_toml(), default_scenario_label(), ".", o.sets)
                             : load_scenario_file(o.scenario, o.sets);
    if (!restart) source = scenario_source(o);
    const int threads = o.threads > 0 ? o.threads : scenario.params.simulation.threads;
    if (threads > 0) omp_set_num_threads(threads);
    const fs::path out = !restart ? choose_output_folder(o, scenario.params.simulation.name, o.quiet)
                         : fs::path(checkpoint).has_parent_path() ? fs::path(checkpoint).parent_path()
                                                                  : fs::path(".");
    std::unique_ptr<PreparedRun> prepared = prepare_run(scenario);  // reads every input: may still refuse
    fs::create_directories(out);
    RunSettings settings;
    settings.out_dir = out.string();
    settings.quiet = o.quiet;
    settings.progress = !o.quiet && isatty(STDERR_FILENO);
    settings.progress_records = !o.quiet && !settings.progress;
    settings.source = source;
    settings.restart_from = checkpoint;
    if (!o.quiet) {
      if (restart)
        std::printf("demcrete: scenario %s (%s), %d threads, continuing from %s\n", scenario.params.simulation.name.c_str(),
                    scenario.file.c_str(), omp_get_max_threads(), checkpoint.c_str());
      else
        std::printf("demcrete: scenario %s (%s), %d threads, results in %s\n", scenario.params.simulation.name.c_str(),
                    scenario.file.c_str(), omp_get_max_threads(), out.c_str());
      std::fflush(stdout);
    }
    install_interrupt_handlers();
    nlohmann::json summary = prepared->run(settings);
    write_text_atomically((out / "summary.json").string(), summary.dump(2) + "\n");
    const int signal = interrupt_signal();
    if (!summary.value("completed", true)) {
      std::fprintf(stderr, "demcrete: stopped by %s at step %lld (t = %.6g s); checkpoint %s; continue with: demcrete run --restart %s\n",
                   signal_name(signal), summary.value("steps", 0LL), summary.value("simulated_time_s", 0.0),
                   summary.value("checkpoint", std::string("none")).c_str(), out.c_str());
      return 128 + signal;
    }
    if (signal != 0) return 128 + signal;  // after the last step: the run is whole, the plots are left out
    make_plots(out, o.quiet);
    return 0;
  } catch (const CheckpointError& e) {
    std::fprintf(stderr, "%s\n", e.formatted().c_str());
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.formatted().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return 1;
  }
}

}  // namespace

void add_run_command(CLI::App& app, int& status) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario (default: the embedded reference scenario)");
  cmd->add_option("scenario", options->scenario, "Scenario file (TOML)");
  cmd->add_option("--out", options->out, "Output folder (default out/<scenario name>); must be new or empty");
  cmd->add_option("--set", options->sets, "Override a scenario key: --set section.key=VALUE (repeatable)");
  cmd->add_option("--threads", options->threads, "OpenMP threads (default: simulation.threads, else all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", options->quiet, "No progress line, no end-of-run report");
  cmd->add_option("--restart", options->restart,
                  "Continue the stopped run in this folder from its latest checkpoint (checkpoint-0.h5, checkpoint-1.h5)");
  cmd->add_flag("--keys", options->keys, "List every scenario key with its type, default and range, and exit");
  cmd->callback([options, &status]() { status = run(*options); });
}

}  // namespace demcrete::app
