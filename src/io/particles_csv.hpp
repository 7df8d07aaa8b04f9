// The particle import/export format (SPEC 4 "Import", SPEC 7 final.csv):
//
//   x,y,z,radius,vx,vy,vz,material,fixed
//
// positions and radius in m, velocities in m/s, material "concrete" or "steel"
// (0 or 1 also read), fixed 0 or 1 (SPEC 1: a fixed DE keeps its velocity).
// The header names the nine columns, each once, in any order. Blank lines and
// lines starting with '#' are skipped. Numbers are written with 17 significant
// digits, so reading a written file gives back the same bits.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "core/vec.hpp"

namespace demcrete {

struct ParticleRecord {
  Vec3 position;   // m
  double radius;   // m
  Vec3 velocity;   // m/s
  Material material;
  bool fixed;
};

// Throws InputError(path, line, what is wrong and what is expected) for a missing
// or unreadable file, a bad header, a bad row, or a file without particles.
std::vector<ParticleRecord> read_particles_csv(const std::string& path);

// Write in the import format; throws InputError(path, 0, ...) if the file cannot
// be written. The arrays must have the same length.
void write_particles_csv(const std::string& path, const std::vector<ParticleRecord>& particles);
void write_particles_csv(const std::string& path, const std::vector<Vec3>& position,
                         const std::vector<double>& radius, const std::vector<Vec3>& velocity,
                         const std::vector<Material>& material, const std::vector<std::uint8_t>& fixed);
void write_particles_csv(const std::string& path, const ParticleStore& particles);

}  // namespace demcrete
