// demcrete.Simulation (docs/python.md): a scenario's run built as `demcrete run`
// builds it, stepped from Python with the GIL released, its DE arrays seen as
// read-only NumPy views of the engine's own memory.
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <system_error>

#include "analysis/link_statistics.hpp"
#include "bindings.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "laws/link_state.hpp"
#include "scenario/run_session.hpp"
#include "scenario/scenarios.hpp"

namespace demcrete::python {

namespace {

namespace fs = std::filesystem;

// The views hand NumPy the vectors' memory as (n, 3) float64 rows.
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three contiguous doubles");
static_assert(sizeof(Material) == 1 && sizeof(std::uint8_t) == 1, "Material is one byte");

// Steps run between two looks at Python's signals (Ctrl-C): whole steps, so
// the chunking changes no bit.
constexpr std::int64_t kStepsBetweenSignalChecks = 64;

// A folder the run may write into: new or empty, as `demcrete run --out` wants it.
std::string claim_folder(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (!fs::is_directory(path))
    throw InputError("out", -1, quote_input(path) + " cannot be created as a folder; expected a writable path", "out");
  if (!fs::is_empty(path))
    throw InputError("out", -1, quote_input(path) + " is not empty; expected a new or empty folder", "out");
  return fs::absolute(path).string();
}

std::string temporary_folder() {
  std::string pattern = (fs::temp_directory_path() / "demcrete-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder in " + pattern);
  return pattern;
}

class SimulationHandle {
 public:
  SimulationHandle(const ScenarioHandle& scenario, std::optional<int> threads, std::optional<std::string> out)
      : SimulationHandle(scenario, threads, out, "") {}

  // The run a checkpoint (a file, or the newest in a run folder) was written by,
  // continued in its own folder from the checkpoint's state: the same bits as a
  // run never stopped (`demcrete run --restart`).
  static std::unique_ptr<SimulationHandle> from_checkpoint(const std::string& path, std::optional<int> threads) {
    RunRecord record;
    const std::string checkpoint = latest_checkpoint(path, &record);
    const ScenarioSource& source = record.source;
    ScenarioHandle scenario{
        load_scenario_source(source.text, source.file, source.directory, source.default_name, source.sets), source};
    const fs::path parent = fs::path(checkpoint).parent_path();
    return std::unique_ptr<SimulationHandle>(
        new SimulationHandle(scenario, threads, (parent.empty() ? fs::path(".") : parent).string(), checkpoint));
  }

  SimulationHandle(const ScenarioHandle& scenario, std::optional<int> threads, std::optional<std::string> out,
                   const std::string& restart_from) {
    if (threads && *threads < 1) throw py::value_error("threads: expected a count >= 1, got " + std::to_string(*threads));
    threads_ = threads ? *threads : scenario.scenario.params.simulation.threads;
    owns_out_ = !out;
    // A restart continues in the checkpoint's folder, which holds its run.
    out_ = !restart_from.empty() ? fs::absolute(*out).string() : out ? claim_folder(*out) : temporary_folder();
    try {
      RunSettings settings;
      settings.out_dir = out_;
      settings.quiet = true;
      settings.source = scenario.source;
      settings.restart_from = restart_from;
      py::gil_scoped_release release;
      use_threads();
      run_ = prepare_run(scenario.scenario);  // packs (or takes the cached packing) as the CLI does
      run_->begin(settings);
    } catch (...) {
      remove_owned_folder();
      throw;
    }
  }
  ~SimulationHandle() {
    run_.reset();
    remove_owned_folder();
  }
  SimulationHandle(const SimulationHandle&) = delete;
  SimulationHandle& operator=(const SimulationHandle&) = delete;

