#include "io/vtk.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "core/simulation.hpp"

namespace demcrete {

namespace {

// Binary blocks of the appended section, each preceded by its byte count (UInt64).
class AppendedData {
 public:
  std::uint64_t add(const void* data, std::size_t bytes) {
    const std::uint64_t offset = buffer_.size();
    const std::uint64_t header = bytes;
    append(&header, sizeof header);
    append(data, bytes);
    return offset;
  }
  const std::string& bytes() const { return buffer_; }

 private:
  void append(const void* data, std::size_t n) { buffer_.append(static_cast<const char*>(data), n); }
  std::string buffer_;
};

std::string data_array(const char* type, const std::string& name, int components, std::uint64_t offset) {
  char line[256];
  std::snprintf(line, sizeof line,
                "<DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"appended\" offset=\"%llu\"/>\n",
                type, name.c_str(), components, static_cast<unsigned long long>(offset));
  return line;
}

}  // namespace

void write_vtu(const std::string& path, const std::vector<Vec3>& points, const std::vector<std::uint32_t>& lines,
               const std::vector<VtkField>& point_fields, const std::vector<VtkField>& cell_fields) {
  const std::size_t n_points = points.size();
  const bool as_lines = !lines.empty();
  const std::size_t n_cells = as_lines ? lines.size() / 2 : n_points;
  AppendedData data;
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  xml += "<UnstructuredGrid>\n";
  xml += "<Piece NumberOfPoints=\"" + std::to_string(n_points) + "\" NumberOfCells=\"" + std::to_string(n_cells) + "\">\n";
  xml += "<PointData>\n";
  for (const VtkField& f : point_fields) {
    if (f.values.size() != n_points * f.components) throw std::logic_error("vtk: point field size " + f.name);
    xml += data_array("Float64", f.name, f.components, data.add(f.values.data(), f.values.size() * sizeof(double)));
  }
  xml += "</PointData>\n<CellData>\n";
  for (const VtkField& f : cell_fields) {
    if (f.values.size() != n_cells * f.components) throw std::logic_error("vtk: cell field size " + f.name);
    xml += data_array("Float64", f.name, f.components, data.add(f.values.data(), f.values.size() * sizeof(double)));
  }
  xml += "</CellData>\n<Points>\n";
  std::vector<double> xyz(3 * n_points);
  for (std::size_t p = 0; p < n_points; ++p)
    for (int a = 0; a < 3; ++a) xyz[3 * p + a] = points[p][a];
  xml += data_array("Float64", "Points", 3, data.add(xyz.data(), xyz.size() * sizeof(double)));
  xml += "</Points>\n<Cells>\n";
  std::vector<std::int64_t> connectivity, offsets(n_cells);
  std::vector<std::uint8_t> types(n_cells, as_lines ? 3 : 1);  // VTK_LINE, VTK_VERTEX
  if (as_lines) {
    connectivity.assign(lines.begin(), lines.end());
    for (std::size_t c = 0; c < n_cells; ++c) offsets[c] = static_cast<std::int64_t>(2 * (c + 1));
  } else {
    connectivity.resize(n_points);
    for (std::size_t c = 0; c < n_cells; ++c) {
      connectivity[c] = static_cast<std::int64_t>(c);
      offsets[c] = static_cast<std::int64_t>(c + 1);
    }
  }
  xml += data_array("Int64", "connectivity", 1, data.add(connectivity.data(), connectivity.size() * sizeof(std::int64_t)));
  xml += data_array("Int64", "offsets", 1, data.add(offsets.data(), offsets.size() * sizeof(std::int64_t)));
  xml += data_array("UInt8", "types", 1, data.add(types.data(), types.size()));
  xml += "</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << xml;
  out.write(data.bytes().data(), static_cast<std::streamsize>(data.bytes().size()));
  out << "\n</AppendedData>\n</VTKFile>\n";
  if (!out) throw std::runtime_error("error while writing " + path);
}

void write_particles_vtu(const std::string& path, const Simulation& sim, const std::vector<VtkField>& extra) {
  const ParticleStore& P = sim.particles;
  const std::size_t n = P.size();
  std::vector<VtkField> fields;
  VtkField radius{"radius_m", 1, {}}, velocity{"velocity_m_s", 3, {}}, spin{"angular_velocity_rad_s", 3, {}};
  VtkField material{"material", 1, {}}, fixed{"fixed", 1, {}};
  radius.values.reserve(n);
  velocity.values.reserve(3 * n);
  spin.values.reserve(3 * n);
  for (std::size_t p = 0; p < n; ++p) {
    radius.values.push_back(P.radius[p]);
    for (int a = 0; a < 3; ++a) {
      velocity.values.push_back(P.velocity[p][a]);
      spin.values.push_back(P.angular_velocity[p][a]);
    }
    material.values.push_back(static_cast<double>(P.material[p]));
    fixed.values.push_back(P.fixed[p]);
  }
  fields = {radius, velocity, spin, material, fixed};
  fields.insert(fields.end(), extra.begin(), extra.end());
  write_vtu(path, P.position, {}, fields, {});
}

void write_links_vtu(const std::string& path, const Simulation& sim) {
  const InteractionStore& s = sim.interactions;
  std::vector<std::uint32_t> lines;
  VtkField state{"state", 1, {}}, force{"normal_force_n", 1, {}}, kind{"kind", 1, {}};
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (!(s.history[k].flags & (kWasCohesive | kWasSteel))) continue;
    lines.push_back(s.first[k]);
    lines.push_back(s.second[k]);
    state.values.push_back(static_cast<double>(s.history[k].state));
    force.values.push_back(s.normal_force.empty() ? 0.0 : s.normal_force[k]);
    kind.values.push_back(static_cast<double>(s.kind[k]));
  }
  if (lines.empty()) {
    // No links: an empty grid is still a valid file.
    write_vtu(path, {}, {}, {}, {});
    return;
  }
  write_vtu(path, sim.particles.position, lines, {}, {state, force, kind});
}

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n<Collection>\n";
  char line[512];
  for (const PvdEntry& e : entries) {
    std::snprintf(line, sizeof line, "<DataSet timestep=\"%.9g\" part=\"%d\" file=\"%s\"/>\n", e.time, e.part, e.file.c_str());
    out << line;
  }
  out << "</Collection>\n</VTKFile>\n";
}

}  // namespace demcrete
