// VTK XML output for ParaView (SPEC 7): one .vtu per snapshot (DEs as points
// with their fields; links as lines), binary appended data compressed with zlib
// (as ParaView's own writer does), and a .pvd index listing the snapshots with
// their times.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace demcrete {

class Simulation;
struct RigidBody;

// The type a field is written in: Float64, Float32 (7 digits: what a figure
// needs), or UInt8 for codes (material, state, fixed).
enum class VtkType : std::uint8_t { Float64, Float32, UInt8 };

// A named per-point or per-cell field: 1 or 3 components.
struct VtkField {
  std::string name;
  int components = 1;
  std::vector<double> values;  // size = count * components
  VtkType type = VtkType::Float64;
};

// Writes points (as VTK_VERTEX cells, or as lines when `lines` is not empty:
// pairs of point indices) with point data and cell data.
void write_vtu(const std::string& path, const std::vector<Vec3>& points, const std::vector<std::uint32_t>& lines,
               const std::vector<VtkField>& point_fields, const std::vector<VtkField>& cell_fields,
               VtkType points_type = VtkType::Float64);

// What a file declares, for the parallel file over its pieces: each field's
// name, components and type (no values), and the points' type.
struct VtkLayout {
  std::vector<VtkField> point_fields, cell_fields;
  VtkType points_type = VtkType::Float64;
};

// The DEs [begin, end) of a simulation (every DE by default): radius, velocity,
// angular velocity, material, fixed, plus the extra fields, whose values are
// given for every DE of the simulation.
VtkLayout write_particles_vtu(const std::string& path, const Simulation& sim, const std::vector<VtkField>& extra = {},
                              std::size_t begin = 0, std::size_t end = static_cast<std::size_t>(-1));

// Links (interactions that carry cohesion or were cohesive) as lines with state
// and normal force, every DE a point (a line's ends are its DEs' indices).
void write_links_vtu(const std::string& path, const Simulation& sim);
// The same for the links among the interactions [begin, end) of the store (a
// rank's piece of a snapshot): their ends alone are the points, in increasing
// DE index; a piece without links declares its fields all the same.
VtkLayout write_links_piece_vtu(const std::string& path, const Simulation& sim, std::size_t begin, std::size_t end);

// A parallel file (.pvtu) over pieces written alike (each a .vtu of the same
// layout, named relative to the .pvtu, in piece order): what ParaView, and VTK's
// vtkXMLPUnstructuredGridReader, read as one grid, the pieces' points and cells
// one after the other.
void write_pvtu(const std::string& path, const std::vector<std::string>& pieces, const VtkLayout& layout);

// The surface of a rigid body (the missile) as quads and polygons, with its velocity.
void write_body_vtu(const std::string& path, const RigidBody& body, int segments = 48);

// Index of snapshots: each entry (time, file relative to the .pvd, part).
struct PvdEntry {
  double time;
  std::string file;
  int part = 0;
};
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);

}  // namespace demcrete
