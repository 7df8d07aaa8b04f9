// Laboratory tests (SPEC 4, 5): uniaxial compression of a cylinder
// between rigid platens at constant strain rate, its direct tension through the
// clamped end layers, and hydrostatic compression of a cube to 650 MPa mean stress
// and back.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/core.h>

#include "build/packing.hpp"
#include "build/spatial_order.hpp"
#include "core/error.hpp"
#include "scenario/scenarios.hpp"

namespace demcrete {

void print_packing(const Packing& packing) {
  std::printf("packing: %zu DEs, solid fraction %.4f, %.2f contacts per DE, %s in %.1f s (%s)\n", packing.centres.size(),
              packing.solid_fraction, packing.mean_contacts, packing.from_cache ? "read from the cache" : "built",
              packing.build_s, packing.cache_file.c_str());
}

// Solid fraction, contacts, radius histogram (10 bins over [r_min, r_max]) for summary.json.
nlohmann::json packing_report(const Packing& packing, const PackingParams& pp) {
  std::vector<int> counts(10, 0);
  std::vector<double> edges;
  for (int b = 0; b <= 10; ++b) edges.push_back(pp.r_min_m + (pp.r_max_m - pp.r_min_m) * b / 10.0);
  for (double r : packing.radii) {
    const int b = pp.r_max_m > pp.r_min_m ? static_cast<int>((r - pp.r_min_m) / (pp.r_max_m - pp.r_min_m) * 10.0) : 0;
    ++counts[std::clamp(b, 0, 9)];
  }
  return {{"n_des", packing.centres.size()},          {"solid_fraction", packing.solid_fraction},
          {"mean_contacts_per_de", packing.mean_contacts}, {"max_overlap_ratio", packing.max_overlap_ratio},
          {"r_min_m", pp.r_min_m},                       {"r_max_m", pp.r_max_m},
          {"radius_histogram", {{"edges_m", edges}, {"counts", counts}}},
          {"build_s", packing.build_s},                  {"from_cache", packing.from_cache}};
}

namespace {

Packing specimen_packing(const Params& p, PackingShape shape, const Vec3& size) {
  PackingSpec spec;
  spec.shape = shape;
  spec.size_m = size;
  spec.r_min_m = p.packing.r_min_m;
  spec.r_max_m = p.packing.r_max_m;
  spec.seed = static_cast<std::uint64_t>(p.simulation.seed);
  spec.target_fraction = p.packing.solid_fraction;
  spec.cylinder_wall = p.packing.cylinder_wall;
  Packing packing = cached_packing(spec, default_packing_cache());
  // The packing lists its DEs by radius, largest first: in Morton order of cells
  // R_min wide instead, as the slab's, DEs close in space get close indices, so
  // that most links lie inside one force block and the gather has few to add
  // (docs/performance.md).
  const std::vector<std::size_t> order = morton_order(packing.centres, spec.r_min_m);
  packing.centres = permuted(packing.centres, order);
  packing.radii = permuted(packing.radii, order);
  return packing;
}

void add_concrete(Simulation& sim, const Packing& packing) {
  sim.particles.reserve(packing.centres.size());
  for (std::size_t k = 0; k < packing.centres.size(); ++k)
    sim.particles.add(packing.centres[k], packing.radii[k], sim.params.concrete.density_kg_m3, Material::Concrete, false);
}

Wall platen(double z, const Vec3& normal, const Vec3& velocity, double friction_deg) {
  Wall w;
  w.point = Vec3(0, 0, z);
  w.normal = normal;
  w.velocity = velocity;
  w.tan_friction = std::tan(deg_to_rad(friction_deg));
  return w;
}

// A named vector of the scenario's state in a checkpoint.
std::vector<double> state_values(const std::map<std::string, std::vector<double>>& state, const std::string& name,
                                 const RunSettings& settings) {
  const auto it = state.find(name);
  if (it == state.end()) throw CheckpointError(settings.restart_from, "damaged: no scenario_state " + name);
  return it->second;
}

// Secant modulus level / strain at the first point of the loading curve where the
// stress reaches `level` (linear interpolation between samples); 0 if it never does.
double secant_at_fraction(const std::vector<double>& strain, const std::vector<double>& stress, double level,
                          double* strain_at_level) {
  for (std::size_t k = 1; k < stress.size(); ++k)
    if (stress[k] >= level && stress[k - 1] < level) {
      const double f = (level - stress[k - 1]) / (stress[k] - stress[k - 1]);
      const double e = strain[k - 1] + f * (strain[k] - strain[k - 1]);
      if (strain_at_level) *strain_at_level = e;
      return e > 0 ? level / e : 0.0;
    }
  return 0.0;
}

// Uniaxial loading of a cylinder: compression between platens (SPEC 5), or direct
// tension through the clamped end layers. Strains and stresses are reported in the
// sense of the loading (compression: shortening, compressive stress, lateral
// expansion positive; tension: elongation, tensile stress, lateral contraction
// positive), so that the peak, the secant modulus and Poisson's ratio are found
// the same way for both.
class UniaxialRun : public PreparedRun {
 public:
  UniaxialRun(const Scenario& scenario, bool tension) : tension_(tension), sign_(tension ? -1.0 : 1.0) {
    if (tension) check_tension(scenario);
    sim_.params = scenario.params;
    sim_.params.simulation.cohesive = true;
    const SpecimenParams& sp = sim_.params.specimen;
    packing_ = specimen_packing(sim_.params, PackingShape::Cylinder, Vec3(sp.diameter_m, sp.diameter_m, sp.height_m));
    add_concrete(sim_, packing_);
    double z_low = 1e300, z_high = -1e300;
    for (std::size_t k = 0; k < packing_.centres.size(); ++k) {
      z_low = std::min(z_low, packing_.centres[k].z() - packing_.radii[k]);
      z_high = std::max(z_high, packing_.centres[k].z() + packing_.radii[k]);
    }
    height0_ = z_high - z_low;
    area_ = 0.25 * kPi * sp.diameter_m * sp.diameter_m;
    const double platen_speed = sign_ * sp.strain_rate_s * height0_;
    if (sp.ends == SpecimenEnds::Walls) {
      sim_.walls.push_back(platen(z_low, Vec3::UnitZ(), Vec3::Zero(), sp.platen_friction_deg));
      sim_.walls.push_back(platen(z_high, -Vec3::UnitZ(), Vec3(0, 0, -platen_speed), sp.platen_friction_deg));
    } else {
      // Clamped ends: the DEs whose centres lie within 2 R_max of an end face move
      // with their platen along the axis and freely across it (frictionless
      // platens bonded to the specimen). 2 R_max is the reach of the links
      // (2 lambda R_max, lambda ~ 1.5) to within a DE size, so every DE that
      // deforms keeps all its neighbours.
      const double layer = 2.0 * sim_.params.packing.r_max_m;
      for (std::size_t k = 0; k < packing_.centres.size(); ++k) {
        const double z = packing_.centres[k].z();
        const int end = z < z_low + layer ? 0 : z > z_high - layer ? 1 : -1;
        if (end < 0) continue;
        clamped_[end].push_back(static_cast<Index>(k));
        sim_.particles.fixed[k] = kAxialPrescribed;
        if (end == 1) sim_.particles.velocity[k] = Vec3(0, 0, -platen_speed);
      }
      clamp_length0_ = mean_z(clamped_[1]) - mean_z(clamped_[0]);
    }
    // Extensometer: the axial strain of the middle half, from the mean axial
    // position of the DEs of two slices (2 R_max thick) across the whole section,
    // centred a quarter of the height from each end. It leaves out the platen
    // contacts and the end layers, as a compressometer on a test cylinder does.
    const double slice_half = sim_.params.packing.r_max_m;
    for (int end = 0; end < 2; ++end) {
      const double zc = z_low + (end == 0 ? 0.25 : 0.75) * height0_;
      for (std::size_t k = 0; k < packing_.centres.size(); ++k)
        if (std::abs(packing_.centres[k].z() - zc) <= slice_half) gauge_[end].push_back(static_cast<Index>(k));
    }
    gauge_length0_ = mean_z(gauge_[1]) - mean_z(gauge_[0]);
    // Lateral strain from the DEs on the lateral surface of the middle half.
    const double outer = 0.5 * sp.diameter_m - 2.0 * sim_.params.packing.r_max_m;
    for (std::size_t k = 0; k < packing_.centres.size(); ++k) {
      const Vec3& x = packing_.centres[k];
      const double rho = std::hypot(x.x(), x.y());
      if (rho > outer && x.z() > z_low + 0.25 * height0_ && x.z() < z_high - 0.25 * height0_) {
        surface_.push_back(static_cast<Index>(k));
        surface_rho0_.push_back(rho);
      }
    }
  }

