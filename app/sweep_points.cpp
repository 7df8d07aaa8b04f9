#include "sweep_points.hpp"

#include "point_runs.hpp"

#include <nlohmann/json.hpp>
#include <set>

#include "core/error.hpp"
#include "io/input_bounds.hpp"
#include "io/input_file.hpp"
#include "point_runs.hpp"

namespace demcrete::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxPoints = 10000;

bool plain_key(const std::string& k) {
  if (k.empty() || k.size() > 200) return false;
  for (const char c : k)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.')) return false;
  return true;
}

bool plain_value(const std::string& v) {
  if (v.empty() || v.size() > 100) return false;
  for (const char c : v)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
          c == '+' || c == '-'))
      return false;
  return true;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = s.find(sep, start);
    parts.push_back(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

// The figures of a point's summary.json in sweep.csv, units in the names as there.
const char* const kColumns[] = {
    "max_penetration_m",     "final_penetration_m",        "perforated",           "outcome",
    "residual_velocity_m_s", "missile_final_velocity_m_s", "slab_mass_kg",         "hardening_fraction_max",
    "tension_fraction_max",  "broken_fraction",            "scabbed_mass_kg",      "spalled_mass_kg",
    "peak_stress_pa",        "young_modulus_pa",           "poisson_ratio",        "tensile_strength_pa",
    "stop_reason",           "simulated_time_s",           "steps",                "threads",
    "wall_s"};

std::string csv_field(const json& v) {
  if (v.is_null()) return "";
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string quoted = "\"";
  for (const char c : s) {
    if (c == '"') quoted += '"';
    quoted += c == '\n' ? ' ' : c;
  }
  return quoted + "\"";
}

}  // namespace

std::vector<VariedKey> parse_vary(const std::vector<std::string>& vary, const std::vector<std::string>& sets) {
  std::set<std::string> set_keys;
  for (const std::string& s : sets) set_keys.insert(s.substr(0, s.find('=')));
  std::vector<VariedKey> varied;
  std::set<std::string> seen;
  std::size_t points = 1;
  for (const std::string& v : vary) {
    const std::size_t eq = v.find('=');
    if (eq == std::string::npos) throw InputError("--vary", -1, "expected KEY=V1,V2,...");
    VariedKey k{v.substr(0, eq), split(v.substr(eq + 1), ',')};
    if (!plain_key(k.key))
      throw InputError("--vary", -1, "the key must be a scenario key such as missile.mass_kg (see demcrete run --keys)");
    if (!seen.insert(k.key).second) throw InputError("--vary", -1, k.key + " is varied twice");
    if (set_keys.count(k.key)) throw InputError("--vary", -1, k.key + " is both varied and set with --set");
    std::set<std::string> distinct;
    for (const std::string& value : k.values) {
      if (!plain_value(value))
        throw InputError("--vary", -1, k.key + ": each value must be a plain scalar (digits, letters, . _ + -), got '" +
                                           value.substr(0, 40) + "'");
      if (!distinct.insert(value).second) throw InputError("--vary", -1, k.key + ": the value " + value + " is given twice");
    }
    points *= k.values.size();
    if (points > kMaxPoints) throw InputError("--vary", -1, "more than 10,000 points");
    varied.push_back(std::move(k));
  }
  return varied;
}

std::vector<SweepPoint> sweep_points(const std::vector<VariedKey>& varied) {
  std::vector<SweepPoint> points(1);
  for (const VariedKey& k : varied) {
    std::vector<SweepPoint> next;
    for (const SweepPoint& p : points)
      for (const std::string& value : k.values) {
        SweepPoint q = p;
        if (!q.name.empty()) q.name += '_';
        q.name += k.key;
        q.name += '-';
        q.name += value;
        std::string set = k.key;
        set += '=';
        set += value;
        q.sets.push_back(std::move(set));
        q.values.push_back(value);
        next.push_back(std::move(q));
      }
    points = std::move(next);
  }
  return points;
}

SweepTable collect_sweep(const fs::path& folder, const std::vector<VariedKey>& varied,
                         const std::vector<SweepPoint>& points) {
  SweepTable table;
  for (const VariedKey& k : varied) {
    table.csv += k.key;
    table.csv += ',';
  }
  table.csv += "status";
  for (const char* c : kColumns) {
    table.csv += ',';
    table.csv += c;
  }
  table.csv += ",folder\n";
  for (const SweepPoint& p : points) {
    json s;
    std::error_code ec;
    const fs::path summary = folder / p.name / "summary.json";
    if (fs::exists(summary, ec)) {
      try {
        s = json::parse(read_input_file(summary.string(), bounds::kMaxScenarioBytes, "summary"));
      } catch (const std::exception&) {
        s = json();
      }
    }
    const bool completed = s.is_object() && s.value("completed", false);
    table.completed += completed ? 1 : 0;
    for (const std::string& v : p.values) {
      table.csv += v;
      table.csv += ',';
    }
    table.csv += completed                     ? "completed"
                 : point_held(folder, p.name) ? "running"
                 : s.is_object()              ? "stopped"
                                              : "missing";
    for (const char* c : kColumns) {
      table.csv += ',';
      table.csv += csv_field(s.is_object() && s.contains(c) ? s[c] : json());
    }
    table.csv += ',';
    table.csv += p.name;
    table.csv += '\n';
  }
  return table;
}

}  // namespace demcrete::app
