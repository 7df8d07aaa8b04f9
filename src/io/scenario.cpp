// Scenario loading (SPEC 3.8, 7). The schema below is the single list of keys:
// each row names a dotted key, its type, where it goes in Params and what values
// it allows. Reading a file, applying --set and describe_parameters() all go
// through it.
#include "io/scenario.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <utility>

#include "core/error.hpp"
#include "io/input_bounds.hpp"
#include "io/input_file.hpp"

namespace demcrete {
namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();
const std::string kSetFile = "--set";  // the "file" of errors in overrides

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

std::string in_quotes(std::string_view s) { return "\"" + printable(s, 60) + "\""; }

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

// A problem with one value, before the caller adds the key and the location.
// `line` is set when it concerns a sub-node (an array element).
struct BadValue {
  std::string message;
  long line = -1;
};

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

enum class Kind { Real, Integer, Boolean, Text, Vector, Choice };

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

// A value read from TOML with its type checked; ranges are checked on storing.
struct Value {
  double real = 0.0;
  std::int64_t integer = 0;
  bool boolean = false;
  std::string text;
  std::array<double, 3> vector{};
};

// --- the schema ------------------------------------------------------------------

// Target is Params for the sections and WallParams for one [[walls]] entry.
template <class Target>
struct Rule {
  std::string key;                   // "concrete.young_pa"; for walls "normal"
  Kind kind = Kind::Real;
  std::string allowed;               // "> 0", "[0, 1)", "\"flat\" | \"ogive\"", ...
  std::vector<std::string> choices;  // Kind::Choice only
  std::function<void(Target&, const Value&)> store;  // checks the range, throws BadValue
  std::function<std::string(const Target&)> show;   // current value, as TOML
};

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

    r.push_back(choice("simulation.type", field(&P::simulation, &Sim::type),
                       {{"free", "free"}, {"impact", "impact"}, {"uniaxial", "uniaxial"},
                        {"hydrostatic", "hydrostatic"}, {"tension", "tension"}}));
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

