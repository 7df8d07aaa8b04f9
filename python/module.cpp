// The Python module demcrete (SPEC 9, docs/python.md): thin bindings over the
// engine library. Every user error the CLI exits 2 on is demcrete.InputError,
// with the CLI's one line as its message.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/scenario.hpp"
#include "laws/link_state.hpp"

namespace demcrete::python {

namespace {

// Raises demcrete.InputError(line) with its file, line and key attributes
// (None where there is none: no line for an override or an option, no key for
// an error that is not about one key).
void raise_input_error(const py::object& type, const std::string& formatted, const std::string& file, long line,
                       const std::string& key) {
  py::object error = type(formatted);
  error.attr("file") = file;
  const bool no_line = line < 0 || file.rfind("--", 0) == 0;
  error.attr("line") = no_line ? py::object(py::none()) : py::object(py::int_(line));
  // A command-line option ("--mass_kg") is the keyword of the same name.
  std::string shown = key;
  if (shown.empty() && file.rfind("--", 0) == 0 && file != "--set") shown = file.substr(2);
  error.attr("key") = shown.empty() ? py::object(py::none()) : py::object(py::str(shown));
  PyErr_SetObject(type.ptr(), error.ptr());
}

}  // namespace

std::vector<std::string> set_assignments(const py::object& set) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (!py::isinstance<py::dict>(set)) throw py::type_error("set: expected a dict {\"section.key\": value}");
  const auto text_of = [](const py::handle& value, const auto& self) -> std::string {
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
    if (py::isinstance<py::str>(value)) return value.cast<std::string>();
    if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
      std::string array = "[";
      bool first = true;
      for (const py::handle element : value) {
        array += (first ? "" : ", ") + self(element, self);
        first = false;
      }
      return array + "]";
    }
    // NumPy scalars and the like: as float when they convert.
    if (py::hasattr(value, "__float__")) return py::repr(py::float_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
    throw py::type_error("set: expected str, bool, int, float or a list of them, got " +
                         py::str(value.get_type().attr("__name__")).cast<std::string>());
  };
  for (const auto& [key, value] : set.cast<py::dict>()) {
    if (!py::isinstance<py::str>(key)) throw py::type_error("set: expected str keys such as \"missile.velocity_m_s\"");
    out.push_back(key.cast<std::string>() + "=" + text_of(value, text_of));
  }
  return out;
}

}  // namespace demcrete::python

PYBIND11_MODULE(demcrete, m) {
  namespace py = pybind11;
  using namespace demcrete;
  using namespace demcrete::python;
  m.doc() = "demcrete: discrete element model of reinforced concrete under missile impact (docs/python.md)";
#ifdef DEMCRETE_VERSION
  m.attr("__version__") = DEMCRETE_VERSION;
#endif

  // A plain exception class with file, line and key: the CLI's exit status 2.
  static py::object input_error = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("demcrete.InputError",
                                "Bad input (scenario, set=, CSV, checkpoint, arguments): the one line the CLI prints, "
                                "with the attributes file, line and key (None where there is none).",
                                PyExc_ValueError, nullptr));
  input_error.attr("file") = py::none();
  input_error.attr("line") = py::none();
  input_error.attr("key") = py::none();
  m.attr("InputError") = input_error;
  static py::exception<DivergedError> diverged(m, "DivergedError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raise_input_error(input_error, e.formatted(), e.file(), e.line(), e.key());
    } catch (const CheckpointError& e) {
      raise_input_error(input_error, e.formatted(), e.file(), -1, "");
    } catch (const DivergedError& e) {
      diverged(e.formatted().c_str());
    }
  });

  py::enum_<LinkState>(m, "LinkState", "The state codes of sim.links.state (SPEC 3.1, 3.6).")
      .value("elastic", LinkState::Elastic)
      .value("hardening1", LinkState::Hardening1)
      .value("hardening2", LinkState::Hardening2)
      .value("unloading", LinkState::Unloading)
      .value("softening", LinkState::Softening)
      .value("broken", LinkState::Broken)
      .value("plastic", LinkState::Plastic);

  m.def("keys", &describe_parameters,
        "Every scenario key with its type, default and range: the text of `demcrete run --keys`.");

  bind_scenario(m);
  bind_simulation(m);
  bind_formula(m);
}
