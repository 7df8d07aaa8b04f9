// VTK XML output for ParaView (SPEC 7): one .vtu per snapshot (DEs as points
// with their fields; links as lines), binary "raw" appended data, and a .pvd
// index listing the snapshots with their times.
#pragma once
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace demcrete {

class Simulation;
struct RigidBody;

// A named per-point or per-cell field: 1 or 3 components.
struct VtkField {
  std::string name;
  int components = 1;
  std::vector<double> values;  // size = count * components
};

// Writes points (as VTK_VERTEX cells, or as lines when `lines` is not empty:
// pairs of point indices) with point data and cell data.
void write_vtu(const std::string& path, const std::vector<Vec3>& points, const std::vector<std::uint32_t>& lines,
               const std::vector<VtkField>& point_fields, const std::vector<VtkField>& cell_fields);

// The DEs of a simulation: radius, velocity, angular velocity, material, fixed, plus extra fields.
void write_particles_vtu(const std::string& path, const Simulation& sim, const std::vector<VtkField>& extra = {});

// Links (interactions that carry cohesion or were cohesive) as lines with state and normal force.
void write_links_vtu(const std::string& path, const Simulation& sim);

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
