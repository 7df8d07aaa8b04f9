// demcrete ballistic-limit SCENARIO.toml --vary missile.velocity_m_s|missile.mass_kg --range LO,HI
//                          [--tolerance 0.02] [--max-duration-s T] [--threads N] [--out DIR]
//                          [--set KEY=VALUE]... [--quiet]
// Bisection on impact runs that stop by their own rule (the missile at rest or moving
// back for 1 ms: not perforated; its tail past the rear face: perforated), each run a
// point of a sweep folder, so that the search started again replays its finished runs
// (docs/sweeps.md, "Ballistic limit"). A run that ends with the missile still moving
// in is undecided: with --max-duration-s it is run again for twice as long, up to T.
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/core.h>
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
#include "point_runs.hpp"
#include "scenario/interrupt.hpp"
#include "scenario/scenarios.hpp"
#include "sweep_points.hpp"

namespace demcrete::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kManifestName = "ballistic.json";

struct BallisticOptions {
  std::string scenario;
  std::string key;
  std::string range;
  double tolerance = 0.02;
  double max_duration_s = 0.0;  // 0: undecided runs are not run longer
  std::vector<std::string> sets;
  std::string out;
  int threads = 0;
  bool quiet = false;
};

// Stopped by a signal: the run it was waiting for has checkpointed.
struct Stopped {
  int signal;
};

// A value as its folder and --set show it: 6 significant digits, read back as
// the value run, so the name and the run agree exactly.
std::string value_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

class Search {
 public:
  Search(const BallisticOptions& o, fs::path folder, int threads)
      : o_(o), folder_(std::move(folder)), threads_(threads) {}

  // Runs (or replays) the point at `text`; true when the missile perforated. A
  // run that ends undecided (the missile still moving in: summary.json's
  // `outcome`) is run again for twice its duration, up to --max-duration-s, as
  // a point of its own; the longest run stands for the value, and one still
  // undecided counts as not perforated.
  bool perforates(const std::string& text) {
    SweepPoint p = point(text, "");
    json s = run(p, false);
    while (outcome(s) == "undecided" && o_.max_duration_s > 0.0) {
      const double ran = s.value("simulated_time_s", 0.0);
      if (!(ran > 0.0 && ran < o_.max_duration_s * (1.0 - 1e-9))) break;
      const std::string longer = value_text(std::min(2.0 * ran, o_.max_duration_s));
      if (!o_.quiet)
        std::printf("  %s = %s: undecided at t = %.4g s (the missile still moving in at %.3g m/s): again for %s s\n",
                    o_.key.c_str(), text.c_str(), ran, s.value("missile_final_velocity_m_s", 0.0), longer.c_str());
      p = point(text, longer);
      s = run(p, true);
    }
    const std::string end = outcome(s);
    if (end == "undecided") undecided_.push_back(std::stod(text));
    const bool perforated = end == "perforated";
    if (!o_.quiet) {
      if (end == "undecided")
        std::printf("  %s = %s: undecided, counted as not perforated (at t = %.4g s the missile was %.4g mm in and "
                    "still moving in at %.3g m/s)\n",
                    o_.key.c_str(), text.c_str(), s.value("simulated_time_s", 0.0), 1e3 * s.value("max_penetration_m", 0.0),
                    s.value("missile_final_velocity_m_s", 0.0));
      else
        std::printf("  %s = %s: %s (maximum penetration %.4g mm, residual velocity %.4g m/s)\n", o_.key.c_str(),
                    text.c_str(), perforated ? "perforated" : "not perforated", 1e3 * s.value("max_penetration_m", 0.0),
                    s.value("residual_velocity_m_s", 0.0));
    }
    std::fflush(stdout);
    return perforated;
  }

