// demcrete formula li-chen|fullard (SPEC 7): the empirical formulae of SPEC 8 on
// the command line, one JSON object (inputs, then results) on stdout.
//
// Values are taken as text and converted here, and required options are checked
// here rather than by CLI11, so that every bad value gets the one-line
// "error: <where>: <what is wrong and what is expected>" and exit status 2.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/formula_json.hpp"
#include "commands.hpp"
#include "exit_status.hpp"
#include "core/error.hpp"

namespace demcrete::app {
namespace {

// The text of every option, as given; an option not given stays unset.
struct FormulaOptions {
  std::string formula;
  std::string mass_kg, velocity_m_s, diameter_m, thickness_m, reinforcement_pct;
  std::string fc_pa, density_kg_m3, nose, nose_length_m, crh;
  std::map<std::string, CLI::Option*> given;  // "--mass_kg" -> its option
  std::vector<std::string> extras;            // arguments CLI11 did not recognise

  bool has(const std::string& option) const { return given.at(option)->count() > 0; }
};

double parse_number(const std::string& option, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0') {
    throw InputError(option, 0,
                     quote_input(text) + " is not a number; expected a decimal number such as 0.2 "
                     "or 4e7");
  }
  if (errno == ERANGE) {
    throw InputError(option, 0, quote_input(text) + " is out of the range of a double; expected a "
                                "magnitude between about 1e-308 and 1e308");
  }
  return value;
}

std::optional<double> number_if_given(const FormulaOptions& o, const std::string& option,
                                      const std::string& text) {
  if (!o.has(option)) return std::nullopt;
  return parse_number(option, text);
}

double required_number(const FormulaOptions& o, const std::string& option,
                       const std::string& text, const std::string& expected) {
  if (!o.has(option)) {
    throw InputError(option, 0, "missing; " + o.formula + " needs " + expected);
  }
  return parse_number(option, text);
}

void reject_if_given(const FormulaOptions& o, const std::string& option, const std::string& why) {
  if (o.has(option)) throw InputError(option, 0, "not used by " + o.formula + ": " + why);
}

nlohmann::ordered_json li_chen(const FormulaOptions& o) {
  reject_if_given(o, "--thickness_m", "Li & Chen is for a target thick enough not to perforate");
  reject_if_given(o, "--reinforcement_pct", "Li & Chen has no reinforcement term");
  LiChenInput in;
  in.mass_kg = required_number(o, "--mass_kg", o.mass_kg, "the missile mass in kg");
  in.velocity_m_s =
      required_number(o, "--velocity_m_s", o.velocity_m_s, "the striking velocity in m/s");
  in.diameter_m = required_number(o, "--diameter_m", o.diameter_m, "the missile diameter in m");
  if (auto v = number_if_given(o, "--fc_pa", o.fc_pa)) in.fc_pa = *v;
  if (auto v = number_if_given(o, "--density_kg_m3", o.density_kg_m3)) in.density_kg_m3 = *v;
  if (o.has("--nose")) in.nose = parse_nose_shape(o.nose);
  in.nose_length_m = number_if_given(o, "--nose_length_m", o.nose_length_m);
  if (auto v = number_if_given(o, "--crh", o.crh)) {
    if (in.nose != NoseShape::Ogive) {
      throw InputError("--crh", 0, "only an ogive nose has a CRH; add --nose ogive or drop --crh");
    }
    in.crh = *v;
  }
  return li_chen_report(in);
}

nlohmann::ordered_json fullard(const FormulaOptions& o) {
  if (o.has("--nose") && parse_nose_shape(o.nose) != NoseShape::Flat) {
    throw InputError("--nose", 0, "Fullard is a formula for flat-nosed missiles; expected flat");
  }
  reject_if_given(o, "--nose_length_m", "Fullard has no nose-shape term");
  reject_if_given(o, "--crh", "Fullard has no nose-shape term");
  FullardInput in;
  in.mass_kg = required_number(o, "--mass_kg", o.mass_kg, "the missile mass in kg");
  in.diameter_m = required_number(o, "--diameter_m", o.diameter_m, "the missile diameter in m");
  in.thickness_m = required_number(o, "--thickness_m", o.thickness_m, "the slab thickness in m");
  if (auto v = number_if_given(o, "--reinforcement_pct", o.reinforcement_pct)) {
    in.reinforcement_pct = *v;
  }
  if (auto v = number_if_given(o, "--fc_pa", o.fc_pa)) in.fc_pa = *v;
  if (auto v = number_if_given(o, "--density_kg_m3", o.density_kg_m3)) in.density_kg_m3 = *v;
  const std::optional<double> velocity = number_if_given(o, "--velocity_m_s", o.velocity_m_s);
  return fullard_report(in, velocity);
}

int run_formula(const FormulaOptions& o) {
  return with_exit_status([&]() -> int {
    if (!o.extras.empty()) {
      const std::string& first = o.extras.front();
      const bool is_option = first.rfind("-", 0) == 0;
      throw InputError(is_option ? printable(first, 60) : "formula", -1,
                       is_option ? "unknown option; see demcrete formula --help for the options"
                                 : "unexpected argument " + quote_input(first) +
                                       "; expected options --name value after the formula");
    }
    nlohmann::ordered_json out;
    if (o.formula == "li-chen") {
      out = li_chen(o);
    } else if (o.formula == "fullard") {
      out = fullard(o);
    } else if (o.formula.empty()) {
      throw InputError("formula", -1, "missing the formula name; expected li-chen or fullard");
    } else {
      throw InputError("formula", -1,
                       "unknown formula " + quote_input(o.formula) + "; expected li-chen or fullard");
    }
    std::cout << out.dump(2) << '\n';
    return 0;
  });
}

}  // namespace

