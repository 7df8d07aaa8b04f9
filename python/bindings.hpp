// The parts of the Python module demcrete (docs/python.md), one file each:
// the errors and the module itself (module.cpp), scenarios, simulations, and
// the formulae with the single-link driver.
#pragma once
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/scenario.hpp"

namespace demcrete::python {

// demcrete.Scenario: the loaded scenario, and its source as the checkpoints
// record it (what `demcrete run --restart` rebuilds the run from).
struct ScenarioHandle {
  Scenario scenario;
  ScenarioSource source;
};

namespace py = pybind11;

void bind_scenario(py::module_& m);
void bind_simulation(py::module_& m);
void bind_formula(py::module_& m);

// A `set={...}` dict as the --set assignments the CLI takes ("key=VALUE"), in
// the dict's order: str as typed, bool as true/false, int and float as Python
// writes them (repr: every bit of a float), lists and tuples as TOML arrays.
std::vector<std::string> set_assignments(const py::object& set);

}  // namespace demcrete::python