  // sweep.csv over the runs made, in increasing value.
  void write_table() const {
    std::vector<SweepPoint> sorted = points_;
    std::sort(sorted.begin(), sorted.end(), [](const SweepPoint& a, const SweepPoint& b) {
      return std::stod(a.values[0]) < std::stod(b.values[0]);
    });
    sorted.erase(std::unique(sorted.begin(), sorted.end(),
                             [](const SweepPoint& a, const SweepPoint& b) { return a.name == b.name; }),
                 sorted.end());
    VariedKey k{o_.key, {}};
    for (const SweepPoint& p : sorted) k.values.push_back(p.values[0]);
    write_text_atomically((folder_ / "sweep.csv").string(), collect_sweep(folder_, {k}, sorted).csv);
  }

  std::size_t runs() const { return runs_; }
  // The values whose longest run was undecided, in the order run.
  const std::vector<double>& undecided() const { return undecided_; }

 private:
  // The point of value `text`, with the scenario's duration (`duration` empty) or that one.
  SweepPoint point(const std::string& text, const std::string& duration) const {
    SweepPoint p;
    p.name = o_.key + "-" + text;
    p.sets = {o_.key + "=" + text};
    p.values = {text};
    if (!duration.empty()) {
      p.name += "-duration_s-" + duration;
      p.sets.push_back("simulation.duration_s=" + duration);
    }
    return p;
  }

  // summary.json's outcome; a summary written before it existed: as then, a run
  // not perforated counts as not perforated.
  static std::string outcome(const json& s) {
    if (s.contains("outcome")) return s["outcome"].get<std::string>();
    return s.value("perforated", false) ? "perforated" : "not_perforated";
  }