    r.push_back(choice("concrete.law", field(&P::concrete, &Con::law),
                       {{"hardening", ConcreteLaw::Hardening}, {"brittle", ConcreteLaw::Brittle}}));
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

const std::string kWalls = "walls";

template <class Target>
const Rule<Target>* find_rule(const std::vector<Rule<Target>>& rules, std::string_view key) {
  for (const auto& rule : rules)
    if (rule.key == key) return &rule;
  return nullptr;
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

// --- reading values --------------------------------------------------------------

std::string expectation(Kind kind, const std::vector<std::string>& choices) {
  switch (kind) {
    case Kind::Real: return "a number (float)";
    case Kind::Integer: return "an integer";
    case Kind::Boolean: return "a boolean (true or false)";
    case Kind::Text: return "a string";
    case Kind::Vector: return "an array of 3 numbers";
    case Kind::Choice: {
      std::vector<std::string> names;
      for (const auto& c : choices) names.push_back(in_quotes(c));
      return "one of " + join(names, ", ");
    }
  }
  return "?";
}

// A finite number from an integer or float node; nullopt for other types.
std::optional<double> number_of(const toml::node& node) {
  if (auto i = node.value_exact<std::int64_t>()) return static_cast<double>(*i);
  if (auto d = node.value_exact<double>()) return *d;
  return std::nullopt;
}

template <class Target>
Value read_value(const Rule<Target>& rule, const toml::node& node) {
  const std::string expected = expectation(rule.kind, rule.choices);
  const auto wrong_type = [&] { return BadValue{"expected " + expected + ", got " + describe_node(node)}; };
  Value v;
  switch (rule.kind) {
    case Kind::Real: {
      const auto x = number_of(node);
      if (!x) throw wrong_type();
      if (!std::isfinite(*x)) throw BadValue{"expected a finite number, got " + format_number(*x)};
      v.real = *x;
      break;
    }
    case Kind::Integer: {
      if (auto i = node.value_exact<std::int64_t>()) {
        v.integer = *i;
      } else if (auto d = node.value_exact<double>();
                 d && std::isfinite(*d) && std::trunc(*d) == *d && std::fabs(*d) < 9.2e18) {
        v.integer = static_cast<std::int64_t>(*d);  // 1e6 is an integral float: accepted
      } else {
        throw wrong_type();
      }
      break;
    }
    case Kind::Boolean: {
      const auto b = node.value_exact<bool>();
      if (!b) throw wrong_type();
      v.boolean = *b;
      break;
    }
    case Kind::Text: {
      const auto s = node.value_exact<std::string>();
      if (!s) throw wrong_type();
      v.text = *s;
      break;
    }
    case Kind::Choice: {
      const auto s = node.value_exact<std::string>();
      if (!s || std::find(rule.choices.begin(), rule.choices.end(), *s) == rule.choices.end())
        throw wrong_type();
      v.text = *s;
      break;
    }
    case Kind::Vector: {
      const toml::array* array = node.as_array();
      if (!array || array->size() != 3) throw wrong_type();
      for (std::size_t k = 0; k < 3; ++k) {
        const toml::node& element = *array->get(k);
        const auto x = number_of(element);
        if (!x || !std::isfinite(*x))
          throw BadValue{"expected an array of 3 finite numbers, element " + std::to_string(k) + " is " +
                             describe_node(element),
                         line_of(element)};
        v.vector[k] = *x;
      }
      break;
    }
  }
  return v;
}

// Reads, checks and stores one TOML value; errors carry `file` and the node's line.
template <class Target>
void store_node(const Rule<Target>& rule, Target& target, const toml::node& node,
                const std::string& shown_key, const std::string& file) {
  try {
    rule.store(target, read_value(rule, node));
  } catch (const BadValue& bad) {
    throw InputError(file, bad.line >= 0 ? bad.line : line_of(node), shown_key + ": " + bad.message);
  }
}

// The same for the VALUE of an override: a TOML value, or bare text for string keys.
template <class Target>
void store_text(const Rule<Target>& rule, Target& target, const std::string& text,
                const std::string& shown_key) {
  toml::table document;
  bool parsed = false;
  try {
    document = toml::parse("v = " + text);
    parsed = true;
  } catch (const toml::parse_error&) {
  }
  const toml::node* node = parsed ? document.get("v") : nullptr;
  try {
    if (rule.kind == Kind::Text || rule.kind == Kind::Choice) {
      if (node && node->is_string()) {
        rule.store(target, read_value(rule, *node));
      } else {
        rule.store(target, read_value(rule, toml::value<std::string>(text)));
      }
    } else if (!node) {
      throw BadValue{"expected " + expectation(rule.kind, rule.choices) + ", got " + quote_input(text) +
                     ", which is not a TOML value"};
    } else {
      rule.store(target, read_value(rule, *node));
    }
  } catch (const BadValue& bad) {
    throw InputError(kSetFile, 0, shown_key + ": " + bad.message);
  }
}

// --- the loader --------------------------------------------------------------------

using Origin = KeyOrigin;

constexpr const char* kSteps = "simulation.steps";
constexpr const char* kDuration = "simulation.duration_s";

struct Loading {
  Params params;
  std::string file;       // for messages
  std::string directory;  // for relative paths given in the file
  std::map<std::string, Origin> given;          // key -> where it was last given
  std::map<std::string, long> section_lines;    // section -> line of its table
};

std::string wall_key(std::size_t index, const std::string& key) {
  return kWalls + "." + std::to_string(index) + "." + key;
}

void read_walls(Loading& state, const toml::node& node, long key_line) {
  const toml::array* array = node.as_array();
  if (!array)
    throw InputError(state.file, key_line,
                     "walls: expected an array of tables [[walls]], got " + describe_node(node));
  state.params.walls.clear();
  for (std::size_t index = 0; index < array->size(); ++index) {
    const toml::node& entry = *array->get(index);
    const toml::table* table = entry.as_table();
    if (!table)
      throw InputError(state.file, line_of(entry),
                       "walls." + std::to_string(index) + ": expected a table of wall keys (" +
                           known_wall_keys() + "), got " + describe_node(entry));
    WallParams wall;
    for (auto&& [key, value] : *table) {
      const std::string name(key.str());
      const Rule<WallParams>* rule = find_rule(wall_rules(), name);
      if (!rule)
        throw InputError(state.file, static_cast<long>(key.source().begin.line),
                         "unknown key " + quote_input(wall_key(index, name)) + "; known keys in [[walls]]: " +
                             known_wall_keys());
      store_node(*rule, wall, value, wall_key(index, name), state.file);
    }
    state.params.walls.push_back(wall);
  }
}

void read_document(Loading& state, const toml::table& root) {
  for (auto&& [section_key, node] : root) {
    const std::string section(section_key.str());
    const long key_line = static_cast<long>(section_key.source().begin.line);
    if (section == kWalls) {
      read_walls(state, node, key_line);
      continue;
    }
    if (!is_section(section)) {
      if (node.is_table() || node.is_array_of_tables())
        throw InputError(state.file, key_line,
                         "unknown section [" + printable(section, 60) + "]; known sections: " + known_sections());
      throw InputError(state.file, key_line,
                       "unknown key " + quote_input(section) + " at top level; keys belong in a section: " +
                           known_sections());
    }
    const toml::table* table = node.as_table();
    if (!table)
      throw InputError(state.file, key_line,
                       quote_input(section) + " must be a section [" + printable(section, 60) + "], got " + describe_node(node));
    state.section_lines[section] = line_of(node);
    for (auto&& [key, value] : *table) {
      const std::string dotted = section + "." + std::string(key.str());
      const Rule<Params>* rule = find_rule(param_rules(), dotted);
      if (!rule)
        throw InputError(state.file, static_cast<long>(key.source().begin.line),
                         unknown_key_message(dotted));
      store_node(*rule, state.params, value, dotted, state.file);
      state.given[dotted] = Origin{state.file, line_of(value)};
    }
  }
  if (state.given.count(kSteps) && state.given.count(kDuration)) {
    const Origin& later = std::max(state.given[kSteps], state.given[kDuration],
                                   [](const Origin& a, const Origin& b) { return a.line < b.line; });
    throw InputError(state.file, later.line,
                     "simulation.steps and simulation.duration_s are both given; expected only one of them");
  }
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(first, last - first + 1));
}

// Applies one override and returns its dotted key (walls.N.key for walls).
std::string apply_assignment(Params& p, const std::string& assignment) {
  // One line of text: a NUL or a newline would cut or split the value unseen.
  for (const char c : assignment)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f)
      throw InputError(kSetFile, 0,
                       "control byte in " + quote_input(assignment) + "; expected KEY=VALUE on one line of text");
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw InputError(kSetFile, 0, "expected KEY=VALUE (e.g. simulation.steps=100), got " + quote_input(assignment));
  const std::string key = trim(std::string_view(assignment).substr(0, eq));
  const std::string text = trim(std::string_view(assignment).substr(eq + 1));
  if (key.empty())
    throw InputError(kSetFile, 0, "expected KEY=VALUE with a dotted KEY, got " + quote_input(assignment));

