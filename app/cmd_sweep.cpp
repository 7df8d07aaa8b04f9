// demcrete sweep SCENARIO.toml --vary KEY=V1,V2,... [--vary ...] [--jobs N] [--threads N]
//                [--out DIR] [--set KEY=VALUE]... [--quiet]
// Runs the scenario once per point of the product of the --vary lists, each point an
// ordinary `demcrete run` folder under the sweep's folder, run as its own process;
// a sweep started again on its folder skips the finished points and continues the
// interrupted ones from their checkpoints (docs/sweeps.md).
#include <fcntl.h>
#include <omp.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "commands.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/input_bounds.hpp"
#include "io/input_file.hpp"
#include "io/scenario.hpp"
#include "plots.hpp"
#include "scenario/interrupt.hpp"
#include "scenario/scenarios.hpp"
#include "sweep_points.hpp"

extern char** environ;

namespace demcrete::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kLockName = ".demcrete-sweep.lock";
constexpr const char* kManifestName = "sweep.json";

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> vary;
  std::vector<std::string> sets;
  std::string out;
  int jobs = 1;
  int threads = 0;
  bool quiet = false;
};

// The sweep's folder, held by a lock file with the holder's pid: a lock whose
// process is gone (a killed sweep) is taken over, a live one refuses the sweep.
class SweepLock {
 public:
  explicit SweepLock(const fs::path& folder) : path_(folder / kLockName) {
    for (int attempt = 0; attempt < 2; ++attempt) {
      const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
      if (fd >= 0) {
        const std::string pid = std::to_string(::getpid()) + "\n";
        if (::write(fd, pid.data(), pid.size()) < 0) {
        }
        ::close(fd);
        return;
      }
      if (errno != EEXIST) throw InputError(folder.string(), -1, "cannot create the sweep's lock file: " + std::string(std::strerror(errno)));
      long holder = 0;
      std::ifstream(path_) >> holder;
      if (holder > 0 && holder != ::getpid() && ::kill(static_cast<pid_t>(holder), 0) == 0)
        throw InputError(folder.string(), -1, "another sweep (pid " + std::to_string(holder) +
                                                  ") is running in this folder; wait for it or choose another --out");
      std::error_code ec;
      fs::remove(path_, ec);  // left by a sweep that was killed
    }
    throw InputError(folder.string(), -1, "cannot take the sweep's lock file");
  }
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;
  ~SweepLock() {
    std::error_code ec;
    fs::remove(path_, ec);
  }

 private:
  fs::path path_;
};

std::string self_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the demcrete executable (/proc/self/exe): " + ec.message());
  return self.string();
}

// What a point's folder holds when the sweep starts.
enum class PointState { kNew, kDone, kResumable, kStale };

PointState point_state(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return PointState::kNew;
  const fs::path summary = dir / "summary.json";
  if (fs::exists(summary, ec)) {
    try {
      const json s = json::parse(read_input_file(summary.string(), bounds::kMaxScenarioBytes, "summary"));
      if (s.value("completed", false)) return PointState::kDone;
    } catch (const std::exception&) {
    }
  }
  if (fs::exists(dir / "checkpoint-0.h5", ec) || fs::exists(dir / "checkpoint-1.h5", ec)) return PointState::kResumable;
  return PointState::kStale;
}

// A folder with neither a finished run nor a checkpoint (a run stopped before its
// first checkpoint): kept aside under a new name, never deleted.
void set_aside(const fs::path& dir) {
  for (int k = 1;; ++k) {
    fs::path aside = dir;
    aside += ".interrupted-" + std::to_string(k);
    std::error_code ec;
    if (fs::exists(aside, ec)) continue;
    fs::rename(dir, aside);
    return;
  }
}

struct Child {
  pid_t pid = 0;
  std::size_t point = 0;
};

