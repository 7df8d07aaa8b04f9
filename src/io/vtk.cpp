#include "io/vtk.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "core/simulation.hpp"

namespace demcrete {

namespace {

// The appended section's arrays, each compressed as VTK's vtkZLibDataCompressor
// writes them: a header of UInt64s (the number of blocks, the block size, the
// size of the last block when partial or 0, each block's compressed size), then
// the blocks, each compressed alone with zlib (so in parallel, the same bytes
// whatever the thread count).
class AppendedData {
 public:
  static constexpr std::size_t kBlock = std::size_t(1) << 20;  // bytes of an uncompressed block

  std::uint64_t add(const void* data, std::size_t bytes) {
    const std::uint64_t offset = buffer_.size();
    const std::size_t blocks = (bytes + kBlock - 1) / kBlock;
    std::vector<std::string> packed(blocks);
    const auto* in = static_cast<const Bytef*>(data);
#pragma omp parallel for schedule(dynamic, 1) if (blocks > 1)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t size = std::min(kBlock, bytes - b * kBlock);
      uLongf length = compressBound(static_cast<uLong>(size));
      packed[b].resize(length);
      if (compress2(reinterpret_cast<Bytef*>(packed[b].data()), &length, in + b * kBlock, static_cast<uLong>(size),
                    kLevel) == Z_OK)
        packed[b].resize(length);
      else
        packed[b].clear();  // reported below, outside the parallel loop
    }
    std::vector<std::uint64_t> header{blocks, kBlock, bytes % kBlock};
    for (const std::string& block : packed) {
      if (block.empty()) throw std::runtime_error("vtk: zlib could not compress a block");
      header.push_back(block.size());
    }
    append(header.data(), header.size() * sizeof(std::uint64_t));
    for (const std::string& block : packed) append(block.data(), block.size());
    return offset;
  }
  const std::string& bytes() const { return buffer_; }

 private:
  // zlib's fastest level: on a link snapshot of the reference impact, 3.9 times
  // smaller in a quarter of the time of level 6, which gives 4.1.
  static constexpr int kLevel = Z_BEST_SPEED;
  void append(const void* data, std::size_t n) { buffer_.append(static_cast<const char*>(data), n); }
  std::string buffer_;
};

const char* type_name(VtkType type) {
  switch (type) {
    case VtkType::Float64: return "Float64";
    case VtkType::Float32: return "Float32";
    case VtkType::UInt8: return "UInt8";
  }
  return "Float64";
}

std::string data_array(const char* type, const std::string& name, int components, std::uint64_t offset) {
  char line[256];
  std::snprintf(line, sizeof line,
                "<DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"appended\" offset=\"%llu\"/>\n",
                type, name.c_str(), components, static_cast<unsigned long long>(offset));
  return line;
}

// The values as the field's type says, appended; returns the array's XML line.
std::string add_values(AppendedData& data, const std::string& name, int components, const std::vector<double>& values,
                       VtkType type) {
  std::uint64_t offset = 0;
  if (type == VtkType::Float32) {
    const std::vector<float> narrow(values.begin(), values.end());
    offset = data.add(narrow.data(), narrow.size() * sizeof(float));
  } else if (type == VtkType::UInt8) {
    std::vector<std::uint8_t> codes(values.size());
    for (std::size_t k = 0; k < values.size(); ++k) codes[k] = static_cast<std::uint8_t>(values[k]);
    offset = data.add(codes.data(), codes.size());
  } else {
    offset = data.add(values.data(), values.size() * sizeof(double));
  }
  return data_array(type_name(type), name, components, offset);
}

}  // namespace