  if (section_of(key) == kWalls) {
    // walls.N.key: N indexes the walls, N == count appends a default wall.
    const std::string rest = key.size() > kWalls.size() ? key.substr(kWalls.size() + 1) : "";
    const auto dot = rest.find('.');
    std::size_t index = 0;
    const std::string digits = rest.substr(0, dot);
    const auto parsed = std::from_chars(digits.data(), digits.data() + digits.size(), index);
    const bool index_ok = !digits.empty() && parsed.ec == std::errc() &&
                          parsed.ptr == digits.data() + digits.size() && dot != std::string::npos;
    if (!index_ok || index > p.walls.size())
      throw InputError(kSetFile, 0,
                       quote_input(key) + ": expected walls.N.KEY with N in 0.." + std::to_string(p.walls.size()) +
                           " (N = " + std::to_string(p.walls.size()) + " appends a wall) and KEY one of " +
                           known_wall_keys());
    const std::string name = rest.substr(dot + 1);
    const Rule<WallParams>* rule = find_rule(wall_rules(), name);
    if (!rule)
      throw InputError(kSetFile, 0,
                       "unknown key " + quote_input(key) + "; known keys in [[walls]]: " + known_wall_keys());
    WallParams wall = index < p.walls.size() ? p.walls[index] : WallParams{};
    store_text(*rule, wall, text, key);
    if (index < p.walls.size()) {
      p.walls[index] = wall;
    } else {
      p.walls.push_back(wall);
    }
    return key;
  }

