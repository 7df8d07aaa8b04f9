// demcrete sweep SCENARIO.toml --vary KEY=V1,V2,... [--vary ...] [--jobs N] [--threads N]
//                [--out DIR] [--set KEY=VALUE]... [--quiet] [--prepare | --point K | --collect]
// Runs the scenario once per point of the product of the --vary lists, each point an
// ordinary `demcrete run` folder under the sweep's folder, run as its own process;
// a sweep started again on its folder skips the finished points and continues the
// interrupted ones from their checkpoints. --prepare, --point and --collect split a
// sweep over the tasks of a job array (docs/sweeps.md).
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "commands.hpp"
#include "exit_status.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/input_bounds.hpp"
#include "io/input_file.hpp"
#include "io/scenario.hpp"
#include "plots.hpp"
#include "scenario/interrupt.hpp"
#include "point_runs.hpp"
#include "scenario/scenarios.hpp"
#include "sweep_points.hpp"

namespace demcrete::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kManifestName = "sweep.json";

struct Child {
  pid_t pid = 0;
  std::size_t point = 0;
  std::unique_ptr<SweepLock> lock;  // the point's, held while it runs
};

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> vary;
  std::vector<std::string> sets;
  std::string out;
  int jobs = 1;
  int threads = 0;
  bool quiet = false;
  bool prepare = false;  // write the folder and its manifest, list the points, run nothing
  int point = 0;         // run this point alone (1-based; 0: every point)
  bool collect = false;  // run nothing: sweep.csv and the plots from the points finished
};

int sweep(const SweepOptions& o) {
  return with_exit_status([&]() -> int {
    if (o.jobs < 1) throw InputError("--jobs", -1, "must be at least 1");
    if (o.prepare + (o.point != 0) + o.collect > 1)
      throw InputError("--prepare, --point, --collect", -1, "give at most one of them");
    if (o.point != 0 && o.jobs != 1) throw InputError("--point", -1, "runs one point: --jobs does not apply");
    const std::vector<VariedKey> varied = parse_vary(o.vary, o.sets);
    const std::vector<SweepPoint> points = sweep_points(varied);
    if (o.point < 0 || static_cast<std::size_t>(o.point) > points.size())
      throw InputError("--point", -1, "must be from 1 to " + std::to_string(points.size()) + ", this sweep's points");
    const std::string text = read_input_file(o.scenario, bounds::kMaxScenarioBytes, "scenario file");
    // Every point is checked as `demcrete run --check` would, before any work.
    std::string name;
    for (const SweepPoint& p : points) {
      std::vector<std::string> sets = o.sets;
      sets.insert(sets.end(), p.sets.begin(), p.sets.end());
      const Scenario scenario = load_scenario_file(o.scenario, sets);
      check_run(scenario);
      name = scenario.params.simulation.name;
    }
    const fs::path folder = o.out.empty() ? fs::path("out") / (name + "-sweep") : fs::path(o.out);
    const json manifest = {{"scenario", fs::absolute(o.scenario).string()},
                           {"scenario_text", text},
                           {"set", o.sets},
                           {"vary", o.vary},
                           {"points", [&] {
                              json names = json::array();
                              for (const SweepPoint& p : points) names.push_back(p.name);
                              return names;
                            }()}};
    const std::vector<std::string> same{"scenario_text", "set", "vary"};
    if (o.prepare) {
      claim_sweep_folder(folder, kManifestName, manifest, same);
      for (std::size_t k = 0; k < points.size(); ++k) std::printf("%zu %s\n", k + 1, points[k].name.c_str());
      return 0;
    }
    // A whole sweep holds the folder; a single point (a job array's task) or a
    // collection needs the folder prepared, and holds only the point it runs.
    std::unique_ptr<SweepLock> lock;
    if (o.point != 0 || o.collect)
      check_sweep_folder(folder, kManifestName, manifest, same);
    else
      lock = claim_sweep_folder(folder, kManifestName, manifest, same);
    const int total_threads = o.threads > 0 ? o.threads : omp_get_num_procs();
    const int threads = std::max(1, total_threads / o.jobs);
    std::vector<std::size_t> pending;
    std::size_t finished = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (point_state(folder / points[k].name) == PointState::kDone) {
        ++finished;
        continue;
      }
      if (!o.collect && (o.point == 0 || k + 1 == static_cast<std::size_t>(o.point))) pending.push_back(k);
    }
    if (!o.quiet && !o.collect)
      std::printf("demcrete: sweep of %zu points in %s: %zu finished, %zu to run (%d at a time, %d threads each)\n",
                  points.size(), folder.c_str(), finished, pending.size(), o.jobs, threads);
    if (o.point != 0 && pending.empty() && !o.quiet)
      std::printf("  %s: already finished\n", points[o.point - 1].name.c_str());
    std::fflush(stdout);

    install_interrupt_handlers();
    std::vector<Child> running;
    bool left_elsewhere = false;  // a point was held by another process
    int failed = 0;
    std::size_t next = 0;
    int forwarded = 0;
    // Stopped by a signal, the sweep starts no other point and waits for those running.
    while ((forwarded == 0 && next < pending.size()) || !running.empty()) {
      const int signal = interrupt_signal();
      if (signal != 0 && forwarded == 0) {
        // Each point checkpoints and stops; the sweep continues them when started again.
        for (const Child& c : running) ::kill(c.pid, signal);
        forwarded = signal;
      }
      while (forwarded == 0 && next < pending.size() && static_cast<int>(running.size()) < o.jobs) {
        const std::size_t k = pending[next++];
        const fs::path dir = folder / points[k].name;
        // The point's state is read under its lock: another process may have run it meanwhile.
        std::unique_ptr<SweepLock> point_lock;
        try {
          point_lock = lock_point(folder, points[k].name);
        } catch (const InputError& e) {
          if (o.point != 0) throw;
          if (!o.quiet) std::printf("  %s: skipped (%s)\n", points[k].name.c_str(), e.what());
          left_elsewhere = true;
          continue;
        }
        const PointState state = point_state(dir);
        if (state == PointState::kDone) continue;
        const std::vector<std::string> args =
            point_command(dir, state, o.scenario, o.sets, points[k].sets, threads);
        const pid_t pid = spawn_point(args, folder / "logs" / (points[k].name + ".log"));
        point_lock->hand_to(pid);
        running.push_back({pid, k, std::move(point_lock)});
        if (!o.quiet) std::printf("  %s: %s\n", points[k].name.c_str(), state == PointState::kResumable ? "continued" : "started");
        std::fflush(stdout);
      }
      if (running.empty()) continue;
      int status = 0;
      const pid_t done = ::waitpid(-1, &status, WNOHANG);
      if (done <= 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      for (std::size_t r = 0; r < running.size(); ++r) {
        if (running[r].pid != done) continue;
        const std::size_t k = running[r].point;
        const int outcome = exit_code(status);
        if (outcome != 0 && outcome != 130 && outcome != 143) ++failed;
        if (!o.quiet)
          std::printf("  %s: %s\n", points[k].name.c_str(),
                      outcome == 0 ? "finished"
                      : outcome == 130 || outcome == 143
                          ? "stopped (checkpointed)"
                          : ("failed, exit status " + std::to_string(outcome) + " (logs/" + points[k].name + ".log)")
                                .c_str());
        std::fflush(stdout);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(r));
        break;
      }
    }

    if (o.point != 0) {  // one point: the table is the collection's to write
      if (forwarded != 0) {
        std::fprintf(stderr, "demcrete: point %d stopped by %s; continue with the same command\n", o.point,
                     signal_name(forwarded));
        return 128 + forwarded;
      }
      return failed == 0 ? 0 : 1;
    }
    const SweepTable table = collect_sweep(folder, varied, points);
    write_text_atomically((folder / "sweep.csv").string(), table.csv);
    if (forwarded != 0) {
      std::fprintf(stderr, "demcrete: sweep stopped by %s; %zu of %zu points finished; continue with the same command\n",
                   signal_name(forwarded), table.completed, points.size());
      return 128 + forwarded;
    }
    if (table.completed == points.size()) make_plots("plot_sweep.py", folder, o.quiet);
    if (!o.quiet)
      std::printf("sweep: %zu of %zu points finished; %s\n", table.completed, points.size(),
                  (folder / "sweep.csv").c_str());
    if (table.completed != points.size()) {
      const std::size_t left = points.size() - table.completed;
      std::fprintf(stderr, "demcrete: %zu point%s not finished (logs in %s%s)\n", left, left == 1 ? "" : "s",
                   (folder / "logs").c_str(),
                   left_elsewhere ? "; some are running in another process" : "");
      return 1;
    }
    return 0;
  });
}

}  // namespace