  bool clamped() const { return sim_.params.specimen.ends == SpecimenEnds::Clamped; }
  // Platen displacement over the initial height (positive in the loading's sense).
  double axial_strain() const {
    if (clamped()) return sign_ * (clamp_length0_ - (mean_z(clamped_[1]) - mean_z(clamped_[0]))) / height0_;
    return (height0_ - (sim_.walls[1].point.z() - sim_.walls[0].point.z())) / height0_;
  }
  // Axial force the specimen exerts on a platen (> 0 in compression): on a wall,
  // its contact force; on a clamped layer, the axial force of the rest of the
  // specimen on it (the links inside the layer cancel in the sum).
  double platen_force(int end) const {
    if (!clamped()) return end == 1 ? sim_.walls[1].force.z() : -sim_.walls[0].force.z();
    double sum = 0.0;
    for (Index k : clamped_[end]) sum += sim_.particles.force[k].z();
    return end == 1 ? sum : -sum;
  }
  double mean_z(const std::vector<Index>& set) const {
    double sum = 0.0;
    for (Index k : set) sum += sim_.particles.position[k].z();
    return set.empty() ? 0.0 : sum / static_cast<double>(set.size());
  }
  // Shortening (tension: elongation) of the middle half over its initial length.
  double gauge_strain() const {
    return sign_ * (gauge_length0_ - (mean_z(gauge_[1]) - mean_z(gauge_[0]))) / gauge_length0_;
  }
  double axial_stress() const { return sign_ * 0.5 * (platen_force(1) + platen_force(0)) / area_; }
  double lateral_strain() const {
    double sum = 0.0;
    for (std::size_t k = 0; k < surface_.size(); ++k) {
      const Vec3& x = sim_.particles.position[surface_[k]];
      sum += (std::hypot(x.x(), x.y()) - surface_rho0_[k]) / surface_rho0_[k];
    }
    return surface_.empty() ? 0.0 : sign_ * sum / surface_.size();
  }

