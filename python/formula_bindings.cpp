// demcrete.formula.li_chen / fullard (SPEC 8) and demcrete.law_history (the
// single-link driver): the same code and the same numbers as `demcrete formula`
// and `demcrete law`.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <fmt/core.h>
#include <optional>

#include "analysis/formula_json.hpp"
#include "bindings.hpp"
#include "core/error.hpp"
#include "io/input_bounds.hpp"
#include "laws/law_history.hpp"

namespace demcrete::python {

namespace {

py::dict to_dict(const nlohmann::ordered_json& report) {
  py::dict out;
  for (const auto& [key, value] : report.items()) {
    if (value.is_string()) {
      out[py::str(key)] = value.get<std::string>();
    } else if (value.is_boolean()) {
      out[py::str(key)] = value.get<bool>();
    } else if (value.is_number_integer()) {
      out[py::str(key)] = value.get<long long>();
    } else {
      out[py::str(key)] = value.get<double>();
    }
  }
  return out;
}

py::dict li_chen(double mass_kg, double velocity_m_s, double diameter_m, double fc_pa, double density_kg_m3,
                 const std::string& nose, std::optional<double> nose_length_m, std::optional<double> crh) {
  LiChenInput in;
  in.mass_kg = mass_kg;
  in.velocity_m_s = velocity_m_s;
  in.diameter_m = diameter_m;
  in.fc_pa = fc_pa;
  in.density_kg_m3 = density_kg_m3;
  in.nose = parse_nose_shape(nose);
  in.nose_length_m = nose_length_m;
  if (crh) {
    if (in.nose != NoseShape::Ogive)
      throw InputError("--crh", 0, "only an ogive nose has a CRH; give nose=\"ogive\" or drop crh");
    in.crh = *crh;
  }
  return to_dict(li_chen_report(in));
}

py::dict fullard(double mass_kg, double diameter_m, double thickness_m, std::optional<double> velocity_m_s,
                 double reinforcement_pct, double fc_pa, double density_kg_m3) {
  FullardInput in;
  in.mass_kg = mass_kg;
  in.diameter_m = diameter_m;
  in.thickness_m = thickness_m;
  in.reinforcement_pct = reinforcement_pct;
  in.fc_pa = fc_pa;
  in.density_kg_m3 = density_kg_m3;
  return to_dict(fullard_report(in, velocity_m_s));
}

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The rows of the history, checked as read_history_csv checks a file's
// (io/history_csv.hpp); a row's "line" is its number from 1.
std::vector<HistoryRow> history_rows(const Array& u, const Array& s, const Array& theta) {
  const struct {
    const char* name;
    const Array& values;
    double bound;
    const char* unit;
  } columns[] = {{"u_m", u, bounds::kMaxCoordinate_m, "m"},
                 {"s_m", s, bounds::kMaxCoordinate_m, "m"},
                 {"theta_rad", theta, bounds::kMaxRotation_rad, "rad"}};
  for (const auto& c : columns) {
    if (c.values.ndim() != 1)
      throw InputError(c.name, -1, "expected a 1-D array, got " + std::to_string(c.values.ndim()) + " dimensions", c.name);
    if (c.values.shape(0) != u.shape(0))
      throw InputError(c.name, -1, "has " + std::to_string(c.values.shape(0)) + " values, u_m has " +
                                       std::to_string(u.shape(0)) + "; expected one of each per row", c.name);
    for (py::ssize_t k = 0; k < c.values.shape(0); ++k)
      if (!(std::fabs(c.values.data()[k]) <= c.bound))
        throw InputError(c.name, -1, fmt::format("row {}: {:g} is not a finite value within +-{:g} {}", k + 1,
                                                     c.values.data()[k], c.bound, c.unit),
                         c.name);
  }
  if (u.shape(0) == 0) throw InputError("u_m", -1, "no row; expected at least one", "u_m");
  std::vector<HistoryRow> rows(static_cast<std::size_t>(u.shape(0)));
  for (std::size_t k = 0; k < rows.size(); ++k)
    rows[k] = {u.data()[k], s.data()[k], theta.data()[k], static_cast<long>(k + 1)};
  return rows;
}

py::dict law_history(const Array& u, const Array& s, const Array& theta, const py::object& set) {
  LawHistorySetup setup;
  for (const std::string& assignment : set_assignments(set)) setup.apply(assignment);
  const std::vector<LawHistoryRow> table = play_law_history(setup, history_rows(u, s, theta), "law_history row");
  const auto n = static_cast<py::ssize_t>(table.size());
  py::array_t<double> opening(n), normal(n), shear(n), moment(n);
  py::array_t<std::uint8_t> state(n);
  for (py::ssize_t k = 0; k < n; ++k) {
    const LawHistoryRow& row = table[static_cast<std::size_t>(k)];
    opening.mutable_at(k) = row.opening;
    normal.mutable_at(k) = row.normal_force;
    shear.mutable_at(k) = row.shear;
    moment.mutable_at(k) = row.moment;
    state.mutable_at(k) = static_cast<std::uint8_t>(row.state);
  }
  py::dict out;
  out["u_m"] = opening;
  out["F_n"] = normal;
  out["F_s"] = shear;
  out["M"] = moment;
  out["state"] = state;
  return out;
}

}  // namespace

void bind_formula(py::module_& m) {
  py::module_ f = m.def_submodule("formula", "The empirical formulae of SPEC 8, as `demcrete formula` computes them.");
  f.def("li_chen", &li_chen, py::kw_only(), py::arg("mass_kg"), py::arg("velocity_m_s"), py::arg("diameter_m"),
        py::arg("fc_pa") = 40e6, py::arg("density_kg_m3") = 2400.0, py::arg("nose") = "flat",
        py::arg("nose_length_m") = py::none(), py::arg("crh") = py::none(),
        "Li & Chen (2003) penetration depth into a thick target: the dict `demcrete formula li-chen` prints.");
  f.def("fullard", &fullard, py::kw_only(), py::arg("mass_kg"), py::arg("diameter_m"), py::arg("thickness_m"),
        py::arg("velocity_m_s") = py::none(), py::arg("reinforcement_pct") = 0.0, py::arg("fc_pa") = 40e6,
        py::arg("density_kg_m3") = 2400.0,
        "Fullard et al. (1991) ballistic limit of a slab: the dict `demcrete formula fullard` prints.");
  m.def("law_history", &law_history, py::arg("u_m"), py::arg("s_m"), py::arg("theta_rad"), py::kw_only(),
        py::arg("set") = py::none(),
        "One link played through a prescribed history (absolute u, s, theta per row, from rest), as `demcrete law`:"
        " a dict of arrays u_m, F_n [N], F_s [N], M [N m], state (LinkState codes).");
}

}  // namespace demcrete::python
