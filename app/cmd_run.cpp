// demcrete run [SCENARIO.toml] [--out DIR] [--set KEY=VALUE]... [--threads N] [--quiet]  (SPEC 7)
// demcrete run --restart DIR [--threads N] [--quiet]: continues a stopped run from its checkpoint.
// demcrete run --check [SCENARIO.toml] [--set KEY=VALUE]...: the run's checks of its input, nothing more.
#include <omp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <tuple>
#include <utility>

#include "commands.hpp"
#include "core/comm.hpp"
#include "exit_status.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/input_bounds.hpp"
#include "io/input_file.hpp"
#include "io/scenario.hpp"
#include "output_folder.hpp"
#include "plots.hpp"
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
  bool check = false;  // validate only: nothing packed, no folder claimed, nothing written
  std::string restart;  // a run folder (or one of its checkpoint files) to continue
};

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
  source.text = read_input_file(o.scenario, bounds::kMaxScenarioBytes, "scenario file");
  source.file = o.scenario;
  const fs::path parent = fs::path(o.scenario).parent_path();
  source.directory = fs::absolute(parent.empty() ? fs::path(".") : parent).string();
  source.default_name = fs::path(o.scenario).stem().string();
  return source;
}

// The checkpoint a restart continues from (the newest whole one) and the
// scenario it came from. On several ranks rank 0 alone finds and checks it
// (both checkpoints read whole) and sends the others its path and source, or
// what was wrong, which every rank then stops with: each other rank reads only
// the one checkpoint it continues from.
std::pair<std::string, ScenarioSource> newest_checkpoint(const std::string& restart) {
  std::string checkpoint, failure_file, failure;
  RunRecord record;
  if (comm::rank() == 0) {
    try {
      checkpoint = latest_checkpoint(restart, &record);
    } catch (const CheckpointError& e) {
      failure_file = e.file();
      failure = e.what();
    } catch (const std::exception& e) {  // (the folder unreadable: every rank stops alike)
      failure_file = restart;
      failure = e.what();
    }
  }
  if (comm::ranks() > 1) {
    failure = comm::text_of_rank0(failure);
    failure_file = comm::text_of_rank0(failure_file);
  }
  if (!failure.empty()) throw CheckpointError(failure_file, failure);
  ScenarioSource& source = record.source;
  if (comm::ranks() > 1) {
    checkpoint = comm::text_of_rank0(checkpoint);
    for (std::string* text : {&source.text, &source.file, &source.directory, &source.default_name})
      *text = comm::text_of_rank0(*text);
    std::string sets;
    for (const std::string& set : source.sets) sets += set + '\0';
    sets = comm::text_of_rank0(sets);
    source.sets.clear();
    for (std::size_t start = 0, end; (end = sets.find('\0', start)) != std::string::npos; start = end + 1)
      source.sets.push_back(sets.substr(start, end - start));
  }
  return {checkpoint, source};
}

// Threads a rank takes by default: the cores shared out among the ranks on this
// machine (Open MPI says how many; else all ranks are taken to share it).
int default_threads_per_rank() {
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const int on_this_machine = local ? std::max(1, std::atoi(local)) : comm::ranks();
  return std::max(1, omp_get_num_procs() / on_this_machine);
}