  Simulation& simulation() override { return sim_; }

 protected:
  LoopControl start(const RunSettings& settings) override {
    if (!settings.quiet) print_packing(packing_);
    sim_.initialise();
    const SpecimenParams& sp = sim_.params.specimen;
    LoopControl control = loop_control(sim_.params.simulation, sim_.dt,
                                       static_cast<std::int64_t>(std::ceil(sp.max_strain / sp.strain_rate_s / sim_.dt)), 1000, 10);
    control.columns = {
        {"t_s", [](const Simulation& s) { return s.time; }},
        {"axial_strain", [this](const Simulation&) { return axial_strain(); }},
        {"axial_stress_pa", [this](const Simulation&) { return axial_stress(); }},
        {"gauge_strain", [this](const Simulation&) { return gauge_strain(); }},
        {"lateral_strain", [this](const Simulation&) { return lateral_strain(); }},
        {"volumetric_strain", [this](const Simulation&) { return axial_strain() - 2.0 * lateral_strain(); }},
    };
    add_standard_outputs(control, true);
    control.hooks_read_des = true;  // the platens' forces, the gauges' positions
    control.stop = [this](Simulation& s, std::string& reason) {
      const double strain = axial_strain(), stress = axial_stress();
      strain_.push_back(strain);
      stress_.push_back(stress);
      lateral_.push_back(lateral_strain());
      gauge_strain_.push_back(gauge_strain());
      if (stress > peak_) {
        peak_ = stress;
        strain_at_peak_ = strain;
      }
      kinetic_.push_back(s.kinetic_energy());
      elastic_.push_back(s.elastic_energy());
      if (strain > 1.05 * strain_at_peak_ && stress < s.params.specimen.stop_stress_ratio * peak_) {
        reason = fmt::format("past the peak, stress below {} of it", s.params.specimen.stop_stress_ratio);
        return true;
      }
      if (strain >= s.params.specimen.max_strain) {
        reason = "specimen.max_strain reached";
        return true;
      }
      return false;
    };
    control.save_state = [this](std::map<std::string, std::vector<double>>& state) {
      state["strain"] = strain_, state["stress"] = stress_, state["lateral_strain"] = lateral_;
      state["gauge_strain"] = gauge_strain_, state["kinetic"] = kinetic_, state["elastic"] = elastic_;
      state["peak"] = {peak_, strain_at_peak_};
    };
    control.restore_state = [this, &settings](const std::map<std::string, std::vector<double>>& state) {
      const auto get = [&](const std::string& name) { return state_values(state, name, settings); };
      strain_ = get("strain"), stress_ = get("stress"), lateral_ = get("lateral_strain");
      gauge_strain_ = get("gauge_strain"), kinetic_ = get("kinetic"), elastic_ = get("elastic");
      const std::vector<double> peak = get("peak");
      if (peak.size() != 2) throw CheckpointError(settings.restart_from, "damaged: scenario_state peak");
      peak_ = peak[0], strain_at_peak_ = peak[1];
    };
    return control;
  }