  const Rule<Params>* rule = find_rule(param_rules(), key);
  if (!rule) throw InputError(kSetFile, 0, unknown_key_message(key));
  store_text(*rule, p, text, key);
  // One of steps and duration_s says how long to run: the override replaces the other.
  if (key == kSteps) p.simulation.duration_s = 0.0;
  if (key == kDuration) p.simulation.steps = 0;
  return key;
}

void apply_sets(Loading& state, const std::vector<std::string>& sets) {
  bool steps_set = false;
  bool duration_set = false;
  for (const auto& assignment : sets) {
    const std::string key = apply_assignment(state.params, assignment);
    if (key == kSteps) {
      steps_set = true;
      state.given.erase(kDuration);
    }
    if (key == kDuration) {
      duration_set = true;
      state.given.erase(kSteps);
    }
    if (steps_set && duration_set)
      throw InputError(kSetFile, 0,
                       "simulation.steps and simulation.duration_s are both set; expected only one of them");
    state.given[key] = Origin{kSetFile, 0};
  }
}

// Where to report a rule that involves several keys: an override if any, else the
// last line among them, else the start of the file.
Origin origin_of(const Loading& state, const std::vector<std::string>& keys) {
  Origin best{state.file, 0};
  bool found = false;
  for (const auto& key : keys) {
    const auto it = state.given.find(key);
    if (it == state.given.end()) continue;
    if (it->second.file == kSetFile) return it->second;
    if (!found || it->second.line > best.line) best = it->second;
    found = true;
  }
  return best;
}

// DEs the scenario asks to build, estimated from below: more than
// bounds::kMaxParticles is refused (memory, and hours per step) before packing.
void check_particle_count(const Loading& state) {
  const Params& p = state.params;
  const auto refuse = [&](const std::vector<std::string>& keys, double count, const std::string& what) {
    if (count <= static_cast<double>(bounds::kMaxParticles)) return;
    const Origin at = origin_of(state, keys);
    throw InputError(at.file, at.line,
                     what + " would hold about " + format_number(std::round(count)) + " DEs; expected at most " +
                         std::to_string(bounds::kMaxParticles) + " (larger DEs or a smaller specimen)");
  };
  const double pi = 3.141592653589793;
  if (p.particles.file.empty() && p.particles.fcc_radius_m > 0.0) {
    if (p.particles.fcc_radius_m < bounds::kMinRadius_m) {
      const Origin at = origin_of(state, {"particles.fcc_radius_m"});
      throw InputError(at.file, at.line,
                       "particles.fcc_radius_m: " + format_number(p.particles.fcc_radius_m) +
                           " is out of range; expected 0 (no block) or a radius in [" +
                           format_number(bounds::kMinRadius_m) + ", " + format_number(bounds::kMaxRadius_m) + "]");
    }
    double count = 1.0;
    for (double edge : p.particles.fcc_block_m) count *= edge / (2.0 * p.particles.fcc_radius_m) + 1.0;
    refuse({"particles.fcc_block_m", "particles.fcc_radius_m"}, count, "the FCC block");
  }
  // A packing at solid fraction f of DEs no larger than r_max.
  const double de_volume = 4.0 / 3.0 * pi * std::pow(p.packing.r_max_m, 3);
  const auto packed = [&](double volume) { return p.packing.solid_fraction * volume / de_volume; };
  const std::vector<std::string> packing_keys{"packing.r_max_m", "packing.solid_fraction"};
  const std::string& type = p.simulation.type;
  if (type == "impact") {
    std::vector<std::string> keys = packing_keys;
    keys.push_back("slab.size_m");
    refuse(keys, packed(p.slab.size_m[0] * p.slab.size_m[1] * p.slab.size_m[2]), "the slab");
    if (p.rebar.enabled)  // four grid layers
      refuse({"rebar.bars_per_layer", "rebar.des_per_bar"},
             4.0 * p.rebar.bars_per_layer * static_cast<double>(p.rebar.des_per_bar), "the rebar");
  } else if (type == "uniaxial" || type == "tension") {
    std::vector<std::string> keys = packing_keys;
    keys.insert(keys.end(), {"specimen.diameter_m", "specimen.height_m"});
    const double radius = 0.5 * p.specimen.diameter_m;
    refuse(keys, packed(pi * radius * radius * p.specimen.height_m), "the cylinder");
  } else if (type == "hydrostatic") {
    std::vector<std::string> keys = packing_keys;
    keys.push_back("specimen.edge_m");
    refuse(keys, packed(std::pow(p.specimen.edge_m, 3)), "the cube");
  }
}