  std::int64_t step(std::int64_t n) {
    if (n < 0) throw py::value_error("step: n must be >= 0, got " + std::to_string(n));
    Busy busy(*this);
    std::int64_t ran = 0;
    while (ran < n && !run_->done()) {
      const std::int64_t chunk = std::min(n - ran, kStepsBetweenSignalChecks);
      {
        py::gil_scoped_release release;
        use_threads();
        ran += run_->advance(chunk);
      }
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    return ran;
  }

  std::int64_t run(std::optional<double> duration_s, std::int64_t every, const py::object& callback,
                   const py::object& self) {
    if (every < 1) throw py::value_error("run: every must be >= 1, got " + std::to_string(every));
    std::int64_t steps = run_->session().steps_left();
    if (duration_s) {
      if (!(*duration_s >= 0.0) || !std::isfinite(*duration_s))
        throw py::value_error("run: duration_s must be a finite time >= 0 s");
      steps = std::min(steps, static_cast<std::int64_t>(std::ceil(*duration_s / simulation().dt - 1e-9)));
    }
    std::int64_t ran = 0;
    while (ran < steps && !run_->done()) {
      ran += step(std::min(every, steps - ran));
      if (!callback.is_none() && py::bool_(callback(self))) break;
    }
    return ran;
  }

  // The end-of-run outputs for the current state in the run's folder, and
  // summary.json; then, for another folder, a copy of the whole run folder.
  py::object write(const std::optional<std::string>& dir) {
    Busy busy(*this);
    const std::string target = dir ? claim_folder(*dir) : out_;
    std::string text;
    {
      py::gil_scoped_release release;
      const nlohmann::json summary = run_->finish(out_);
      text = summary.dump(2) + "\n";
      write_text_atomically((fs::path(out_) / "summary.json").string(), text);
      if (target != out_) fs::copy(out_, target, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    }
    return py::module_::import("json").attr("loads")(text);
  }

  // A checkpoint of the state now, written in the run's folder; with `dir`, the
  // whole run folder (series.csv, which a restart cuts back to the checkpoint's
  // rows, with it) then copied into `dir`, and the copy's checkpoint returned.
  std::string save_checkpoint(const std::optional<std::string>& dir) {
    Busy busy(*this);
    const std::string target = dir ? claim_folder(*dir) : out_;
    py::gil_scoped_release release;
    const std::string written = run_->checkpoint();
    if (target == out_) return written;
    fs::copy(out_, target, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    return (fs::path(target) / fs::path(written).filename()).string();
  }

  // The last row written to series.csv, by its headers (the scenario's own
  // columns with the energies: axial_stress_pa, hardening_fraction, ...).
  py::dict series() const {
    py::dict out;
    const RunSession& session = run_->session();
    const std::vector<double>& row = session.last_series_row();
    for (std::size_t c = 0; c < row.size(); ++c) out[py::str(session.control().columns[c].header)] = row[c];
    return out;
  }

  Simulation& simulation() { return run_->simulation(); }
  const std::string& out() const { return out_; }
  bool done() const { return run_->done(); }
  std::int64_t steps_left() const { return run_->session().steps_left(); }
  double wall_s() const { return run_->session().wall_s(); }

 private:
  // One call at a time: a second Python thread stepping the same run would race.
  struct Busy {
    explicit Busy(SimulationHandle& h) : h_(h) {
      if (h_.busy_.exchange(true)) throw std::runtime_error("the simulation is busy in another thread");
    }
    ~Busy() { h_.busy_ = false; }
    SimulationHandle& h_;
  };
  void use_threads() const {
    if (threads_ > 0) omp_set_num_threads(threads_);
  }
  void remove_owned_folder() {
    if (!owns_out_ || out_.empty()) return;
    std::error_code ec;
    fs::remove_all(out_, ec);
  }

  std::unique_ptr<PreparedRun> run_;
  std::string out_;
  bool owns_out_ = false;
  int threads_ = 0;
  std::atomic<bool> busy_{false};
};

// A read-only NumPy array over `data` (rows of `columns` values), kept alive by `owner`.
template <class T>
py::array view(const py::object& owner, const T* data, std::size_t rows, std::size_t columns) {
  static const T empty{};
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(columns * sizeof(T))};
  if (columns > 1) {
    shape.push_back(static_cast<py::ssize_t>(columns));
    strides.push_back(sizeof(T));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data ? data : &empty, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

template <class T>
py::array copy_of(const std::vector<T>& values) {
  py::array_t<T> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

py::array vec3(const Vec3& v) {
  py::array_t<double> a(3);
  for (int k = 0; k < 3; ++k) a.mutable_at(k) = v[k];
  return a;
}

// sim.particles, sim.links, sim.missile: each holds the Python Simulation, so a
// view outlives neither the arrays nor the run.
struct Part {
  py::object owner;
  SimulationHandle& handle() const { return owner.cast<SimulationHandle&>(); }
  Simulation& sim() const { return handle().simulation(); }
};
struct Particles : Part {};
struct Links : Part {};
struct Missile : Part {};

}  // namespace

void bind_simulation(py::module_& m) {
  using Vec3s = std::vector<Vec3>;
  const auto vectors = [](Vec3s ParticleStore::*member) {
    return [member](const Particles& p) {
      const Vec3s& v = p.sim().particles.*member;
      return view(p.owner, v.empty() ? nullptr : v.data()->data(), v.size(), 3);
    };
  };
  py::class_<Particles>(m, "Particles", "The DEs: read-only views of the engine's arrays (no copy), live as it steps.")
      .def_property_readonly("position", vectors(&ParticleStore::position), "(n, 3) float64, m")
      .def_property_readonly("velocity", vectors(&ParticleStore::velocity), "(n, 3) float64, m/s (at t - dt/2)")
      .def_property_readonly("angular_velocity", vectors(&ParticleStore::angular_velocity), "(n, 3) float64, rad/s")
      .def_property_readonly("force", vectors(&ParticleStore::force), "(n, 3) float64, N (last step)")
      .def_property_readonly("radius", [](const Particles& p) {
        const auto& r = p.sim().particles.radius;
        return view(p.owner, r.data(), r.size(), 1);
      }, "(n,) float64, m")
      .def_property_readonly("mass", [](const Particles& p) {
        const auto& v = p.sim().particles.mass;
        return view(p.owner, v.data(), v.size(), 1);
      }, "(n,) float64, kg")
      .def_property_readonly("material", [](const Particles& p) {
        const auto& v = p.sim().particles.material;
        return view(p.owner, reinterpret_cast<const std::uint8_t*>(v.data()), v.size(), 1);
      }, "(n,) uint8: 0 concrete, 1 steel")
      .def_property_readonly("fixed", [](const Particles& p) {
        const auto& v = p.sim().particles.fixed;
        return view(p.owner, v.data(), v.size(), 1);
      }, "(n,) uint8: 0 free, 1 fixed, 2 axial velocity prescribed")
      .def_property_readonly("damage", [](const Particles& p) { return copy_of(damage_per_de(p.sim())); },
                             "(n,) float64: broken fraction of each DE's initial links (a copy, computed now)")
      .def("__len__", [](const Particles& p) { return p.sim().particles.size(); });

  py::class_<Links>(m, "Links", "The interactions now (links and contacts): copies, since the store is rebuilt as "
                                "contacts come and go.")
      .def_property_readonly("i", [](const Links& l) { return copy_of(l.sim().interactions.first); }, "(m,) uint32")
      .def_property_readonly("j", [](const Links& l) { return copy_of(l.sim().interactions.second); }, "(m,) uint32")
      .def_property_readonly("normal_force_n", [](const Links& l) { return copy_of(l.sim().interactions.normal_force); },
                             "(m,) float64, N, > 0 tension")
      .def_property_readonly("state", [](const Links& l) {
        const auto& history = l.sim().interactions.history;
        py::array_t<std::uint8_t> a(static_cast<py::ssize_t>(history.size()));
        for (std::size_t k = 0; k < history.size(); ++k)
          a.mutable_at(static_cast<py::ssize_t>(k)) = static_cast<std::uint8_t>(reported_state(history[k]));
        return a;
      }, "(m,) uint8 codes of demcrete.LinkState")
      .def("__len__", [](const Links& l) { return l.sim().interactions.size(); });

  py::class_<Missile>(m, "Missile", "The rigid missile (the run's first body), read now.")
      .def_property_readonly("position_m", [](const Missile& b) { return vec3(b.sim().bodies[0].position); },
                             "(3,) centre of mass, m")
      .def_property_readonly("velocity_m_s", [](const Missile& b) { return vec3(b.sim().bodies[0].velocity); },
                             "(3,) m/s (at t - dt/2)")
      .def_property_readonly("force_n", [](const Missile& b) { return vec3(b.sim().bodies[0].force); },
                             "(3,) force of the DEs on it, N");

  py::class_<SimulationHandle>(m, "Simulation", "A scenario's run, built as `demcrete run` builds it, stepped from Python.")
      .def(py::init<const ScenarioHandle&, std::optional<int>, std::optional<std::string>>(), py::arg("scenario"),
           py::arg("threads") = py::none(), py::arg("out") = py::none())
      .def("step", &SimulationHandle::step, py::arg("n") = 1,
           "Runs up to n steps (fewer at the run's end) with the GIL released; returns how many ran.")
      .def("run",
           [](py::object self, std::optional<double> duration_s, std::int64_t every, const py::object& callback) {
             return self.cast<SimulationHandle&>().run(duration_s, every, callback, self);
           },
           py::arg("duration_s") = py::none(), py::arg("every") = 50, py::arg("callback") = py::none(),
           "Runs duration_s (default: to the run's end), calling callback(sim) every `every` steps; a true return stops.")
      .def_property_readonly("t_s", [](SimulationHandle& h) { return h.simulation().time; })
      .def_property_readonly("step_count", [](SimulationHandle& h) { return h.simulation().step_count; })
      .def_property_readonly("dt_s", [](SimulationHandle& h) { return h.simulation().dt; })
      .def_property_readonly("done", &SimulationHandle::done, "The run has ended: step() does nothing more.")
      .def_property_readonly("steps_left", &SimulationHandle::steps_left)
      .def_property_readonly("wall_s", [](SimulationHandle& h) { return h.wall_s(); },
                             "Wall time (s) the run's own loop has taken so far (summary.json's wall_s).")
      .def_property_readonly("out", &SimulationHandle::out, "The run's folder: series.csv, vtk/ as it runs")
      .def_property_readonly("particles", [](py::object self) { return Particles{{self}}; })
      .def_property_readonly("links", [](py::object self) { return Links{{self}}; })
      .def_property_readonly("missile", [](py::object self) -> py::object {
        if (self.cast<SimulationHandle&>().simulation().bodies.empty()) return py::none();
        return py::cast(Missile{{self}});
      })
      .def("energies",
           [](SimulationHandle& h) {
             py::dict out;
             for (const SeriesColumn& c : standard_series_columns()) out[py::str(c.header)] = c.value(h.simulation());
             return out;
           },
           "The energy ledger now, named as series.csv's columns (J).")
      .def("series", &SimulationHandle::series,
           "The last row written to series.csv (every simulation.series_every steps), by its headers, unrounded: "
           "the scenario's own columns (axial_strain, axial_stress_pa, ...) with the ledger's; {} before the first.")
      .def("summary", [](SimulationHandle& h) { return h.write(std::nullopt); },
           "summary.json's content for the current state (the end-of-run files in sim.out refreshed).")
      .def("save_checkpoint", &SimulationHandle::save_checkpoint, py::arg("path") = py::none(),
           "Writes a checkpoint of the state now in sim.out (checkpoint-0.h5 / -1.h5, alternately) and returns its "
           "path; with path (a new or empty folder), then copies the run folder there and returns the copy's "
           "checkpoint. Simulation.load_checkpoint or `demcrete run --restart` continue from it to the same bits. "
           "A run without out= keeps its own folder only while the object lives.")
      .def_static("load_checkpoint", &SimulationHandle::from_checkpoint, py::arg("path"), py::arg("threads") = py::none(),
                  "The run a checkpoint (a file, or the newest in a run folder) was written by, continued in that "
                  "folder from the checkpoint's state.")
      .def("write", [](SimulationHandle& h, std::optional<std::string> dir) { return h.write(dir); },
           py::arg("out_dir") = py::none(),
           "The CLI's outputs for the current state into out_dir (new or empty; default sim.out); returns the summary.");
}

}  // namespace demcrete::python