  nlohmann::json conclude(const LoopResult& loop, const std::string& out) override {
    const SpecimenParams& sp = sim_.params.specimen;
    write_final_csv((std::filesystem::path(out) / "final.csv").string(), sim_);
    nlohmann::json j = standard_summary(sim_, loop, sim_.params.simulation.name, tension_ ? "tension" : "uniaxial");
    // Quasi-static check on the loading branch, from half the peak stress to the
    // peak (the start-up wave of the platen has passed): kinetic / elastic energy.
    double kinetic_ratio = 0.0;
    for (std::size_t k = 0; k < stress_.size() && strain_[k] <= strain_at_peak_; ++k)
      if (stress_[k] >= 0.5 * peak_ && elastic_[k] > 0.0) kinetic_ratio = std::max(kinetic_ratio, kinetic_[k] / elastic_[k]);
    double strain_40 = 0.0;
    const double young = secant_at_fraction(strain_, stress_, 0.4 * peak_, &strain_40);
    // The modulus and Poisson's ratio from the extensometer (the middle half,
    // where the lateral strain is measured too); the platen-gap modulus beside it.
    double gauge_40 = 0.0;
    const double young_gauge = secant_at_fraction(gauge_strain_, stress_, 0.4 * peak_, &gauge_40);
    double lateral_40 = 0.0;
    for (std::size_t k = 1; k < gauge_strain_.size(); ++k)
      if (gauge_strain_[k] >= gauge_40) {
        lateral_40 = lateral_[k];
        break;
      }
    j["peak_stress_pa"] = peak_;
    if (tension_) j["tensile_strength_pa"] = peak_;
    j["young_modulus_pa"] = young_gauge;
    j["young_modulus_platens_pa"] = young;
    j["gauge_length_m"] = gauge_length0_;
    j["poisson_ratio"] = gauge_40 > 0 ? lateral_40 / gauge_40 : 0.0;
    j["strain_at_peak"] = strain_at_peak_;
    j["kinetic_to_elastic_energy_max"] = kinetic_ratio;
    j["specimen"] = {{"diameter_m", sp.diameter_m},
                     {"height_m", height0_},
                     {"strain_rate_s", sp.strain_rate_s},
                     {"ends", clamped() ? "clamped" : "walls"},
                     {"clamped_des", clamped_[0].size() + clamped_[1].size()}};
    j["packing"] = packing_report(packing_, sim_.params.packing);
    if (!settings().quiet) {
      std::fputs(performance_report(sim_, loop).c_str(), stdout);
      std::printf("%s %.2f MPa at strain %.4f %%, E %.2f GPa (middle half; %.2f GPa from the platens), nu %.3f, max kinetic/elastic %.3g\n",
                  tension_ ? "tension: f_t" : "uniaxial: f_c", peak_ / 1e6, 100 * strain_at_peak_, young_gauge / 1e9, young / 1e9, j["poisson_ratio"].get<double>(), kinetic_ratio);
    }
    return j;
  }

