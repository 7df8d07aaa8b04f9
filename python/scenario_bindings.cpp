// demcrete.Scenario (docs/python.md): a scenario file or the embedded default,
// with set={...} overrides as the CLI's --set takes them.
#include <pybind11/stl.h>

#include <filesystem>

#include "bindings.hpp"
#include "io/input_bounds.hpp"
#include "io/input_file.hpp"
#include "scenario/default_scenario.hpp"
#include "scenario/scenarios.hpp"

namespace demcrete::python {

namespace {

namespace fs = std::filesystem;

// As `demcrete run` builds its source (app/cmd_run.cpp): the text as read, the
// directory its relative paths resolve against, the overrides in order.
ScenarioHandle load_file(const std::string& path, const py::object& set) {
  ScenarioHandle handle;
  handle.source.sets = set_assignments(set);
  handle.scenario = load_scenario_file(path, handle.source.sets);
  handle.source.text = read_input_file(path, bounds::kMaxScenarioBytes, "scenario file");
  handle.source.file = path;
  const fs::path parent = fs::path(path).parent_path();
  handle.source.directory = fs::absolute(parent.empty() ? fs::path(".") : parent).string();
  handle.source.default_name = fs::path(path).stem().string();
  return handle;
}

ScenarioHandle load_default(const py::object& set) {
  ScenarioHandle handle;
  handle.source.sets = set_assignments(set);
  handle.scenario = load_scenario_text(default_scenario_toml(), default_scenario_label(), ".", handle.source.sets);
  handle.source.text = default_scenario_toml();
  handle.source.file = "<embedded:" + default_scenario_label() + ">";
  handle.source.directory = fs::absolute(".").string();
  handle.source.default_name = default_scenario_label();
  return handle;
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<ScenarioHandle>(m, "Scenario", "A scenario with its overrides, checked as `demcrete run` checks it.")
      .def_static("load", &load_file, py::arg("path"), py::arg("set") = py::none(),
                  "Reads and checks a scenario file; set={\"section.key\": value} as --set key=value, in order.")
      .def_static("default", &load_default, py::arg("set") = py::none(),
                  "The embedded default scenario (impact-reference), with set= overrides.")
      .def_property_readonly("type", [](const ScenarioHandle& h) { return h.scenario.params.simulation.type; },
                             "simulation.type")
      .def_property_readonly("name", [](const ScenarioHandle& h) { return h.scenario.params.simulation.name; },
                             "simulation.name (default: the file's stem)")
      .def_property_readonly("file", [](const ScenarioHandle& h) { return h.scenario.file; },
                             "The path as given, or <embedded:NAME>")
      .def_property_readonly("sets", [](const ScenarioHandle& h) { return h.source.sets; },
                             "The overrides as --set assignments, in order")
      .def_property_readonly(
          "parameters",
          [](const ScenarioHandle& h) {
            py::dict values;
            for (const auto& [key, value] : parameter_values(h.scenario.params)) values[py::str(key)] = value;
            return values;
          },
          "Every key with its value as text (as --keys shows values)")
      .def("check", [](const ScenarioHandle& h) { check_run(h.scenario); },
           "The checks of `demcrete run --check`: raises InputError, builds nothing")
      .def("__repr__", [](const ScenarioHandle& h) {
        return "<demcrete.Scenario " + h.scenario.params.simulation.name + " (" + h.scenario.params.simulation.type +
               ", " + h.scenario.file + ")>";
      });
}

}  // namespace demcrete::python