namespace {

// Cells given by VTK connectivity, offsets and types (the common writer).
void write_cells(const std::string& path, const std::vector<Vec3>& points, VtkType points_type,
                 const std::vector<std::int64_t>& connectivity, const std::vector<std::int64_t>& offsets,
                 const std::vector<std::uint8_t>& types, const std::vector<VtkField>& point_fields,
                 const std::vector<VtkField>& cell_fields) {
  const std::size_t n_points = points.size();
  const std::size_t n_cells = types.size();
  AppendedData data;
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" "
         "compressor=\"vtkZLibDataCompressor\">\n";
  xml += "<UnstructuredGrid>\n";
  xml += "<Piece NumberOfPoints=\"" + std::to_string(n_points) + "\" NumberOfCells=\"" + std::to_string(n_cells) + "\">\n";
  xml += "<PointData>\n";
  for (const VtkField& f : point_fields) {
    if (f.values.size() != n_points * f.components) throw std::logic_error("vtk: point field size " + f.name);
    xml += add_values(data, f.name, f.components, f.values, f.type);
  }
  xml += "</PointData>\n<CellData>\n";
  for (const VtkField& f : cell_fields) {
    if (f.values.size() != n_cells * f.components) throw std::logic_error("vtk: cell field size " + f.name);
    xml += add_values(data, f.name, f.components, f.values, f.type);
  }
  xml += "</CellData>\n<Points>\n";
  std::vector<double> xyz(3 * n_points);
  for (std::size_t p = 0; p < n_points; ++p)
    for (int a = 0; a < 3; ++a) xyz[3 * p + a] = points[p][a];
  xml += add_values(data, "Points", 3, xyz, points_type);
  xml += "</Points>\n<Cells>\n";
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

}  // namespace

void write_vtu(const std::string& path, const std::vector<Vec3>& points, const std::vector<std::uint32_t>& lines,
               const std::vector<VtkField>& point_fields, const std::vector<VtkField>& cell_fields,
               VtkType points_type) {
  const bool as_lines = !lines.empty();
  const std::size_t n_cells = as_lines ? lines.size() / 2 : points.size();
  std::vector<std::int64_t> connectivity, offsets(n_cells);
  std::vector<std::uint8_t> types(n_cells, as_lines ? 3 : 1);  // VTK_LINE, VTK_VERTEX
  if (as_lines) {
    connectivity.assign(lines.begin(), lines.end());
    for (std::size_t c = 0; c < n_cells; ++c) offsets[c] = static_cast<std::int64_t>(2 * (c + 1));
  } else {
    connectivity.resize(n_cells);
    for (std::size_t c = 0; c < n_cells; ++c) {
      connectivity[c] = static_cast<std::int64_t>(c);
      offsets[c] = static_cast<std::int64_t>(c + 1);
    }
  }
  write_cells(path, points, points_type, connectivity, offsets, types, point_fields, cell_fields);
}

void write_body_vtu(const std::string& path, const RigidBody& body, int segments) {
  // Rings of points along the body axis (body frame), joined by quads; the
  // tail and a flat nose are closed by polygons, a hemispherical nose by rings
  // converging on its tip.
  std::vector<Vec3> local;
  std::vector<double> ring_z, ring_r;
  ring_z = {body.tail_z, body.nose_base_z};
  ring_r = {body.radius, body.radius};
  if (body.nose == NoseShape::Hemispherical) {
    const int n_cap = std::max(2, segments / 4);
    for (int k = 1; k < n_cap; ++k) {
      const double a = 0.5 * kPi * k / n_cap;
      ring_z.push_back(body.nose_base_z + body.radius * std::sin(a));
      ring_r.push_back(body.radius * std::cos(a));
    }
  }
  for (std::size_t ring = 0; ring < ring_z.size(); ++ring)
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * kPi * s / segments;
      local.push_back(Vec3(ring_r[ring] * std::cos(a), ring_r[ring] * std::sin(a), ring_z[ring]));
    }
  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::uint8_t> types;
  auto at = [segments](std::size_t ring, int s) { return static_cast<std::int64_t>(ring * segments + (s % segments)); };
  auto close = [&](std::uint8_t type) {
    types.push_back(type);
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  };
  for (std::size_t ring = 0; ring + 1 < ring_z.size(); ++ring)
    for (int s = 0; s < segments; ++s) {
      connectivity.insert(connectivity.end(), {at(ring, s), at(ring, s + 1), at(ring + 1, s + 1), at(ring + 1, s)});
      close(9);  // VTK_QUAD
    }
  for (int s = segments - 1; s >= 0; --s) connectivity.push_back(at(0, s));
  close(7);  // VTK_POLYGON: the tail
  const std::size_t last = ring_z.size() - 1;
  for (int s = 0; s < segments; ++s) connectivity.push_back(at(last, s));
  close(7);  // the flat nose, or the small ring next to the hemisphere's tip
  std::vector<Vec3> points;
  points.reserve(local.size());
  for (const Vec3& q : local) points.push_back(body.position + body.orientation * q);
  VtkField velocity{"velocity_m_s", 3, {}};
  for (std::size_t p = 0; p < points.size(); ++p)
    for (int a = 0; a < 3; ++a) velocity.values.push_back(body.velocity[a]);
  write_cells(path, points, VtkType::Float64, connectivity, offsets, types, {velocity}, {});
}

namespace {

// The layout of a file's fields: their names, components and types, without values.
std::vector<VtkField> declarations(const std::vector<VtkField>& fields) {
  std::vector<VtkField> out;
  for (const VtkField& f : fields) out.push_back({f.name, f.components, {}, f.type});
  return out;
}

}  // namespace