  // Runs (or replays) point p and returns its summary; `longer`: p is a longer
  // run of the value last run, which it replaces in the table.
  json run(const SweepPoint& p, bool longer) {
    const std::string& text = p.values[0];
    const fs::path dir = folder_ / p.name;
    const PointState state = point_state(dir);
    ++runs_;
    keep(p, longer);
    if (state != PointState::kDone) {
      const auto args = point_command(dir, state, o_.scenario, o_.sets, p.sets, threads_);
      if (!o_.quiet) std::printf("  %s = %s: %s\n", o_.key.c_str(), text.c_str(), state == PointState::kResumable ? "continued" : "running");
      std::fflush(stdout);
      const pid_t child = spawn_point(args, folder_ / "logs" / (p.name + ".log"));
      int status = 0;
      bool forwarded = false;
      while (::waitpid(child, &status, WNOHANG) == 0) {
        if (interrupt_signal() != 0 && !forwarded) {
          ::kill(child, interrupt_signal());
          forwarded = true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      const int code = exit_code(status);
      if (forwarded || code == 130 || code == 143) throw Stopped{interrupt_signal() != 0 ? interrupt_signal() : code - 128};
      if (code != 0)
        throw std::runtime_error("the run at " + o_.key + " = " + text + " failed with exit status " +
                                 std::to_string(code) + " (" + (folder_ / "logs" / (p.name + ".log")).string() + ")");
    }
    const json s = json::parse(read_input_file((dir / "summary.json").string(), bounds::kMaxScenarioBytes, "summary"));
    if (!s.contains("perforated")) throw InputError(o_.scenario, -1, "is not an impact scenario (no perforation in its summary)");
    return s;
  }

  void keep(const SweepPoint& p, bool longer) {
    if (longer && !points_.empty())
      points_.back() = p;
    else
      points_.push_back(p);
  }

  const BallisticOptions& o_;
  fs::path folder_;
  int threads_;
  std::vector<SweepPoint> points_;  // the longest run of each value, in the order run
  std::size_t runs_ = 0;            // runs made or replayed, the longer ones included
  std::vector<double> undecided_;
};

int ballistic_limit(const BallisticOptions& o) {
  return with_exit_status([&]() -> int {
    if (o.key != "missile.velocity_m_s" && o.key != "missile.mass_kg")
      throw InputError("--vary", -1, "the ballistic limit is searched on missile.velocity_m_s or missile.mass_kg");
    const std::size_t comma = o.range.find(',');
    double lo = 0.0;
    double hi = 0.0;
    try {
      if (comma == std::string::npos) throw std::invalid_argument("no comma");
      std::size_t used = 0;
      lo = std::stod(o.range.substr(0, comma), &used);
      if (used != comma) throw std::invalid_argument("trailing text");
      hi = std::stod(o.range.substr(comma + 1), &used);
      if (used != o.range.size() - comma - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw InputError("--range", -1, "expected LO,HI (two numbers), got '" + o.range.substr(0, 60) + "'");
    }
    if (!(lo > 0.0 && hi > lo && std::isfinite(hi)))
      throw InputError("--range", -1, "expected 0 < LO < HI, got " + o.range.substr(0, 60));
    if (!(o.tolerance > 0.0 && o.tolerance <= 0.5))
      throw InputError("--tolerance", -1, "expected a relative bracket width in (0, 0.5]");
    if (!(o.max_duration_s >= 0.0 && std::isfinite(o.max_duration_s)))
      throw InputError("--max-duration-s", -1, "expected a duration in s (> 0)");
    for (const std::string& s : o.sets)
      if (s.substr(0, s.find('=')) == o.key) throw InputError("--set", -1, o.key + " is searched: do not set it");
    const std::string text = read_input_file(o.scenario, bounds::kMaxScenarioBytes, "scenario file");
    std::string name;
    for (const double v : {lo, hi}) {  // both ends checked before any work
      std::vector<std::string> sets = o.sets;
      sets.push_back(o.key + "=" + value_text(v));
      const Scenario scenario = load_scenario_file(o.scenario, sets);
      if (scenario.params.simulation.type != "impact")
        throw InputError(o.scenario, -1, "the ballistic limit needs an impact scenario (simulation.type = \"impact\")");
      check_run(scenario);
      name = scenario.params.simulation.name;
      if (o.max_duration_s > 0.0) {  // the longest run it may ask for, checked as well
        const SimulationParams& sim = scenario.params.simulation;
        if (sim.steps > 0)
          throw InputError("--max-duration-s", -1,
                           "runs longer by simulation.duration_s, and this scenario's runs are set by simulation.steps");
        if (sim.duration_s > 0.0 && !(o.max_duration_s > sim.duration_s))
          throw InputError("--max-duration-s", -1,
                           fmt::format("expected more than the runs' simulation.duration_s ({:g} s), got {:g} s",
                                       sim.duration_s, o.max_duration_s));
        sets.push_back("simulation.duration_s=" + value_text(o.max_duration_s));
        check_run(load_scenario_file(o.scenario, sets));
      }
    }
    const std::string leaf = o.key.substr(o.key.find('.') + 1);
    const fs::path folder = o.out.empty() ? fs::path("out") / (name + "-ballistic-" + leaf) : fs::path(o.out);
    const json manifest = {{"scenario", fs::absolute(o.scenario).string()}, {"scenario_text", text},
                           {"set", o.sets},          {"key", o.key},
                           {"range", o.range},       {"tolerance", o.tolerance}};
    const auto lock = claim_sweep_folder(folder, kManifestName, manifest, {"scenario_text", "set", "key", "range", "tolerance"});
    const int threads = o.threads > 0 ? o.threads : omp_get_num_procs();
    if (!o.quiet) std::printf("demcrete: ballistic limit on %s in [%s, %s], tolerance %g, in %s\n", o.key.c_str(),
                              value_text(lo).c_str(), value_text(hi).c_str(), o.tolerance, folder.c_str());
    std::fflush(stdout);

    install_interrupt_handlers();
    Search search(o, folder, threads);
    json result = {{"key", o.key}, {"range", {lo, hi}}, {"tolerance", o.tolerance}};
    result["max_duration_s"] = o.max_duration_s > 0.0 ? json(o.max_duration_s) : json(nullptr);
    try {
      std::string lo_text = value_text(lo);
      std::string hi_text = value_text(hi);
      const bool lo_perforates = search.perforates(lo_text);
      const bool hi_perforates = lo_perforates || search.perforates(hi_text);
      if (lo_perforates || !hi_perforates) {
        result["limit"] = nullptr;
        result["outcome"] = lo_perforates ? "below the range: perforated at LO" : "above the range: not perforated at HI";
      } else {
        // Invariant: not perforated at lo, perforated at hi.
        while ((std::stod(hi_text) - std::stod(lo_text)) > o.tolerance * 0.5 * (std::stod(hi_text) + std::stod(lo_text))) {
          const std::string mid = value_text(0.5 * (std::stod(lo_text) + std::stod(hi_text)));
          if (mid == lo_text || mid == hi_text) break;  // 6 digits reached
          (search.perforates(mid) ? hi_text : lo_text) = mid;
        }
        const double l = std::stod(lo_text);
        const double h = std::stod(hi_text);
        result["limit"] = 0.5 * (l + h);
        result["bracket"] = {l, h};
        result["relative_half_width"] = (h - l) / (h + l);
        result["outcome"] = "bracketed";
        // Counted as not perforated though still moving in when its run ended: the
        // limit may lie below the bracket's low end.
        result["low_end_undecided"] =
            std::find(search.undecided().begin(), search.undecided().end(), l) != search.undecided().end();
      }
    } catch (const Stopped& s) {
      search.write_table();
      std::fprintf(stderr, "demcrete: ballistic limit stopped by %s after %zu runs; continue with the same command\n",
                   signal_name(s.signal), search.runs());
      return 128 + s.signal;
    }
    result["runs"] = search.runs();
    result["undecided"] = search.undecided();
    search.write_table();
    write_text_atomically((folder / "ballistic_limit.json").string(), result.dump(2) + "\n");
    make_plots("plot_sweep.py", folder, o.quiet);
    if (result["limit"].is_null()) {
      std::printf("ballistic limit: %s: %s\n", o.key.c_str(), result["outcome"].get<std::string>().c_str());
      return 1;
    }
    std::printf("ballistic limit: %s = %.6g (bracket %.6g to %.6g, %zu runs); %s\n", o.key.c_str(),
                result["limit"].get<double>(), result["bracket"][0].get<double>(), result["bracket"][1].get<double>(),
                search.runs(), (folder / "ballistic_limit.json").c_str());
    if (result["low_end_undecided"].get<bool>())
      std::printf("note: at the low end the missile was still moving in when its run ended: the limit may be lower "
                  "(--max-duration-s runs such runs longer)\n");
    return 0;
  });
}

}  // namespace

void add_ballistic_command(CLI::App& app, int& status) {
  auto options = std::make_shared<BallisticOptions>();
  CLI::App* cmd = app.add_subcommand("ballistic-limit", "Bisect the missile's velocity or mass for the perforation limit");
  cmd->add_option("scenario", options->scenario, "Impact scenario file (TOML)")->required();
  cmd->add_option("--vary", options->key, "missile.velocity_m_s or missile.mass_kg")->required();
  cmd->add_option("--range", options->range, "LO,HI: not perforated at LO, perforated at HI")->required();
  cmd->add_option("--tolerance", options->tolerance, "Stop when the bracket is narrower than this fraction of its middle (default 0.02)");
  cmd->add_option("--max-duration-s", options->max_duration_s,
                  "Run a run that ends with the missile still moving in again for twice as long, up to this "
                  "simulated time (s; default: not at all, such a run counts as not perforated)");
  cmd->add_option("--set", options->sets, "Override a scenario key in every run: --set section.key=VALUE (repeatable)");
  cmd->add_option("--out", options->out, "The search's folder (default out/<scenario name>-ballistic-<key>); started again, it continues");
  cmd->add_option("--threads", options->threads, "Threads of each run (default: all cores)")->check(CLI::Range(0, 65536));
  cmd->add_flag("--quiet", options->quiet, "No progress lines");
  cmd->callback([options, &status]() { status = ballistic_limit(*options); });
}

}  // namespace demcrete::app