void add_sweep_command(CLI::App& app, int& status) {
  auto options = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run a scenario at every point of a parameter grid, one run folder per point");
  cmd->add_option("scenario", options->scenario, "Scenario file (TOML)")->required();
  cmd->add_option("--vary", options->vary, "A key and its values: --vary section.key=V1,V2,... (repeatable: the grid is the product)")
      ->required();
  cmd->add_option("--set", options->sets, "Override a scenario key at every point: --set section.key=VALUE (repeatable)");
  cmd->add_option("--out", options->out, "The sweep's folder (default out/<scenario name>-sweep); started again, it continues");
  cmd->add_option("--jobs", options->jobs, "Points run at a time (default 1)")->check(CLI::Range(1, 1024));
  cmd->add_option("--threads", options->threads, "Threads in all, shared out among the jobs (default: all cores)")
      ->check(CLI::Range(0, 65536));
  cmd->add_flag("--quiet", options->quiet, "No progress lines");
  cmd->add_flag("--prepare", options->prepare,
                "Write the sweep's folder and manifest, print its points (K NAME, one a line) and run nothing");
  cmd->add_option("--point", options->point,
                  "Run point K alone (1-based, as --prepare lists them) in a prepared folder, e.g. a job array's task")
      ->check(CLI::Range(1, 1000000));
  cmd->add_flag("--collect", options->collect,
                "Run nothing: write sweep.csv and the plots from the points of a prepared folder that have finished");
  cmd->callback([options, &status]() { status = sweep(*options); });
}

}  // namespace demcrete::app