pid_t spawn_point(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (std::string& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  // Its own process group: a Ctrl-C at the terminal reaches the sweep alone, which
  // passes it on once (a second SIGINT would end a run without its checkpoint).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &files, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&files);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

int sweep(const SweepOptions& o) {
  try {
    if (o.jobs < 1) throw InputError("--jobs", -1, "must be at least 1");
    const std::vector<VariedKey> varied = parse_vary(o.vary, o.sets);
    const std::vector<SweepPoint> points = sweep_points(varied);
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
    std::error_code ec;
    const bool existed = fs::exists(folder, ec);
    if (existed && !fs::is_directory(folder, ec)) throw InputError(folder.string(), -1, "is not a folder");
    if (existed && !fs::is_empty(folder, ec)) {
      const fs::path m = folder / kManifestName;
      if (!fs::exists(m, ec))
        throw InputError(folder.string(), -1, "is not empty and holds no sweep (no sweep.json); choose another --out");
      json old;
      try {
        old = json::parse(read_input_file(m.string(), bounds::kMaxScenarioBytes * 2, "sweep manifest"));
      } catch (const json::exception&) {
        throw InputError(m.string(), -1, "is damaged; choose another --out");
      }
      if (old.value("scenario_text", std::string()) != text || old.value("set", json::array()) != manifest["set"] ||
          old.value("vary", json::array()) != manifest["vary"])
        throw InputError(folder.string(), -1,
                         "holds another sweep (its scenario text, --set or --vary differ: sweep.json); choose "
                         "another --out");
    }
    fs::create_directories(folder / "logs");
    SweepLock lock(folder);
    write_text_atomically((folder / kManifestName).string(), manifest.dump(2) + "\n");

    const std::string self = self_executable();
    const std::string scenario_path = fs::absolute(o.scenario).string();
    const int total_threads = o.threads > 0 ? o.threads : omp_get_num_procs();
    const int threads = std::max(1, total_threads / o.jobs);
    std::vector<std::size_t> pending;
    std::vector<int> outcome(points.size(), -1);  // exit status of this invocation's run, -1: not run
    std::vector<PointState> state(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      state[k] = point_state(folder / points[k].name);
      if (state[k] == PointState::kDone) continue;
      if (state[k] == PointState::kStale) set_aside(folder / points[k].name);
      pending.push_back(k);
    }
    if (!o.quiet)
      std::printf("demcrete: sweep of %zu points in %s: %zu finished, %zu to run (%d at a time, %d threads each)\n",
                  points.size(), folder.c_str(), points.size() - pending.size(), pending.size(), o.jobs, threads);
    std::fflush(stdout);

    install_interrupt_handlers();
    std::vector<Child> running;
    std::size_t next = 0;
    int forwarded = 0;
    while (next < pending.size() || !running.empty()) {
      const int signal = interrupt_signal();
      if (signal != 0 && forwarded == 0) {
        // Each point checkpoints and stops; the sweep continues them when started again.
        for (const Child& c : running) ::kill(c.pid, signal);
        forwarded = signal;
      }
      while (forwarded == 0 && next < pending.size() && static_cast<int>(running.size()) < o.jobs) {
        const std::size_t k = pending[next++];
        const fs::path dir = fs::absolute(folder / points[k].name);
        std::vector<std::string> args{self, "run"};
        if (state[k] == PointState::kResumable) {
          args.insert(args.end(), {"--restart", dir.string()});
        } else {
          args.insert(args.end(), {scenario_path, "--out", dir.string()});
          for (const std::string& s : o.sets) args.insert(args.end(), {"--set", s});
          for (const std::string& s : points[k].sets) args.insert(args.end(), {"--set", s});
        }
        args.insert(args.end(), {"--quiet", "--threads", std::to_string(threads)});
        running.push_back({spawn_point(args, folder / "logs" / (points[k].name + ".log")), k});
        if (!o.quiet) std::printf("  %s: %s\n", points[k].name.c_str(), state[k] == PointState::kResumable ? "continued" : "started");
        std::fflush(stdout);
      }
      int status = 0;
      const pid_t done = ::waitpid(-1, &status, WNOHANG);
      if (done <= 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      for (std::size_t r = 0; r < running.size(); ++r) {
        if (running[r].pid != done) continue;
        const std::size_t k = running[r].point;
        outcome[k] = exit_code(status);
        if (!o.quiet)
          std::printf("  %s: %s\n", points[k].name.c_str(),
                      outcome[k] == 0 ? "finished"
                      : outcome[k] == 130 || outcome[k] == 143
                          ? "stopped (checkpointed)"
                          : ("failed, exit status " + std::to_string(outcome[k]) + " (logs/" + points[k].name + ".log)")
                                .c_str());
        std::fflush(stdout);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(r));
        break;
      }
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
      std::fprintf(stderr, "demcrete: %zu points did not finish (their logs are in %s)\n", points.size() - table.completed,
                   (folder / "logs").c_str());
      return 1;
    }
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.formatted().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return 1;
  }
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
  cmd->callback([options, &status]() { status = sweep(*options); });
}

}  // namespace demcrete::app
