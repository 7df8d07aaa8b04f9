// The generic scenario (SPEC 7): imported DEs, walls with prescribed velocity,
// gravity, with or without cohesive links. Tests and benchmarks build on it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/core.h>

#include "build/lattice.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/particles_csv.hpp"
#include "scenario/scenarios.hpp"

namespace demcrete {

void write_final_csv(const std::string& path, const Simulation& sim) {
  const ParticleStore& P = sim.particles;
  write_file_atomically(path, [&](const std::string& temporary) {
    write_particles_csv(temporary, P.position, P.radius, P.velocity, P.material, P.fixed);
  });
}

namespace {

// An FCC block holds at least one DE (the one at (R, R, R): every other lattice
// point lies further out on each axis) when each edge takes a diameter.
void check_fcc_block(const Scenario& scenario) {
  const ParticlesParams& pp = scenario.params.particles;
  if (!fcc_block_holds_one(pp.fcc_block_m, pp.fcc_radius_m))
    throw scenario.error_at({"particles.fcc_block_m", "particles.fcc_radius_m"},
                            "particles.fcc_block_m is smaller than one DE of radius particles.fcc_radius_m");
}

class FreeRun : public PreparedRun {
 public:
  explicit FreeRun(const Scenario& scenario) {
    const Params& p = scenario.params;
    sim_.params = p;
    std::vector<ParticleRecord> records;
    if (!p.particles.file.empty()) {
      records = read_particles_csv(p.particles.file);
    } else {
      check_fcc_block(scenario);
      for (const Vec3& x : fcc_block(p.particles.fcc_block_m, p.particles.fcc_radius_m))
        records.push_back({x, p.particles.fcc_radius_m, p.particles.fcc_velocity_m_s, Material::Concrete, false});
    }
    sim_.particles.reserve(records.size());
    for (const ParticleRecord& r : records) {
      const double density = r.material == Material::Steel ? p.steel.density_kg_m3 : p.concrete.density_kg_m3;
      sim_.particles.add(r.position, r.radius, density, r.material, r.fixed, r.velocity);
    }
    for (const WallParams& w : p.walls) {
      Wall wall;
      wall.point = w.point_m;
      wall.normal = w.normal.normalized();
      wall.velocity = w.velocity_m_s;
      wall.tan_friction = std::tan(deg_to_rad(w.friction_deg));
      sim_.walls.push_back(wall);
    }
  }

  Simulation& simulation() override { return sim_; }

 protected:
  LoopControl start(const RunSettings&) override {
    sim_.initialise();
    const SimulationParams& sp = sim_.params.simulation;
    LoopControl control = loop_control(sp, sim_.dt, steps_for(sp, sim_.dt), 500, 20);
    add_standard_outputs(control, sim_.initial_link_count() > 0);
    for (std::size_t w = 0; w < sim_.walls.size(); ++w)
      for (int a = 0; a < 3; ++a)
        control.columns.push_back({fmt::format("wall{}_force_{}_n", w, "xyz"[a]),
                                   [w, a](const Simulation& s) { return s.walls[w].force[a]; }});
    return control;
  }

  nlohmann::json conclude(const LoopResult& loop, const std::string& out) override {
    write_final_csv((std::filesystem::path(out) / "final.csv").string(), sim_);
    nlohmann::json summary = standard_summary(sim_, loop, sim_.params.simulation.name, "free");
    if (!settings().quiet) std::fputs(performance_report(sim_, loop).c_str(), stdout);
    return summary;
  }

 private:
  Simulation sim_;
};

}  // namespace

std::unique_ptr<PreparedRun> prepare_free(const Scenario& scenario) { return std::make_unique<FreeRun>(scenario); }

void check_free(const Scenario& scenario) {
  // The particle file is read whole, each row checked; an FCC block is not placed.
  if (!scenario.params.particles.file.empty())
    read_particles_csv(scenario.params.particles.file);
  else
    check_fcc_block(scenario);
}

}  // namespace demcrete