int run(const RunOptions& o) {
  if (o.keys) {
    std::fputs(describe_parameters().c_str(), stdout);
    return 0;
  }
  return with_exit_status([&]() -> int {
    const bool restart = !o.restart.empty();
    if (restart && (!o.scenario.empty() || !o.out.empty() || !o.sets.empty()))
      throw InputError("--restart", 0, "takes the scenario, its --set overrides and the folder from the checkpoint; "
                                       "give no scenario, --out or --set with it");
    std::string checkpoint;
    ScenarioSource source;
    if (restart) std::tie(checkpoint, source) = newest_checkpoint(o.restart);
    const Scenario scenario =
        restart ? load_scenario_source(source.text, source.file, source.directory, source.default_name, source.sets)
        : o.scenario.empty() ? load_scenario_text(default_scenario_toml(), default_scenario_label(), ".", o.sets)
                             : load_scenario_file(o.scenario, o.sets);
    if (o.check) {
      // Every check of the input that needs no packing, then stop: no folder, no lock.
      check_run(scenario);
      std::printf("ok: %s (type %s, name %s)\n", scenario.file.c_str(), scenario.params.simulation.type.c_str(),
                  scenario.params.simulation.name.c_str());
      return 0;
    }
    if (!restart) source = scenario_source(o);
    const int threads = o.threads > 0 ? o.threads : scenario.params.simulation.threads;
    if (threads > 0) omp_set_num_threads(threads);
    else if (comm::ranks() > 1) omp_set_num_threads(default_threads_per_rank());
    // On several MPI ranks, rank 0 writes the run's folder; the others step their
    // share of the DEs with their scratch files in a private folder (docs/parallel.md).
    const bool writer = comm::rank() == 0;
    // Claimed before any work (packing included); given back if the run is refused.
    // A restart continues in the folder of its checkpoint.
    std::optional<OutputFolder> claimed;
    bool refused = false;
    try {
      claimed.emplace(!writer ? OutputFolder::scratch()
                      : restart ? OutputFolder::resume(fs::path(checkpoint).has_parent_path()
                                                           ? fs::path(checkpoint).parent_path()
                                                           : fs::path("."))
                                : OutputFolder::claim(o.out, scenario.params.simulation.name, o.quiet));
    } catch (const InputError&) {
      refused = true;
      if (comm::max_over_ranks(1) != 0) throw;  // every rank learns it, and stops with it
    }
    // (On several ranks: the folder refused on one rank stops them all, before any work.)
    if (!refused && comm::max_over_ranks(0) != 0)
      throw InputError(o.out, 0, "the output folder was refused on another MPI rank");
    OutputFolder& folder = *claimed;
    const fs::path& out = folder.path();
    try {
      std::unique_ptr<PreparedRun> prepared = prepare_run(scenario);  // reads every input: may still refuse
      RunSettings settings;
      settings.out_dir = out.string();
      settings.quiet = o.quiet || !writer;
      settings.progress = !settings.quiet && isatty(STDERR_FILENO);
      settings.progress_records = !settings.quiet && !settings.progress;
      settings.source = source;
      settings.restart_from = checkpoint;
      settings.write_files = writer;
      settings.run_dir = comm::text_of_rank0(fs::absolute(out).string());
      if (!writer) {
        install_interrupt_handlers();
        // Stopped by a signal, it stops after the same step as rank 0, which reports it.
        prepared->run(settings);
        folder.abandon();
        return 0;
      }
      if (!o.quiet) {
        if (restart)
          std::printf("demcrete: scenario %s (%s), %d threads, continuing from %s\n",
                      scenario.params.simulation.name.c_str(), scenario.file.c_str(), omp_get_max_threads(),
                      checkpoint.c_str());
        else if (comm::ranks() > 1)
          std::printf("demcrete: scenario %s (%s), %d MPI ranks of %d threads, results in %s\n",
                      scenario.params.simulation.name.c_str(), scenario.file.c_str(), comm::ranks(),
                      omp_get_max_threads(), out.c_str());
        else
          std::printf("demcrete: scenario %s (%s), %d threads, results in %s\n",
                      scenario.params.simulation.name.c_str(), scenario.file.c_str(), omp_get_max_threads(),
                      out.c_str());
        std::fflush(stdout);
      }
      install_interrupt_handlers();
      nlohmann::json summary = prepared->run(settings);
      write_text_atomically((out / "summary.json").string(), summary.dump(2) + "\n");
      const int signal = interrupt_signal();
      if (!summary.value("completed", true)) {
        std::fprintf(stderr,
                     "demcrete: stopped by %s at step %lld (t = %.6g s); checkpoint %s; continue with: demcrete run "
                     "--restart %s\n",
                     signal_name(signal), summary.value("steps", 0LL), summary.value("simulated_time_s", 0.0),
                     summary.value("checkpoint", std::string("none")).c_str(), out.c_str());
        folder.finish();
        return 128 + signal;
      }
      if (signal != 0) {  // after the last step: the run is whole, the plots are left out
        folder.finish();
        return 128 + signal;
      }
      make_plots("plot_results.py", out, o.quiet);
    } catch (const InputError&) {
      if (!restart) folder.abandon();  // the folder goes only if we made it and nothing was written
      throw;
    }
    folder.finish();
    return 0;
  });
}

}  // namespace

void add_run_command(CLI::App& app, int& status) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario (default: the embedded reference scenario)");
  cmd->add_option("scenario", options->scenario, "Scenario file (TOML)");
  cmd->add_option("--out", options->out, "Output folder (default out/<scenario name>); must be new or empty");
  cmd->add_option("--set", options->sets, "Override a scenario key: --set section.key=VALUE (repeatable)");
  cmd->add_option("--threads", options->threads, "OpenMP threads (default: simulation.threads, else all cores)")
      ->check(CLI::Range(0, 65536));
  cmd->add_flag("--quiet", options->quiet, "No progress line, no end-of-run report");
  cmd->add_option("--restart", options->restart,
                  "Continue the stopped run in this folder from its latest checkpoint (checkpoint-0.h5, checkpoint-1.h5)");
  cmd->add_flag("--check", options->check,
                "Check the scenario and its --set overrides as the run would, build and write nothing, and exit "
                "(0: ok, 2: the run's error line)");
  cmd->add_flag("--keys", options->keys, "List every scenario key with its type, default and range, and exit");
  cmd->callback([options, &status]() { status = run(*options); });
}

}  // namespace demcrete::app
