// Scenario loading (SPEC 3.8, 7). The schema (io/scenario_schema.cpp) is the
// single list of keys: each row names a dotted key, its type, where it goes in
// Params and what values it allows. Reading a file, applying --set and
// describe_parameters() all go through it.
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
#include "io/scenario_schema.hpp"

namespace demcrete {
namespace {

using namespace scenario_schema;
namespace fs = std::filesystem;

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
    throw InputError(file, bad.line >= 0 ? bad.line : line_of(node), shown_key + ": " + bad.message, shown_key);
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
    throw InputError(kSetFile, 0, shown_key + ": " + bad.message, shown_key);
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
                             known_wall_keys(),
                         wall_key(index, name));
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
                         unknown_key_message(dotted), dotted);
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
                       "unknown key " + quote_input(key) + "; known keys in [[walls]]: " + known_wall_keys(), key);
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
  if (!rule) throw InputError(kSetFile, 0, unknown_key_message(key), key);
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
  } else if (type == "hydrostatic" || type == "oedometric") {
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
  std::string best_key;
  bool found = false;
  for (const auto& key : keys) {
    const auto it = origins.find(key);
    if (it == origins.end()) continue;
    if (it->second.file == kSetFile) return InputError(kSetFile, 0, message, key);
    if (!found || it->second.line > best.line) {
      best = it->second;
      best_key = key;
    }
    found = true;
  }
  return InputError(best.file, best.line, message, found ? best_key : keys.empty() ? "" : keys.front());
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
