// Every model and run parameter, under the SPEC 3.8 names; the laws' own
// parameters (laws/concrete_params.hpp, laws/steel_params.hpp) are composed here. The calibrated
// defaults come from docs/calibration.md; each default and its reason is in
// docs/model.md.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.hpp"
#include "laws/concrete_params.hpp"
#include "laws/steel_params.hpp"

namespace demcrete {

enum class NoseShape : std::uint8_t { Flat, Hemispherical, Ogive };
// Uniaxial specimen ends: end layers of DEs clamped axially to the platens, or
// rigid wall platens touching the end DEs through contacts.
enum class SpecimenEnds : std::uint8_t { Clamped, Walls };

struct MissileParams {             // [missile]
  double mass_kg = 34.5;
  double diameter_m = 0.278;
  double velocity_m_s = 151.0;
  double length_m = 0.0;           // 0: from mass and density (SPEC 1)
  double density_kg_m3 = 7850.0;
  NoseShape nose = NoseShape::Flat;
  double crh = 3.0;                // ogive calibre-radius-head
  double friction_deg = 20.0;
  double standoff_m = 0.0;         // gap between the nose and the front face at t = 0 (0: in contact)
  // The missile's contacts with concrete DEs follow the concrete's compression
  // envelope (the paper's missile is steel DEs with the local law) instead of
  // staying elastic at K_n = E R (SPEC 3.7; docs/model-laws.md).
  bool contact_hardening = true;
};

struct SlabParams {                // [slab]
  std::array<double, 3> size_m{1.46, 1.46, 0.208};
  double fixed_border_m = 0.10;
};

// The rebar grids of the slab (SPEC 4, 5): two orthogonal layers near each face.
struct RebarParams {               // [rebar]
  bool enabled = true;             // false: plain concrete slab (thick-slab sweep)
  int bars_per_layer = 32;         // per grid layer, evenly spread across the slab
  int des_per_bar = 136;           // DEs of radius bar_radius_m, edge to edge
  double bar_radius_m = 0.005;     // 10 mm bars
  double cover_m = 0.02;           // concrete cover to the outer layer's bar surface
};

struct PackingParams {             // [packing]
  double r_min_m = 0.005;
  double r_max_m = 0.02;
  double solid_fraction = 0.62;    // aimed at; lowered slightly by the builder where it jams
  bool cylinder_wall = true;       // cylinders: packed inside a smooth wall (false: cut from a box packing)
};

// A rigid plane with prescribed velocity (SPEC 1, 3.7).
struct WallParams {                // [[walls]]
  Vec3 point_m = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();     // points into the region the DEs occupy
  Vec3 velocity_m_s = Vec3::Zero();
  double friction_deg = 0.0;       // frictionless by default (SPEC 3.7)
};

struct SimulationParams {          // [simulation]
  std::string type = "free";
  std::string name;                // default: the scenario file's stem
  double duration_s = 0.0;         // one of duration_s or steps
  std::int64_t steps = 0;
  double damping = 0.0;            // alpha, Cundall local damping
  double dt_safety = 0.25;         // dt = dt_safety * dt_critical (docs/model.md)
  Vec3 gravity = Vec3::Zero();     // m/s^2
  std::int64_t seed = 1;
  int threads = 0;                 // 0: OpenMP default
  bool cohesive = false;           // create cohesive links at t = 0
  std::int64_t series_every = 0;   // steps between series rows (0: about 500 rows)
  std::int64_t vtk_every = 0;      // steps between VTK snapshots (0: about 20 snapshots; <0 none)
  double skin_m = 0.0;             // Verlet skin (0: the smallest radius; docs/model.md)
  double checkpoint_every_s = 300.0;        // wall-clock seconds between checkpoints (0: none by time)
  std::int64_t checkpoint_every_steps = 0;  // steps between checkpoints (0: none by steps)
};

struct ParticlesParams {           // [particles]
  std::string file;                // CSV x,y,z,radius,vx,vy,vz,material,fixed; relative to the scenario
  // Or a built-in FCC block of touching concrete DEs filling [0, size] (used when
  // file is empty and fcc_radius_m > 0), all moving at fcc_velocity_m_s.
  std::array<double, 3> fcc_block_m{0.0, 0.0, 0.0};
  double fcc_radius_m = 0.0;
  Vec3 fcc_velocity_m_s = Vec3::Zero();
};

// Laboratory specimens (SPEC 4, 5): the uniaxial cylinder and the hydrostatic cube.
struct SpecimenParams {            // [specimen]
  double diameter_m = 0.16;        // uniaxial cylinder (standard 16 x 32 cm)
  double height_m = 0.32;
  double edge_m = 0.1;             // hydrostatic cube
  double strain_rate_s = 0.5;      // 1/s: uniaxial axial strain rate; hydrostatic strain rate per axis
  double platen_friction_deg = 0.0;  // wall platens only
  SpecimenEnds ends = SpecimenEnds::Clamped;  // uniaxial: docs/model.md, Specimens
  double stop_stress_ratio = 0.3;  // uniaxial: stop once past the peak and below this fraction of it
  double max_strain = 0.01;        // uniaxial: axial strain limit; hydrostatic: per-axis strain limit
                                   // (loading stops at a volumetric strain of 3 x max_strain)
  double max_mean_stress_pa = 650e6;  // hydrostatic: load to this mean stress, then unload
};

struct LinkDriverParams {          // [link], single-link driver only
  double r1_m = 0.01;
  double r2_m = 0.01;
  double d_init_m = 0.0;           // 0: r1 + r2
};

struct Params {
  ConcreteParams concrete;
  SteelParams steel;
  MissileParams missile;
  SlabParams slab;
  RebarParams rebar;
  PackingParams packing;
  SimulationParams simulation;
  ParticlesParams particles;
  LinkDriverParams link;
  SpecimenParams specimen;
  std::vector<WallParams> walls;
};

}  // namespace demcrete