 private:
  bool tension_ = false;
  double sign_ = 1.0;  // +1 compression, -1 tension: the loading's sense
  Simulation sim_;
  Packing packing_;
  double height0_ = 0, area_ = 0;
  std::vector<Index> surface_;
  std::vector<double> surface_rho0_;
  std::vector<Index> gauge_[2], clamped_[2];
  double clamp_length0_ = 0;
  double gauge_length0_ = 0;
  std::vector<double> strain_, stress_, lateral_, gauge_strain_, kinetic_, elastic_;
  double peak_ = 0, strain_at_peak_ = 0;
};

// Hydrostatic compression: the six faces of the cube pushed inwards at the same
// strain rate (an isotropic strain path, the equivalent of servo-controlled walls
// for an isotropic specimen: the three wall stresses are reported to show it stays
// hydrostatic), reversed when the mean stress reaches the target, until it is
// back to zero. Oedometric compression (uniaxial strain, the path of the concrete
// under a flat nose): the same cube with its four lateral faces held and only the
// two z faces moving, at the strain rate along z.
class HydrostaticRun : public PreparedRun {
 public:
  HydrostaticRun(const Scenario& scenario, bool oedometric) : oedometric_(oedometric) {
    sim_.params = scenario.params;
    sim_.params.simulation.cohesive = true;
    const double a = sim_.params.specimen.edge_m;
    packing_ = specimen_packing(sim_.params, PackingShape::Box, Vec3(a, a, a));
    add_concrete(sim_, packing_);
    edge0_ = a;
    for (int d = 0; d < 3; ++d) {
      Wall low, high;
      low.point = Vec3::Zero();
      low.normal = Vec3::Unit(d);
      high.point = Vec3::Constant(a);
      high.normal = -Vec3::Unit(d);
      sim_.walls.push_back(low);
      sim_.walls.push_back(high);
    }
    set_wall_speed(+1.0);
  }

  void set_wall_speed(double sign) {
    const double speed = 0.5 * sim_.params.specimen.strain_rate_s * edge0_ * sign;
    for (std::size_t k = 0; k < sim_.walls.size(); ++k)  // inwards when loading; lateral faces held if oedometric
      sim_.walls[k].velocity = oedometric_ && k < 4 ? Vec3::Zero() : Vec3(sim_.walls[k].normal * speed);
  }
  double length(int d) const { return sim_.walls[2 * d + 1].point[d] - sim_.walls[2 * d].point[d]; }
  double wall_stress(int d) const {
    const double area = length((d + 1) % 3) * length((d + 2) % 3);
    return 0.5 * (sim_.walls[2 * d].force.dot(-sim_.walls[2 * d].normal) + sim_.walls[2 * d + 1].force.dot(-sim_.walls[2 * d + 1].normal)) / area;
  }
  double mean_stress() const { return (wall_stress(0) + wall_stress(1) + wall_stress(2)) / 3.0; }
  double volumetric_strain() const { return 1.0 - length(0) * length(1) * length(2) / (edge0_ * edge0_ * edge0_); }
  // What the loading curve and its tangent moduli follow: the mean stress
  // (hydrostatic) or the axial stress (oedometric), against the volumetric strain
  // (which is the axial strain when the lateral faces are held).
  double curve_stress() const { return oedometric_ ? wall_stress(2) : mean_stress(); }
  // That stress at the maximum of the mean stress.
  double curve_stress_at_max() const { return oedometric_ ? axial_at_max_ : max_stress_; }
  const char* name() const { return oedometric_ ? "oedometric" : "hydrostatic"; }

