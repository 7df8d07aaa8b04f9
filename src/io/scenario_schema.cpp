// The schema of scenario keys (SPEC 3.8): the single list of keys, each row a
// dotted key, its type, where it goes in Params and what values it allows.
// Reading a file, applying --set and describe_parameters() (io/scenario.cpp) all
// go through it.
#include "io/scenario_schema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <utility>

#include "core/error.hpp"
#include "io/input_bounds.hpp"
#include "io/input_file.hpp"

namespace demcrete::scenario_schema {

constexpr double kInf = std::numeric_limits<double>::infinity();

// --- formatting --------------------------------------------------------------

std::string format_number(double x) {
  std::array<char, 64> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), result.ptr);
}

template <class V>
std::string format_vector(const V& v) {
  return "[" + format_number(v[0]) + ", " + format_number(v[1]) + ", " + format_number(v[2]) + "]";
}

std::string in_quotes(std::string_view s) {
  std::string quoted(1, '"');  // appended, not "\"" + ...: GCC 12's -Wrestrict misfires on that
  quoted += printable(s, 60);
  quoted += '"';
  return quoted;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

// What a TOML node is, for "got ..." in messages.
std::string describe_node(const toml::node& node) {
  if (auto s = node.value_exact<std::string>()) return "string " + in_quotes(*s);
  if (auto i = node.value_exact<std::int64_t>()) return "integer " + std::to_string(*i);
  if (auto d = node.value_exact<double>()) return "float " + format_number(*d);
  if (auto b = node.value_exact<bool>()) return std::string("boolean ") + (*b ? "true" : "false");
  if (auto* a = node.as_array()) return "array of " + std::to_string(a->size());
  if (node.is_table()) return "table";
  if (node.is_date()) return "date";
  if (node.is_time()) return "time";
  if (node.is_date_time()) return "date-time";
  return "unknown value";
}

long line_of(const toml::node& node) { return static_cast<long>(node.source().begin.line); }

// --- allowed values ------------------------------------------------------------


struct Interval {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string text() const {
    if (lo == -kInf && hi == kInf) return "any finite number";
    if (hi == kInf) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
    if (lo == -kInf) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
    return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
           (hi_open ? ")" : "]");
  }
};

// "[0, 1)" reads "in [0, 1)" after "expected a number"; "> 0" stays as it is.
std::string phrase(const std::string& allowed) {
  return !allowed.empty() && (allowed[0] == '[' || allowed[0] == '(') ? "in " + allowed : allowed;
}

Interval any_number() { return {}; }
Interval closed_open(double lo, double hi) { return {lo, hi, false, true}; }
Interval open_closed(double lo, double hi) { return {lo, hi, true, false}; }
Interval closed(double lo, double hi) { return {lo, hi, false, false}; }
Interval angle_deg() { return closed_open(0.0, 90.0); }  // friction angles

// The physical bounds (io/input_bounds.hpp), as intervals.
namespace B = bounds;
Interval coordinate() { return closed(-B::kMaxCoordinate_m, B::kMaxCoordinate_m); }
Interval length() { return open_closed(0.0, B::kMaxLength_m); }
Interval length_or_zero() { return closed(0.0, B::kMaxLength_m); }
Interval radius() { return closed(B::kMinRadius_m, B::kMaxRadius_m); }
Interval speed_component() { return closed(-B::kMaxSpeed_m_s, B::kMaxSpeed_m_s); }
Interval density() { return closed(B::kMinDensity_kg_m3, B::kMaxDensity_kg_m3); }
Interval modulus() { return closed(B::kMinModulus_pa, B::kMaxModulus_pa); }
Interval stress() { return open_closed(0.0, B::kMaxModulus_pa); }
Interval stress_or_zero() { return closed(0.0, B::kMaxModulus_pa); }
Interval factor() { return open_closed(0.0, B::kMaxFactor); }
Interval factor_or_zero() { return closed(0.0, B::kMaxFactor); }
Interval strain() { return open_closed(0.0, 1.0); }


const char* kind_name(Kind kind) {
  switch (kind) {
    case Kind::Real: return "float";
    case Kind::Integer: return "integer";
    case Kind::Boolean: return "boolean";
    case Kind::Text: return "string";
    case Kind::Vector: return "[x,y,z]";
    case Kind::Choice: return "string";
  }
  return "?";
}


// --- the schema ------------------------------------------------------------------


// Where a key lives: a member of a section of Params, or a member of WallParams.
template <class Section, class T>
struct ParamField {
  using Target = Params;
  using Type = T;
  Section Params::*section;
  T Section::*member;
  T& operator()(Params& p) const { return (p.*section).*member; }
  const T& operator()(const Params& p) const { return (p.*section).*member; }
};

template <class Section, class T>
ParamField<Section, T> field(Section Params::*section, T Section::*member) {
  return {section, member};
}

template <class T>
struct WallField {
  using Target = WallParams;
  using Type = T;
  T WallParams::*member;
  T& operator()(WallParams& w) const { return w.*member; }
  const T& operator()(const WallParams& w) const { return w.*member; }
};

template <class T>
WallField<T> wall_field(T WallParams::*member) {
  return {member};
}

template <class F>
Rule<typename F::Target> real(std::string key, F at, Interval range) {
  Rule<typename F::Target> rule{std::move(key), Kind::Real, range.text(), {}, {}, {}};
  rule.store = [at, range](typename F::Target& t, const Value& v) {
    if (!range.contains(v.real))
      throw BadValue{format_number(v.real) + " is out of range; expected a number " + phrase(range.text())};
    at(t) = v.real;
  };
  rule.show = [at](const typename F::Target& t) { return format_number(at(t)); };
  return rule;
}

template <class F>
Rule<typename F::Target> integer(std::string key, F at, std::int64_t lo, std::int64_t hi) {
  using T = typename F::Type;
  lo = std::max<std::int64_t>(lo, std::numeric_limits<T>::min());
  hi = std::min<std::int64_t>(hi, std::numeric_limits<T>::max());
  const bool unbounded_below = lo == std::numeric_limits<std::int64_t>::min();
  const bool unbounded_above = hi == std::numeric_limits<std::int64_t>::max();
  std::string allowed = unbounded_below && unbounded_above ? "any integer"
                        : unbounded_above ? ">= " + std::to_string(lo)
                                          : "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  Rule<typename F::Target> rule{std::move(key), Kind::Integer, allowed, {}, {}, {}};
  rule.store = [at, lo, hi, allowed](typename F::Target& t, const Value& v) {
    if (v.integer < lo || v.integer > hi)
      throw BadValue{std::to_string(v.integer) + " is out of range; expected an integer " + phrase(allowed)};
    at(t) = static_cast<T>(v.integer);
  };
  rule.show = [at](const typename F::Target& t) { return std::to_string(at(t)); };
  return rule;
}

template <class F>
Rule<typename F::Target> boolean(std::string key, F at) {
  Rule<typename F::Target> rule{std::move(key), Kind::Boolean, "true | false", {}, {}, {}};
  rule.store = [at](typename F::Target& t, const Value& v) { at(t) = v.boolean; };
  rule.show = [at](const typename F::Target& t) { return at(t) ? "true" : "false"; };
  return rule;
}

enum class Emptiness { Allowed, Refused };

template <class F>
Rule<typename F::Target> text(std::string key, F at, Emptiness empty, std::string allowed) {
  Rule<typename F::Target> rule{std::move(key), Kind::Text, std::move(allowed), {}, {}, {}};
  rule.store = [at, empty](typename F::Target& t, const Value& v) {
    if (empty == Emptiness::Refused && v.text.empty())
      throw BadValue{"expected a non-empty string, got \"\""};
    at(t) = v.text;
  };
  rule.show = [at](const typename F::Target& t) { return in_quotes(at(t)); };
  return rule;
}

enum class Direction { Any, Unit };  // Unit: non-zero, normalised on storing

template <class F>
Rule<typename F::Target> vector(std::string key, F at, Interval component, Direction direction) {
  std::string allowed = component.lo == -kInf && component.hi == kInf
                            ? "3 finite numbers"
                            : "3 numbers " + component.text();
  if (direction == Direction::Unit) allowed += ", not all zero (normalised)";
  Rule<typename F::Target> rule{std::move(key), Kind::Vector, allowed, {}, {}, {}};
  rule.store = [at, component, direction, allowed](typename F::Target& t, const Value& v) {
    std::array<double, 3> c = v.vector;
    for (int k = 0; k < 3; ++k)
      if (!component.contains(c[k]))
        throw BadValue{format_vector(c) + " is out of range; expected " + allowed};
    if (direction == Direction::Unit) {
      const double norm = std::hypot(c[0], c[1], c[2]);
      if (!(norm > 0.0) || !std::isfinite(norm))
        throw BadValue{format_vector(c) + " is not a direction; expected " + allowed};
      for (double& x : c) x /= norm;
    }
    auto& target = at(t);
    for (int k = 0; k < 3; ++k) target[k] = c[k];
  };
  rule.show = [at](const typename F::Target& t) { return format_vector(at(t)); };
  return rule;
}

// A name that becomes a folder (out/<name>): a plain file name, nothing a
// shell or a path could read (no '/', no "..", no quote, no control byte).
template <class F>
Rule<typename F::Target> plain_name(std::string key, F at) {
  Rule<typename F::Target> rule{std::move(key), Kind::Text,
                                "1-" + std::to_string(bounds::kMaxNameLength) +
                                    " letters, digits, '.', '_', '-', not starting with '.' "
                                    "(default: the scenario file's stem)",
                                {}, {}, {}};
  rule.store = [at](typename F::Target& t, const Value& v) {
    if (!bounds::is_plain_name(v.text))
      throw BadValue{"expected a plain file name (1-" + std::to_string(bounds::kMaxNameLength) +
                     " letters, digits, '.', '_', '-', not starting with '.'), got " + in_quotes(v.text)};
    at(t) = v.text;
  };
  rule.show = [at](const typename F::Target& t) { return in_quotes(at(t)); };
  return rule;
}

template <class F>
Rule<typename F::Target> choice(std::string key, F at,
                                std::vector<std::pair<std::string, typename F::Type>> options) {
  std::vector<std::string> names;
  for (const auto& option : options) names.push_back(in_quotes(option.first));
  Rule<typename F::Target> rule{std::move(key), Kind::Choice, join(names, " | "), {}, {}, {}};
  for (const auto& option : options) rule.choices.push_back(option.first);
  rule.store = [at, options](typename F::Target& t, const Value& v) {
    for (const auto& option : options)
      if (option.first == v.text) {
        at(t) = option.second;
        return;
      }
    throw BadValue{"internal: unchecked choice"};  // read_value checked the name
  };
  rule.show = [at, options](const typename F::Target& t) {
    for (const auto& option : options)
      if (option.second == at(t)) return in_quotes(option.first);
    return std::string("?");
  };
  return rule;
}

// Every key of SPEC 3.8 and params.hpp, section by section.
const std::vector<Rule<Params>>& param_rules() {
  static const std::vector<Rule<Params>> rules = [] {
    using P = Params;
    using Sim = SimulationParams;
    using Con = ConcreteParams;
    using Ste = SteelParams;
    using Mis = MissileParams;
    constexpr std::int64_t kAny = std::numeric_limits<std::int64_t>::max();
    constexpr std::int64_t kAnyBelow = std::numeric_limits<std::int64_t>::min();
    std::vector<Rule<Params>> r;

    std::vector<std::pair<std::string, std::string>> types{
#define DEMCRETE_SCENARIO_TYPE(name, prepare, check) {#name, #name},
#include "scenario/type_table.hpp"
#undef DEMCRETE_SCENARIO_TYPE
    };
    r.push_back(choice("simulation.type", field(&P::simulation, &Sim::type), std::move(types)));
    r.push_back(plain_name("simulation.name", field(&P::simulation, &Sim::name)));
    r.push_back(real("simulation.duration_s", field(&P::simulation, &Sim::duration_s), open_closed(0.0, B::kMaxDuration_s)));
    r.push_back(integer("simulation.steps", field(&P::simulation, &Sim::steps), 1, B::kMaxSteps));
    r.push_back(real("simulation.damping", field(&P::simulation, &Sim::damping), closed_open(0.0, 1.0)));
    r.push_back(real("simulation.dt_safety", field(&P::simulation, &Sim::dt_safety), open_closed(0.0, 1.0)));
    r.push_back(vector("simulation.gravity", field(&P::simulation, &Sim::gravity), closed(-B::kMaxGravity_m_s2, B::kMaxGravity_m_s2), Direction::Any));
    r.push_back(integer("simulation.seed", field(&P::simulation, &Sim::seed), kAnyBelow, kAny));
    r.push_back(integer("simulation.threads", field(&P::simulation, &Sim::threads), 0, 65536));
    r.push_back(boolean("simulation.cohesive", field(&P::simulation, &Sim::cohesive)));
    r.push_back(integer("simulation.series_every", field(&P::simulation, &Sim::series_every), 0, B::kMaxSteps));
    r.push_back(integer("simulation.vtk_every", field(&P::simulation, &Sim::vtk_every), -1, B::kMaxSteps));
    r.push_back(real("simulation.skin_m", field(&P::simulation, &Sim::skin_m), closed(0.0, B::kMaxRadius_m)));
    r.push_back(real("simulation.checkpoint_every_s", field(&P::simulation, &Sim::checkpoint_every_s), closed(0.0, 1e7)));
    r.push_back(integer("simulation.checkpoint_every_steps", field(&P::simulation, &Sim::checkpoint_every_steps), 0, B::kMaxSteps));

    std::vector<std::pair<std::string, ConcreteLaw>> laws;  // the table of laws/concrete_params.hpp
    for (const ConcreteLawName& entry : kConcreteLaws) laws.emplace_back(entry.name, entry.law);
    r.push_back(choice("concrete.law", field(&P::concrete, &Con::law), std::move(laws)));
    r.push_back(real("concrete.density_kg_m3", field(&P::concrete, &Con::density_kg_m3), density()));
    r.push_back(real("concrete.young_pa", field(&P::concrete, &Con::young_pa), modulus()));
    r.push_back(real("concrete.ks_over_kn", field(&P::concrete, &Con::ks_over_kn), factor_or_zero()));
    r.push_back(real("concrete.cohesion_pa", field(&P::concrete, &Con::cohesion_pa), stress_or_zero()));
    r.push_back(real("concrete.friction_deg", field(&P::concrete, &Con::friction_deg), angle_deg()));
    r.push_back(real("concrete.softening", field(&P::concrete, &Con::softening), factor()));
    r.push_back(real("concrete.tension_ratio", field(&P::concrete, &Con::tension_ratio), factor()));
    r.push_back(real("concrete.zeta1", field(&P::concrete, &Con::zeta1), factor()));
    r.push_back(real("concrete.zeta2", field(&P::concrete, &Con::zeta2), factor()));
    r.push_back(real("concrete.sigma_c1_pa", field(&P::concrete, &Con::sigma_c1_pa), stress()));
    r.push_back(real("concrete.eps_c2", field(&P::concrete, &Con::eps_c2), strain()));
    r.push_back(real("concrete.unload_ratio", field(&P::concrete, &Con::unload_ratio), factor()));
    r.push_back(real("concrete.rolling_stiffness", field(&P::concrete, &Con::rolling_stiffness), factor_or_zero()));
    r.push_back(real("concrete.moment_limit", field(&P::concrete, &Con::moment_limit), factor_or_zero()));
    r.push_back(real("concrete.interaction_range", field(&P::concrete, &Con::interaction_range), closed(1.0, 10.0)));
    r.push_back(boolean("concrete.shear_breaks_link", field(&P::concrete, &Con::shear_breaks_link)));
    r.push_back(boolean("concrete.contact_hardening", field(&P::concrete, &Con::contact_hardening)));
    r.push_back(boolean("concrete.contact_moment", field(&P::concrete, &Con::contact_moment)));
    r.push_back(choice("concrete.tension_origin", field(&P::concrete, &Con::tension_origin),
                       {{"plastic", TensionOrigin::Plastic}, {"initial", TensionOrigin::Initial}}));

    r.push_back(real("steel.young_pa", field(&P::steel, &Ste::young_pa), modulus()));
    r.push_back(real("steel.yield_pa", field(&P::steel, &Ste::yield_pa), stress()));
    r.push_back(real("steel.rupture_strain", field(&P::steel, &Ste::rupture_strain), open_closed(0.0, B::kMaxFactor)));
    r.push_back(real("steel.density_kg_m3", field(&P::steel, &Ste::density_kg_m3), density()));
    // H = K_n h/(1 - h): h = 1 would divide by zero, h > 1 give a negative H.
    r.push_back(real("steel.hardening_ratio", field(&P::steel, &Ste::hardening_ratio), closed_open(0.0, 1.0)));

    r.push_back(real("missile.mass_kg", field(&P::missile, &Mis::mass_kg), open_closed(0.0, B::kMaxMass_kg)));
    r.push_back(real("missile.diameter_m", field(&P::missile, &Mis::diameter_m), length()));
    r.push_back(real("missile.velocity_m_s", field(&P::missile, &Mis::velocity_m_s), closed(0.0, B::kMaxSpeed_m_s)));
    r.push_back(real("missile.length_m", field(&P::missile, &Mis::length_m), length_or_zero()));
    r.push_back(real("missile.density_kg_m3", field(&P::missile, &Mis::density_kg_m3), density()));
    r.push_back(choice("missile.nose", field(&P::missile, &Mis::nose),
                       {{"flat", NoseShape::Flat}, {"hemispherical", NoseShape::Hemispherical}}));
    r.push_back(real("missile.crh", field(&P::missile, &Mis::crh), closed(0.5, B::kMaxFactor)));
    r.push_back(real("missile.friction_deg", field(&P::missile, &Mis::friction_deg), angle_deg()));
    r.push_back(real("missile.standoff_m", field(&P::missile, &Mis::standoff_m), length_or_zero()));
    r.push_back(boolean("missile.contact_hardening", field(&P::missile, &Mis::contact_hardening)));

    r.push_back(vector("slab.size_m", field(&P::slab, &SlabParams::size_m), length(), Direction::Any));
    r.push_back(real("slab.fixed_border_m", field(&P::slab, &SlabParams::fixed_border_m), length_or_zero()));

    r.push_back(boolean("rebar.enabled", field(&P::rebar, &RebarParams::enabled)));
    r.push_back(integer("rebar.bars_per_layer", field(&P::rebar, &RebarParams::bars_per_layer), 1, 10000));
    r.push_back(integer("rebar.des_per_bar", field(&P::rebar, &RebarParams::des_per_bar), 2, 1000000));
    r.push_back(real("rebar.bar_radius_m", field(&P::rebar, &RebarParams::bar_radius_m), radius()));
    r.push_back(real("rebar.cover_m", field(&P::rebar, &RebarParams::cover_m), length_or_zero()));

    r.push_back(real("packing.r_min_m", field(&P::packing, &PackingParams::r_min_m), radius()));
    r.push_back(real("packing.r_max_m", field(&P::packing, &PackingParams::r_max_m), radius()));
    r.push_back(real("packing.solid_fraction", field(&P::packing, &PackingParams::solid_fraction), open_closed(0.0, 0.74)));
    r.push_back(boolean("packing.cylinder_wall", field(&P::packing, &PackingParams::cylinder_wall)));

    r.push_back(text("particles.file", field(&P::particles, &ParticlesParams::file), Emptiness::Allowed,
                     "CSV path x,y,z,radius,vx,vy,vz,material,fixed, relative to the scenario"));
    r.push_back(vector("particles.fcc_block_m", field(&P::particles, &ParticlesParams::fcc_block_m), length_or_zero(), Direction::Any));
    r.push_back(real("particles.fcc_radius_m", field(&P::particles, &ParticlesParams::fcc_radius_m), closed(0.0, B::kMaxRadius_m)));
    r.push_back(vector("particles.fcc_velocity_m_s", field(&P::particles, &ParticlesParams::fcc_velocity_m_s), speed_component(), Direction::Any));

    using Spe = SpecimenParams;
    r.push_back(real("specimen.diameter_m", field(&P::specimen, &Spe::diameter_m), length()));
    r.push_back(real("specimen.height_m", field(&P::specimen, &Spe::height_m), length()));
    r.push_back(real("specimen.edge_m", field(&P::specimen, &Spe::edge_m), length()));
    r.push_back(real("specimen.strain_rate_s", field(&P::specimen, &Spe::strain_rate_s), open_closed(0.0, B::kMaxStrainRate_s)));
    r.push_back(real("specimen.platen_friction_deg", field(&P::specimen, &Spe::platen_friction_deg), angle_deg()));
    r.push_back(choice("specimen.ends", field(&P::specimen, &Spe::ends),
                       {{"clamped", SpecimenEnds::Clamped}, {"walls", SpecimenEnds::Walls}}));
    r.push_back(real("specimen.stop_stress_ratio", field(&P::specimen, &Spe::stop_stress_ratio), closed_open(0.0, 1.0)));
    r.push_back(real("specimen.max_strain", field(&P::specimen, &Spe::max_strain), strain()));
    r.push_back(real("specimen.max_mean_stress_pa", field(&P::specimen, &Spe::max_mean_stress_pa), stress()));

    r.push_back(real("link.r1_m", field(&P::link, &LinkDriverParams::r1_m), radius()));
    r.push_back(real("link.r2_m", field(&P::link, &LinkDriverParams::r2_m), radius()));
    r.push_back(real("link.d_init_m", field(&P::link, &LinkDriverParams::d_init_m), closed(0.0, 2.0 * B::kMaxRadius_m)));
    return r;
  }();
  return rules;
}

// The keys of one [[walls]] entry (SPEC 1, 3.7).
const std::vector<Rule<WallParams>>& wall_rules() {
  static const std::vector<Rule<WallParams>> rules = [] {
    std::vector<Rule<WallParams>> r;
    r.push_back(vector("point_m", wall_field(&WallParams::point_m), coordinate(), Direction::Any));
    r.push_back(vector("normal", wall_field(&WallParams::normal), any_number(), Direction::Unit));
    r.push_back(vector("velocity_m_s", wall_field(&WallParams::velocity_m_s), speed_component(), Direction::Any));
    r.push_back(real("friction_deg", wall_field(&WallParams::friction_deg), angle_deg()));
    return r;
  }();
  return rules;
}



std::string section_of(const std::string& key) { return key.substr(0, key.find('.')); }

std::vector<std::string> section_names() {
  std::vector<std::string> names;
  for (const auto& rule : param_rules()) {
    const std::string section = section_of(rule.key);
    if (std::find(names.begin(), names.end(), section) == names.end()) names.push_back(section);
  }
  return names;
}

bool is_section(const std::string& name) {
  const auto names = section_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string known_sections() {
  std::vector<std::string> shown;
  for (const auto& name : section_names()) shown.push_back("[" + name + "]");
  shown.push_back("[[" + kWalls + "]]");
  return join(shown, ", ");
}

std::string known_keys_in(const std::string& section) {
  std::vector<std::string> keys;
  for (const auto& rule : param_rules())
    if (section_of(rule.key) == section) keys.push_back(rule.key.substr(section.size() + 1));
  return join(keys, ", ");
}

std::string known_wall_keys() {
  std::vector<std::string> keys;
  for (const auto& rule : wall_rules()) keys.push_back(rule.key);
  return join(keys, ", ");
}

std::string unknown_key_message(const std::string& key) {
  const std::string section = section_of(key);
  if (section == key)
    return "unknown key " + quote_input(key) + "; keys are SECTION.KEY, with sections " + known_sections();
  if (!is_section(section))
    return "unknown section [" + printable(section, 60) + "] in " + quote_input(key) + "; known sections: " + known_sections();
  return "unknown key " + quote_input(key) + "; known keys in [" + section + "]: " + known_keys_in(section);
}

}  // namespace demcrete::scenario_schema
