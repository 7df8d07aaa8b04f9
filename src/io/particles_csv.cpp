// Particle CSV import/export (SPEC 4 "Import", SPEC 7 final.csv). The reader
// scans the file in memory with std::from_chars, a few hundred thousand rows in a
// fraction of a second; every bad input is an InputError naming the line.
#include "io/particles_csv.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string_view>
#include <system_error>

#include "core/error.hpp"
#include "io/input_bounds.hpp"
#include "io/input_file.hpp"

namespace demcrete {
namespace {

// The columns, in the order the writer uses.
enum Column { kX, kY, kZ, kRadius, kVx, kVy, kVz, kMaterial, kFixed, kColumnCount };
constexpr std::array<std::string_view, kColumnCount> kColumnNames{
    "x", "y", "z", "radius", "vx", "vy", "vz", "material", "fixed"};
constexpr const char* kHeader = "x,y,z,radius,vx,vy,vz,material,fixed";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string shown(std::string_view field) {
  constexpr std::size_t kMaxShown = 40;
  if (field.size() > kMaxShown) return "'" + std::string(field.substr(0, kMaxShown)) + "...'";
  return "'" + std::string(field) + "'";
}

// Splits on commas into `fields`; returns the number of fields (may exceed the array).
std::size_t split(std::string_view line, std::array<std::string_view, kColumnCount>& fields) {
  std::size_t count = 0;
  while (true) {
    const auto comma = line.find(',');
    const std::string_view field = trim(line.substr(0, comma));
    if (count < kColumnCount) fields[count] = field;
    ++count;
    if (comma == std::string_view::npos) return count;
    line.remove_prefix(comma + 1);
  }
}

class Reader {
 public:
  explicit Reader(const std::string& path)
      : path_(path), lines_(path, bounds::kMaxParticleCsvBytes, "particle CSV", kHeader) {}

  std::vector<ParticleRecord> read() {
    std::vector<ParticleRecord> particles;
    std::error_code ec;
    const auto size = std::filesystem::file_size(path_, ec);
    if (!ec) particles.reserve(static_cast<std::size_t>(size / 128));  // rows are ~100-200 bytes
    const std::string_view header = lines_.header();
    read_header(header, lines_.header_line());
    std::string_view line;
    while (lines_.next_row(line)) {
      particles.push_back(read_row(line, lines_.line()));
      row_lines_.push_back(lines_.line());
    }
    refuse_coincident(particles);
    return particles;
  }

 private:
  void read_header(std::string_view line, long line_number) {
    std::array<bool, kColumnCount> seen{};
    std::size_t index = 0;
    const std::string expected = std::string("; expected the header ") + kHeader + " (columns in any order)";
    while (true) {
      const auto comma = line.find(',');
      const std::string_view name = trim(line.substr(0, comma));
      int column = -1;
      for (int c = 0; c < kColumnCount; ++c)
        if (kColumnNames[c] == name) column = c;
      if (column < 0)
        throw InputError(path_, line_number, "unknown column " + shown(name) + " in the header" + expected);
      if (seen[column])
        throw InputError(path_, line_number, "column " + shown(name) + " appears twice in the header" + expected);
      seen[column] = true;
      if (index < kColumnCount) column_of_field_[index] = static_cast<Column>(column);
      ++index;
      if (comma == std::string_view::npos) break;
      line.remove_prefix(comma + 1);
    }
    for (int c = 0; c < kColumnCount; ++c)
      if (!seen[c])
        throw InputError(path_, line_number,
                         "column " + shown(kColumnNames[c]) + " is missing from the header" + expected);
  }

  ParticleRecord read_row(std::string_view line, long line_number) {
    std::array<std::string_view, kColumnCount> fields;
    const std::size_t count = split(line, fields);
    if (count != kColumnCount)
      throw InputError(path_, line_number,
                       "expected 9 comma-separated fields (" + std::string(kHeader) + "), got " +
                           std::to_string(count));
    std::array<std::string_view, kColumnCount> by_column;
    for (std::size_t i = 0; i < kColumnCount; ++i) by_column[column_of_field_[i]] = fields[i];

    ParticleRecord p{};
    p.position = Vec3(number(by_column, kX, line_number), number(by_column, kY, line_number),
                      number(by_column, kZ, line_number));
    for (Column c : {kX, kY, kZ})
      within(p.position[c], -bounds::kMaxCoordinate_m, bounds::kMaxCoordinate_m, by_column, c, "m", line_number);
    p.radius = number(by_column, kRadius, line_number);
    within(p.radius, bounds::kMinRadius_m, bounds::kMaxRadius_m, by_column, kRadius, "m", line_number);
    p.velocity = Vec3(number(by_column, kVx, line_number), number(by_column, kVy, line_number),
                      number(by_column, kVz, line_number));
    for (Column c : {kVx, kVy, kVz})
      within(p.velocity[c - kVx], -bounds::kMaxSpeed_m_s, bounds::kMaxSpeed_m_s, by_column, c, "m/s",
             line_number);

    const std::string_view material = by_column[kMaterial];
    if (material == "concrete" || material == "0") {
      p.material = Material::Concrete;
    } else if (material == "steel" || material == "1") {
      p.material = Material::Steel;
    } else {
      throw InputError(path_, line_number,
                       "column 'material': expected concrete or steel (or 0 or 1), got " + shown(material));
    }

    const std::string_view fixed = by_column[kFixed];
    if (fixed != "0" && fixed != "1")
      throw InputError(path_, line_number, "column 'fixed': expected 0 or 1, got " + shown(fixed));
    p.fixed = fixed == "1";
    return p;
  }