  Simulation& simulation() override { return sim_; }

 protected:
  LoopControl start(const RunSettings& settings) override {
    if (!settings.quiet) print_packing(packing_);
    sim_.initialise();
    const SpecimenParams& sp = sim_.params.specimen;
    // Loading and unloading, each at most max_strain per axis.
    LoopControl control = loop_control(sim_.params.simulation, sim_.dt,
                                       static_cast<std::int64_t>(std::ceil(2.0 * sp.max_strain / sp.strain_rate_s / sim_.dt)), 1000, 10);
    control.columns = {
        {"t_s", [](const Simulation& s) { return s.time; }},
        {"mean_stress_pa", [this](const Simulation&) { return mean_stress(); }},
        {"volumetric_strain", [this](const Simulation&) { return volumetric_strain(); }},
        {"stress_x_pa", [this](const Simulation&) { return wall_stress(0); }},
        {"stress_y_pa", [this](const Simulation&) { return wall_stress(1); }},
        {"stress_z_pa", [this](const Simulation&) { return wall_stress(2); }},
    };
    add_standard_outputs(control, true);
    control.stop = [this](Simulation& s, std::string& reason) {
      const double p = mean_stress(), ev = volumetric_strain();
      if (!unloading_) {
        if (p > max_stress_) {
          max_stress_ = p;
          strain_at_max_ = ev;
          deviator_at_max_ = std::max({std::fabs(wall_stress(0) - p), std::fabs(wall_stress(1) - p), std::fabs(wall_stress(2) - p)});
          if (oedometric_) axial_at_max_ = wall_stress(2), lateral_at_max_ = 0.5 * (wall_stress(0) + wall_stress(1));
        }
        curve_strain_.push_back(ev);
        curve_stress_.push_back(curve_stress());
        // max_strain is per axis: three axes strained when hydrostatic, one when oedometric.
        if (p >= s.params.specimen.max_mean_stress_pa || ev >= (oedometric_ ? 1.0 : 3.0) * s.params.specimen.max_strain) {
          unloading_ = true;
          set_wall_speed(-1.0);
        }
        return false;
      }
      // Unloaded: the curve's stress under 0.2 % of its value at the maximum (the
      // axial stress when oedometric: the held lateral faces may keep a stress locked in).
      if (curve_stress() <= 0.002 * curve_stress_at_max()) {
        reason = "unloaded";
        permanent_ = ev;
        return true;
      }
      return false;
    };
    control.save_state = [this](std::map<std::string, std::vector<double>>& state) {
      state["curve_strain"] = curve_strain_, state["curve_stress"] = curve_stress_;
      state["phase"] = {unloading_ ? 1.0 : 0.0, max_stress_, strain_at_max_, permanent_, deviator_at_max_};
      if (oedometric_) state["axial_lateral_at_max"] = {axial_at_max_, lateral_at_max_};
    };
    control.restore_state = [this, &settings](const std::map<std::string, std::vector<double>>& state) {
      curve_strain_ = state_values(state, "curve_strain", settings);
      curve_stress_ = state_values(state, "curve_stress", settings);
      const std::vector<double> phase = state_values(state, "phase", settings);
      if (phase.size() != 5) throw CheckpointError(settings.restart_from, "damaged: scenario_state phase");
      unloading_ = phase[0] != 0.0;
      max_stress_ = phase[1], strain_at_max_ = phase[2], permanent_ = phase[3], deviator_at_max_ = phase[4];
      if (oedometric_) {
        const std::vector<double> at_max = state_values(state, "axial_lateral_at_max", settings);
        if (at_max.size() != 2) throw CheckpointError(settings.restart_from, "damaged: scenario_state axial_lateral_at_max");
        axial_at_max_ = at_max[0], lateral_at_max_ = at_max[1];
      }
    };
    return control;
  }