void add_formula_command(CLI::App& app, int& status) {
  CLI::App* cmd = app.add_subcommand(
      "formula",
      "Empirical formulae (SPEC 8): li-chen penetration depth into a thick target, "
      "fullard ballistic limit velocity of a slab; prints one JSON object");
  // Unknown arguments are kept and reported in the SPEC 7 form by run_formula.
  cmd->allow_extras();
  auto o = std::make_shared<FormulaOptions>();
  cmd->add_option("formula", o->formula, "li-chen or fullard")->type_name("li-chen|fullard");
  const auto add = [&](const std::string& name, std::string& text, const std::string& help) {
    o->given[name] = cmd->add_option(name, text, help)->type_name("NUMBER");
  };
  add("--mass_kg", o->mass_kg, "missile mass M [kg] (required)");
  add("--velocity_m_s", o->velocity_m_s,
      "striking velocity V0 [m/s] (required for li-chen; for fullard, compared with V_p)");
  add("--diameter_m", o->diameter_m, "missile diameter d [m] (required)");
  add("--thickness_m", o->thickness_m, "slab thickness H0 [m] (fullard, required)");
  add("--reinforcement_pct", o->reinforcement_pct,
      "reinforcement r [% each way each face] (fullard; default 0)");
  add("--fc_pa", o->fc_pa, "concrete compressive strength f_c [Pa] (default 40e6)");
  add("--density_kg_m3", o->density_kg_m3, "concrete density rho_c [kg/m^3] (default 2400)");
  add("--nose", o->nose, "nose shape (li-chen; default flat)");
  o->given["--nose"]->type_name("flat|hemispherical|ogive");
  add("--nose_length_m", o->nose_length_m,
      "nose length h [m] (li-chen; default 0 flat, d/2 hemispherical, d sqrt(crh - 1/4) ogive)");
  add("--crh", o->crh, "ogive calibre-radius-head psi >= 0.5 (li-chen, ogive; default 3)");
  cmd->callback([cmd, o, &status] {
    o->extras = cmd->remaining();
    status = run_formula(*o);
  });
}

}  // namespace demcrete::app
