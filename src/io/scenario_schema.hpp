// The schema of scenario keys (io/scenario_schema.cpp), shared by the loader
// (io/scenario.cpp): one rule per dotted key, its type, where it goes in Params
// and its allowed values, with the formatting its messages use. Internal to io.
#pragma once
#include <toml++/toml.h>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/params.hpp"

namespace demcrete::scenario_schema {

inline const std::string kSetFile = "--set";  // the "file" of errors in overrides
inline const std::string kWalls = "walls";

std::string format_number(double x);
std::string in_quotes(std::string_view s);
std::string join(const std::vector<std::string>& items, const std::string& separator);
// What a TOML node is, for "got ..." in messages.
std::string describe_node(const toml::node& node);
long line_of(const toml::node& node);

// A problem with one value, before the caller adds the key and the location.
// `line` is set when it concerns a sub-node (an array element).
struct BadValue {
  std::string message;
  long line = -1;
};

enum class Kind { Real, Integer, Boolean, Text, Vector, Choice };

const char* kind_name(Kind kind);

// A value read from TOML with its type checked; ranges are checked on storing.
struct Value {
  double real = 0.0;
  std::int64_t integer = 0;
  bool boolean = false;
  std::string text;
  std::array<double, 3> vector{};
};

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

// Every key of SPEC 3.8 and params.hpp, section by section; the keys of one [[walls]] entry.
const std::vector<Rule<Params>>& param_rules();
const std::vector<Rule<WallParams>>& wall_rules();

template <class Target>
const Rule<Target>* find_rule(const std::vector<Rule<Target>>& rules, std::string_view key) {
  for (const auto& rule : rules)
    if (rule.key == key) return &rule;
  return nullptr;
}

std::string section_of(const std::string& key);
bool is_section(const std::string& name);
std::string known_sections();
std::string known_wall_keys();
std::string unknown_key_message(const std::string& key);

}  // namespace demcrete::scenario_schema