void finish(Loading& state, const std::string& default_name) {
  Params& p = state.params;
  if (p.packing.r_min_m > p.packing.r_max_m) {
    const Origin at = origin_of(state, {"packing.r_min_m", "packing.r_max_m"});
    throw InputError(at.file, at.line,
                     "packing.r_min_m = " + format_number(p.packing.r_min_m) + " exceeds packing.r_max_m = " +
                         format_number(p.packing.r_max_m) + "; expected r_min_m <= r_max_m");
  }
  if (p.simulation.name.empty()) p.simulation.name = bounds::plain_name_from(default_name);

  // particles.file: relative to the scenario when it comes from the file (SPEC 7).
  std::string& particle_file = p.particles.file;
  const auto given_file = state.given.find("particles.file");
  const bool from_scenario = given_file != state.given.end() && given_file->second.file != kSetFile;
  if (!particle_file.empty() && from_scenario && fs::path(particle_file).is_relative() &&
      !state.directory.empty())
    particle_file = (fs::path(state.directory) / particle_file).lexically_normal().string();

  const bool fcc_block = p.particles.fcc_radius_m > 0.0;
  if (particle_file.empty() && !fcc_block && p.simulation.type == "free") {
    Origin at = origin_of(state, {"simulation.type"});
    const auto table = state.section_lines.find("particles");
    if (table != state.section_lines.end() && at.file != kSetFile) at = Origin{state.file, table->second};
    if (at.line == 0 && at.file != kSetFile) at.line = 1;
    throw InputError(at.file, at.line,
                     "particles.file is missing; a \"free\" scenario (simulation.type) needs "
                     "particles.file = \"PATH.csv\" with columns x,y,z,radius,vx,vy,vz,material,fixed "
                     "(or particles.fcc_radius_m > 0 with particles.fcc_block_m)");
  }
  check_particle_count(state);
  if (!particle_file.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(particle_file, ec)) {
      const Origin at = origin_of(state, {"particles.file"});
      const char* why = fs::exists(particle_file, ec) ? "is not a regular file" : "does not exist";
      throw InputError(at.file, at.line,
                       "particles.file: missing file " + quote_input(particle_file, 200) + " (" + why +
                           "); expected an existing CSV file, relative paths taken from the scenario's "
                           "directory");
    }
  }
  if (p.simulation.type == "free" && p.simulation.steps <= 0 && p.simulation.duration_s <= 0.0) {
    Origin at = origin_of(state, {"simulation.type"});
    const auto table = state.section_lines.find("simulation");
    if (at.line == 0 && table != state.section_lines.end()) at.line = table->second;
    if (at.line == 0 && at.file != kSetFile) at.line = 1;
    throw InputError(at.file, at.line,
                     "a \"free\" scenario needs simulation.steps (1 to " + std::to_string(bounds::kMaxSteps) +
                         ") or simulation.duration_s (> 0 s, at most " + format_number(bounds::kMaxDuration_s) +
                         " s)");
  }
}

