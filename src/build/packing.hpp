// Dense, isotropic, polydisperse sphere packings (SPEC 4), built with the engine:
// random sequential addition at a low solid fraction, then isotropic growth of
// all radii inside frictionless walls with damping (a force-biased collective
// rearrangement), then relaxation. Deterministic for a given seed, cached on disk
// keyed by every parameter. The method and its comparison are in docs/model.md.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace demcrete {

enum class PackingShape : std::uint8_t { Box, Cylinder };

struct PackingSpec {
  PackingShape shape = PackingShape::Box;
  Vec3 size_m = Vec3(0.1, 0.1, 0.1);   // box: [Lx, Ly, Lz] from the origin; cylinder: [diameter, diameter, height], axis z
  double r_min_m = 0.005;
  double r_max_m = 0.02;
  // Optional size distribution: (radius_m, cumulative fraction by number) rows,
  // increasing; empty: uniform in [r_min, r_max].
  std::vector<std::pair<double, double>> distribution;
  std::uint64_t seed = 1;
  double target_fraction = 0.62;       // solid fraction aimed at (lowered slightly when it jams)
  // Cylinder only: packed inside a smooth cylindrical wall (true) instead of cut
  // from a box packing of its bounding box (false). Part of the cache key when true.
  bool cylinder_wall = false;
  // Fixed spheres the DEs pack around (the rebar of a slab): they do not move,
  // the DEs may not overlap them, and the target fraction applies to the
  // container volume they leave. Part of the cache key.
  std::vector<Vec3> obstacle_centres;
  std::vector<double> obstacle_radii;
};

struct Packing {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  double solid_fraction = 0.0;        // sphere volume / (container volume - obstacle volume)
  double mean_contacts = 0.0;         // touching neighbours per DE (gap <= 1e-3 R_min)
  double max_overlap_ratio = 0.0;     // largest overlap / smaller radius
  int removed_at_jamming = 0;         // DEs taken out because the target was above jamming
  double build_s = 0.0;
  bool from_cache = false;
  std::string cache_file;
};

// The container volume (m^3).
double packing_volume(const PackingSpec& spec);

// Builds the packing (no cache).
Packing build_packing(const PackingSpec& spec);

// Returns the cached packing for spec from cache_dir (a folder, created when
// missing), building and storing it when absent.
Packing cached_packing(const PackingSpec& spec, const std::string& cache_dir);

// Key of the cache file: hex hash of every parameter and the algorithm version.
std::string packing_key(const PackingSpec& spec);

// Default cache folder: $DEMCRETE_CACHE, else ./cache/packings.
std::string default_packing_cache();

}  // namespace demcrete