  // Two DEs at the same position have no contact normal (0/0): refused, at the
  // later of the two lines. A sort of the positions, O(N log N).
  void refuse_coincident(const std::vector<ParticleRecord>& particles) const {
    std::vector<std::size_t> order(particles.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto key = [&](std::size_t i) {
      const Vec3& x = particles[i].position;
      return std::array<double, 3>{x.x(), x.y(), x.z()};
    };
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return key(a) != key(b) ? key(a) < key(b) : a < b;
    });
    for (std::size_t k = 1; k < order.size(); ++k) {
      if (key(order[k - 1]) != key(order[k])) continue;
      const std::size_t first = std::min(order[k - 1], order[k]), second = std::max(order[k - 1], order[k]);
      throw InputError(path_, row_lines_[second],
                       "this DE is at the same position as the DE of line " + std::to_string(row_lines_[first]) +
                           "; expected distinct positions (two DEs at one point have no contact normal)");
    }
  }

  // The physical bounds of io/input_bounds.hpp.
  void within(double value, double lo, double hi, const std::array<std::string_view, kColumnCount>& by_column,
              Column column, const char* unit, long line_number) const {
    if (value >= lo && value <= hi) return;
    char range[96];
    std::snprintf(range, sizeof range, "[%g, %g] %s", lo, hi, unit);
    throw InputError(path_, line_number,
                     "column '" + std::string(kColumnNames[column]) + "': " + shown(by_column[column]) +
                         " is out of range; expected a number in " + range);
  }

  double number(const std::array<std::string_view, kColumnCount>& by_column, Column column,
                long line_number) const {
    std::string_view field = by_column[column];
    const std::string_view original = field;
    if (!field.empty() && field.front() == '+') field.remove_prefix(1);  // from_chars refuses '+'
    double value = 0.0;
    const auto result = std::from_chars(field.data(), field.data() + field.size(), value);
    const bool whole = !field.empty() && result.ec == std::errc() && result.ptr == field.data() + field.size() &&
                       !(field.front() == '-' && original.front() == '+');
    if (whole && std::isfinite(value)) return value;
    const std::string where = "column '" + std::string(kColumnNames[column]) + "': ";
    if (result.ec == std::errc::result_out_of_range)
      throw InputError(path_, line_number,
                       where + "expected a number within double range, got " + shown(original));
    if (!whole) throw InputError(path_, line_number, where + "expected a number, got " + shown(original));
    throw InputError(path_, line_number, where + "expected a finite number, got " + shown(original));
  }

  std::string path_;
  CsvLines lines_;  // the one CSV rule (io/input_file.hpp)
  std::array<Column, kColumnCount> column_of_field_{};
  std::vector<long> row_lines_;  // the line of each particle read
};

// Buffered writer of the CSV text; flushes in large blocks.
class Writer {
 public:
  explicit Writer(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "wb"), &std::fclose) {
    if (!file_) fail();
    buffer_.reserve(kBlock + 1024);
  }

  void text(std::string_view s) { buffer_.append(s); }
  // 17 significant digits (%.17g): enough to give back the same double.
  void number(double x) {
    std::array<char, 32> digits{};
    const auto result = std::to_chars(digits.data(), digits.data() + digits.size(), x,
                                      std::chars_format::general, 17);
    buffer_.append(digits.data(), result.ptr);
  }
  void end_row() {
    buffer_.push_back('\n');
    if (buffer_.size() >= kBlock) flush();
  }
  void close() {
    flush();
    if (std::fclose(file_.release()) != 0) fail();
  }

 private:
  static constexpr std::size_t kBlock = 1 << 20;
  void flush() {
    if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_.get()) != buffer_.size()) fail();
    buffer_.clear();
  }
  [[noreturn]] void fail() const {
    throw InputError(path_, 0, std::string("cannot write the particle file: ") + std::strerror(errno));
  }

  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::string buffer_;
};

void write_row(Writer& out, const Vec3& x, double r, const Vec3& v, Material m, bool fixed) {
  for (int k = 0; k < 3; ++k) {
    out.number(x[k]);
    out.text(",");
  }
  out.number(r);
  for (int k = 0; k < 3; ++k) {
    out.text(",");
    out.number(v[k]);
  }
  out.text(",");
  out.text(material_name(m));
  out.text(fixed ? ",1" : ",0");
  out.end_row();
}

}  // namespace

std::vector<ParticleRecord> read_particles_csv(const std::string& path) { return Reader(path).read(); }

void write_particles_csv(const std::string& path, const std::vector<ParticleRecord>& particles) {
  Writer out(path);
  out.text(kHeader);
  out.end_row();
  for (const auto& p : particles) write_row(out, p.position, p.radius, p.velocity, p.material, p.fixed);
  out.close();
}

void write_particles_csv(const std::string& path, const std::vector<Vec3>& position,
                         const std::vector<double>& radius, const std::vector<Vec3>& velocity,
                         const std::vector<Material>& material, const std::vector<std::uint8_t>& fixed) {
  const std::size_t n = position.size();
  assert(radius.size() == n && velocity.size() == n && material.size() == n && fixed.size() == n);
  Writer out(path);
  out.text(kHeader);
  out.end_row();
  for (std::size_t i = 0; i < n; ++i) write_row(out, position[i], radius[i], velocity[i], material[i], fixed[i] != 0);
  out.close();
}

void write_particles_csv(const std::string& path, const ParticleStore& particles) {
  write_particles_csv(path, particles.position, particles.radius, particles.velocity, particles.material,
                      particles.fixed);
}

}  // namespace demcrete