VtkLayout write_particles_vtu(const std::string& path, const Simulation& sim, const std::vector<VtkField>& extra,
                              std::size_t begin, std::size_t end) {
  const ParticleStore& P = sim.particles;
  end = std::min(end, P.size());
  begin = std::min(begin, end);
  const std::size_t n = end - begin;
  // Positions in full; the rest in the precision a figure needs.
  VtkField radius{"radius_m", 1, {}, VtkType::Float32}, velocity{"velocity_m_s", 3, {}, VtkType::Float32};
  VtkField spin{"angular_velocity_rad_s", 3, {}, VtkType::Float32};
  VtkField material{"material", 1, {}, VtkType::UInt8}, fixed{"fixed", 1, {}, VtkType::UInt8};
  radius.values.reserve(n);
  velocity.values.reserve(3 * n);
  spin.values.reserve(3 * n);
  for (std::size_t p = begin; p < end; ++p) {
    radius.values.push_back(P.radius[p]);
    for (int a = 0; a < 3; ++a) {
      velocity.values.push_back(P.velocity[p][a]);
      spin.values.push_back(P.angular_velocity[p][a]);
    }
    material.values.push_back(static_cast<double>(P.material[p]));
    fixed.values.push_back(P.fixed[p]);
  }
  std::vector<VtkField> fields = {radius, velocity, spin, material, fixed};
  for (const VtkField& f : extra) {
    if (f.values.size() != P.size() * f.components) throw std::logic_error("vtk: extra field size " + f.name);
    const auto c = static_cast<std::size_t>(f.components);
    fields.push_back({f.name, f.components, {f.values.begin() + c * begin, f.values.begin() + c * end}, f.type});
  }
  if (begin == 0 && end == P.size()) {
    write_vtu(path, P.position, {}, fields, {});  // every DE: the positions in place
  } else {
    const std::vector<Vec3> points(P.position.begin() + begin, P.position.begin() + end);
    write_vtu(path, points, {}, fields, {});
  }
  return {declarations(fields), {}, VtkType::Float64};
}

namespace {

// The links among the interactions [begin, end): their ends (pairs of DE indices)
// and their cell fields.
struct LinkCells {
  std::vector<std::uint32_t> lines;
  std::vector<VtkField> fields;
};

LinkCells link_cells(const InteractionStore& s, std::size_t begin, std::size_t end) {
  LinkCells out;
  VtkField state{"state", 1, {}, VtkType::UInt8}, force{"normal_force_n", 1, {}, VtkType::Float32};
  VtkField kind{"kind", 1, {}, VtkType::UInt8};
  for (std::size_t k = begin; k < end; ++k) {
    if (!(s.history[k].flags & (kWasCohesive | kWasSteel))) continue;
    out.lines.push_back(s.first[k]);
    out.lines.push_back(s.second[k]);
    state.values.push_back(static_cast<double>(reported_state(s.history[k])));
    force.values.push_back(s.normal_force.empty() ? 0.0 : s.normal_force[k]);
    kind.values.push_back(static_cast<double>(s.history[k].kind));
  }
  out.fields = {state, force, kind};
  return out;
}

}  // namespace

void write_links_vtu(const std::string& path, const Simulation& sim) {
  const LinkCells cells = link_cells(sim.interactions, 0, sim.interactions.size());
  if (cells.lines.empty()) {
    // No links: an empty grid is still a valid file.
    write_vtu(path, {}, {}, {}, {});
    return;
  }
  write_vtu(path, sim.particles.position, cells.lines, {}, cells.fields, VtkType::Float32);  // lines to draw
}

VtkLayout write_links_piece_vtu(const std::string& path, const Simulation& sim, std::size_t begin, std::size_t end) {
  end = std::min(end, sim.interactions.size());
  LinkCells cells = link_cells(sim.interactions, std::min(begin, end), end);
  std::vector<std::uint32_t> ends(cells.lines);
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  std::vector<Vec3> points(ends.size());
  for (std::size_t q = 0; q < ends.size(); ++q) points[q] = sim.particles.position[ends[q]];
  for (std::uint32_t& p : cells.lines)
    p = static_cast<std::uint32_t>(std::lower_bound(ends.begin(), ends.end(), p) - ends.begin());
  // (Without links: no points and no cells, the fields declared empty.)
  write_vtu(path, points, cells.lines, {}, cells.fields, VtkType::Float32);
  return {{}, declarations(cells.fields), VtkType::Float32};
}

void write_pvtu(const std::string& path, const std::vector<std::string>& pieces, const VtkLayout& layout) {
  std::string xml = "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                    "header_type=\"UInt64\">\n<PUnstructuredGrid GhostLevel=\"0\">\n";
  const auto declare = [&](const VtkField& f) {
    xml += fmt::format("<PDataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"/>\n", type_name(f.type), f.name,
                       f.components);
  };
  xml += "<PPointData>\n";
  for (const VtkField& f : layout.point_fields) declare(f);
  xml += "</PPointData>\n<PCellData>\n";
  for (const VtkField& f : layout.cell_fields) declare(f);
  xml += "</PCellData>\n<PPoints>\n";
  declare({"Points", 3, {}, layout.points_type});
  xml += "</PPoints>\n";
  for (const std::string& piece : pieces) xml += "<Piece Source=\"" + piece + "\"/>\n";
  xml += "</PUnstructuredGrid>\n</VTKFile>\n";
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << xml;
  if (!out) throw std::runtime_error("error while writing " + path);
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