  nlohmann::json conclude(const LoopResult& loop, const std::string& out) override {
    // Not unloaded yet (the strain limit, or a run stopped early): what remains now.
    const double permanent = permanent_ < 0 ? volumetric_strain() : permanent_;
    write_final_csv((std::filesystem::path(out) / "final.csv").string(), sim_);
    nlohmann::json j = standard_summary(sim_, loop, sim_.params.simulation.name, name());
    j["max_mean_stress_pa"] = max_stress_;
    j["volumetric_strain_at_max"] = strain_at_max_;
    j["permanent_volumetric_strain"] = permanent;
    j["deviatoric_stress_at_max_pa"] = deviator_at_max_;
    // Tangent moduli along the loading curve (over tenths of its stress range):
    // elastic, softest (compaction), last (stiffening). Hydrostatic: the bulk
    // modulus dp/d eps_v; oedometric: the constrained modulus d sigma_z / d eps_z.
    const double top = curve_stress_at_max();
    std::vector<double> moduli;
    for (int tenth = 0; tenth < 10; ++tenth) {
      const double lo = top * tenth / 10.0, hi = top * (tenth + 1) / 10.0;
      double e_lo = -1, e_hi = -1;
      for (std::size_t k = 0; k < curve_stress_.size(); ++k) {
        if (e_lo < 0 && curve_stress_[k] >= lo) e_lo = curve_strain_[k];
        if (e_hi < 0 && curve_stress_[k] >= hi) e_hi = curve_strain_[k];
      }
      moduli.push_back(e_hi > e_lo && e_lo >= 0 ? (hi - lo) / (e_hi - e_lo) : 0.0);
    }
    if (oedometric_) {
      j["axial_stress_at_max_pa"] = axial_at_max_;
      j["lateral_stress_at_max_pa"] = lateral_at_max_;
      j["tangent_constrained_modulus_by_tenth_pa"] = moduli;
    } else {
      j["tangent_bulk_modulus_by_tenth_pa"] = moduli;
    }
    j["packing"] = packing_report(packing_, sim_.params.packing);
    if (!settings().quiet) {
      std::fputs(performance_report(sim_, loop).c_str(), stdout);
      std::printf("%s: max mean stress %.1f MPa at volumetric strain %.3f %%, permanent %.3f %%\n", name(), max_stress_ / 1e6,
                  100 * strain_at_max_, 100 * permanent);
      if (oedometric_)
        std::printf("oedometric: axial stress %.1f MPa, lateral %.1f MPa at the maximum\n", axial_at_max_ / 1e6,
                    lateral_at_max_ / 1e6);
    }
    return j;
  }

 private:
  Simulation sim_;
  Packing packing_;
  double edge0_ = 0;
  bool unloading_ = false;
  bool oedometric_ = false;
  double max_stress_ = 0, strain_at_max_ = 0, permanent_ = -1, deviator_at_max_ = 0;
  double axial_at_max_ = 0, lateral_at_max_ = 0;  // oedometric: sigma_z and the mean of sigma_x, sigma_y
  std::vector<double> curve_strain_, curve_stress_;
};

}  // namespace

void check_tension(const Scenario& scenario) {
  if (scenario.params.specimen.ends != SpecimenEnds::Clamped)
    throw InputError(scenario.file, 0, "simulation.type \"tension\" pulls the specimen by its clamped end layers: specimen.ends must be \"clamped\"");
}

std::unique_ptr<PreparedRun> prepare_uniaxial(const Scenario& scenario) {
  return std::make_unique<UniaxialRun>(scenario, false);
}
std::unique_ptr<PreparedRun> prepare_tension(const Scenario& scenario) { return std::make_unique<UniaxialRun>(scenario, true); }
std::unique_ptr<PreparedRun> prepare_hydrostatic(const Scenario& scenario) {
  return std::make_unique<HydrostaticRun>(scenario, false);
}
std::unique_ptr<PreparedRun> prepare_oedometric(const Scenario& scenario) {
  return std::make_unique<HydrostaticRun>(scenario, true);
}

}  // namespace demcrete