std::string single_line(std::string_view s) {
  std::string out(s);
  std::replace(out.begin(), out.end(), '\n', ' ');
  std::replace(out.begin(), out.end(), '\r', ' ');
  return out;
}

Scenario load(const std::string& toml_text, const std::string& file, const std::string& directory,
              const std::string& default_name, const std::vector<std::string>& sets) {
  Loading state;
  state.file = file;
  state.directory = directory;
  toml::table root;
  try {
    root = toml::parse(toml_text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<long>(e.source().begin.line),
                     "malformed TOML: " + single_line(e.description()));
  }
  read_document(state, root);
  apply_sets(state, sets);
  finish(state, default_name);
  return Scenario{std::move(state.params), file, directory, std::move(state.given)};
}

}  // namespace

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& sets) {
  // A regular file of at most 1 MiB (io/input_file.hpp): no FIFO, no /dev/zero.
  const std::string text = read_input_file(path, bounds::kMaxScenarioBytes, "scenario file");
  std::string directory = fs::path(path).parent_path().string();
  if (directory.empty()) directory = ".";
  return load(text, path, directory, fs::path(path).stem().string(), sets);
}

Scenario load_scenario_text(const std::string& toml_text, const std::string& label,
                            const std::string& directory, const std::vector<std::string>& sets) {
  return load(toml_text, "<embedded:" + label + ">", directory, label, sets);
}

Scenario load_scenario_source(const std::string& toml_text, const std::string& file, const std::string& directory,
                              const std::string& default_name, const std::vector<std::string>& sets) {
  return load(toml_text, file, directory, default_name, sets);
}

void apply_set(Params& p, const std::string& assignment) { apply_assignment(p, assignment); }

InputError Scenario::error_at(const std::vector<std::string>& keys, const std::string& message) const {
  KeyOrigin best{file, 0};
  bool found = false;
  for (const auto& key : keys) {
    const auto it = origins.find(key);
    if (it == origins.end()) continue;
    if (it->second.file == kSetFile) return InputError(kSetFile, 0, message);
    if (!found || it->second.line > best.line) best = it->second;
    found = true;
  }
  return InputError(best.file, best.line, message);
}

std::vector<std::pair<std::string, std::string>> parameter_values(const Params& p) {
  std::vector<std::pair<std::string, std::string>> values;
  for (const auto& rule : param_rules()) values.emplace_back(rule.key, rule.show(p));
  for (std::size_t w = 0; w < p.walls.size(); ++w)
    for (const auto& rule : wall_rules()) values.emplace_back(wall_key(w, rule.key), rule.show(p.walls[w]));
  return values;
}

std::string describe_parameters() {
  struct Line {
    std::string key, type, value, allowed;
  };
  std::vector<Line> lines;
  const Params defaults;
  for (const auto& rule : param_rules()) {
    std::string value = rule.show(defaults);
    // One of the two says how long to run; by default neither is given.
    if (rule.key == kSteps || rule.key == kDuration) value = "none";
    lines.push_back({rule.key, kind_name(rule.kind), value, rule.allowed});
  }
  const WallParams wall;
  for (const auto& rule : wall_rules())
    lines.push_back({wall_key(0, rule.key).replace(6, 1, "N"), kind_name(rule.kind), rule.show(wall),
                     rule.allowed});
  std::size_t key_width = 0, type_width = 0, value_width = 0;
  for (const auto& l : lines) {
    key_width = std::max(key_width, l.key.size());
    type_width = std::max(type_width, l.type.size());
    value_width = std::max(value_width, l.value.size());
  }
  std::string out;
  for (const auto& l : lines) {
    out += l.key + std::string(key_width - l.key.size() + 2, ' ');
    out += l.type + std::string(type_width - l.type.size() + 2, ' ');
    out += l.value + std::string(value_width - l.value.size() + 2, ' ');
    out += l.allowed + "\n";
  }
  return out;
}

}  // namespace demcrete
