// The missile impact on the reinforced slab (SPEC 5, 6): the slab
// builder's concrete and rebar, the lateral borders fixed, the rigid missile
// starting against the front face (top, z = H) and moving along -z.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <stdexcept>

#include "analysis/formulae.hpp"
#include "analysis/link_statistics.hpp"
#include "build/slab.hpp"
#include "core/comm.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "scenario/scenarios.hpp"

namespace demcrete {

// The slab's geometry against the missile, the packing and the rebar: refused
// before the slab is packed (and by `demcrete run --check`).
void check_impact(const Scenario& scenario) {
  const Params& p = scenario.params;
  const SlabParams& slab = p.slab;
  const double lx = slab.size_m[0], ly = slab.size_m[1], h = slab.size_m[2];
  if (2.0 * slab.fixed_border_m >= std::min(lx, ly))
    throw scenario.error_at({"slab.fixed_border_m", "slab.size_m"}, fmt::format("slab.fixed_border_m = {} leaves no free slab between the fixed borders of a "
                                          "{} x {} m slab; expected < {}", slab.fixed_border_m, lx, ly,
                                          0.5 * std::min(lx, ly)));
  if (p.missile.diameter_m >= std::min(lx, ly) - 2.0 * slab.fixed_border_m)
    throw scenario.error_at({"missile.diameter_m", "slab.size_m", "slab.fixed_border_m"}, fmt::format("missile.diameter_m = {} is not smaller than the free part of the slab "
                                          "({} m between the fixed borders)", p.missile.diameter_m,
                                          std::min(lx, ly) - 2.0 * slab.fixed_border_m));
  if (h < 4.0 * p.packing.r_max_m)
    throw scenario.error_at({"slab.size_m", "packing.r_max_m"}, fmt::format("slab.size_m thickness {} m is under 4 packing.r_max_m", h));
  if (p.rebar.enabled) {
    const RebarParams& rb = p.rebar;
    if (2.0 * rb.bar_radius_m * rb.des_per_bar > std::min(lx, ly))
      throw scenario.error_at({"rebar.des_per_bar", "rebar.bar_radius_m", "slab.size_m"}, fmt::format("rebar bars of {} DEs of radius {} m are {} m long, longer than the slab",
                                            rb.des_per_bar, rb.bar_radius_m, 2.0 * rb.bar_radius_m * rb.des_per_bar));
    if (rb.cover_m + 4.0 * rb.bar_radius_m > 0.5 * h)
      throw scenario.error_at({"rebar.cover_m", "rebar.bar_radius_m", "slab.size_m"}, fmt::format("rebar.cover_m + two bar diameters ({} m) exceed half the slab thickness",
                                            rb.cover_m + 4.0 * rb.bar_radius_m));
  }
}

namespace {

namespace fs = std::filesystem;

// Times of the mid-plane sections (the paper's Figs. 12, 13).
constexpr double kSectionTimes[] = {0.35e-3, 0.5e-3};
constexpr double kDefaultDuration = 0.011;     // s, the paper's 11 ms
constexpr double kVtkInterval = 0.5e-3;        // s between VTK snapshots by default
constexpr double kSeriesInterval = 5e-6;       // s between series rows by default
constexpr double kRestFraction = 0.01;         // of V0: the missile counts as at rest below it
constexpr double kRestWindow = 1e-3;           // s at rest (or moving back) before the run stops
// Regions of the damping ledger (Simulation::damping_region).
constexpr std::uint8_t kSpanRegion = 0, kBorderRegion = 1, kMissileRegion = 2, kFixedRegion = 3;
// Volume of a bar segment one DE diameter long (pi r^2 2r) over the DE's (4/3 pi r^3).
constexpr double kRebarSegmentOverSphere = 1.5;

// The largest fractions of links in hardening and in tension over the samples,
// and the statistics of the last one.
struct LinkMaxima {
  double hardening = 0.0, time_of_hardening = 0.0;
  double tension = 0.0, time_of_tension = 0.0;
  LinkStatistics final_stats;

  void track(const Simulation& s, const LinkStatistics& st) {
    const double h = st.hardening_fraction(), t = st.tension_fraction();
    if (h > hardening) {
      hardening = h;
      time_of_hardening = s.time;
    }
    if (t > tension) {
      tension = t;
      time_of_tension = s.time;
    }
    final_stats = st;
  }
};

class ImpactRun : public PreparedRun {
 public:
  explicit ImpactRun(const Scenario& scenario) {
    check_impact(scenario);
    sim_.params = scenario.params;
    Params& p = sim_.params;
    p.simulation.cohesive = true;
    const SlabParams& slab = p.slab;
    const double lx = slab.size_m[0], ly = slab.size_m[1], h = slab.size_m[2];
    model_ = build_slab(slab, p.rebar, p.packing, static_cast<std::uint64_t>(p.simulation.seed), default_packing_cache());
    // SPEC 1: the slab weighs what the real one does. The concrete DEs get the
    // concrete's (bulk) density over their solid fraction; a rebar DE carries the
    // mass of the bar segment it stands for, a cylinder one diameter long: 3/2 of
    // its sphere's volume.
    concrete_density_ = p.concrete.density_kg_m3 / model_.concrete_solid_fraction;
    rebar_density_ = kRebarSegmentOverSphere * p.steel.density_kg_m3;
    sim_.particles.reserve(model_.centres.size());
    for (std::size_t k = 0; k < model_.centres.size(); ++k) {
      const bool steel = model_.material[k] == Material::Steel;
      sim_.particles.add(model_.centres[k], model_.radii[k], steel ? rebar_density_ : concrete_density_,
                         model_.material[k], model_.fixed[k] != 0);
    }
    sim_.rebar_pairs = model_.rebar_pairs;
    // The damping ledger's regions (docs/model.md): the DEs that start within one
    // missile diameter of its axis, the free DEs within one slab thickness of the
    // fixed border, the rest of the free span; fixed DEs are not damped.
    sim_.damping_region.resize(model_.centres.size());
    for (std::size_t k = 0; k < model_.centres.size(); ++k) {
      const Vec3& x = model_.centres[k];
      const double to_border =
          std::min({x.x(), lx - x.x(), x.y(), ly - x.y()}) - slab.fixed_border_m;
      const double to_axis = std::hypot(x.x() - 0.5 * lx, x.y() - 0.5 * ly);
      sim_.damping_region[k] = model_.fixed[k]                       ? kFixedRegion
                               : to_axis < p.missile.diameter_m     ? kMissileRegion
                               : to_border < h                      ? kBorderRegion
                                                                    : kSpanRegion;
    }

    // The missile: axis along -z through the slab centre, its nose against the
    // highest DE under it (plus the stand-off).
    RigidBody missile = make_missile(p.missile);
    missile.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Vec3::UnitX()));
    const Vec3 centre(0.5 * lx, 0.5 * ly, 0.0);
    double top = -1e300, bottom = 1e300;
    for (std::size_t k = 0; k < model_.centres.size(); ++k) {
      const Vec3& x = model_.centres[k];
      bottom = std::min(bottom, x.z() - model_.radii[k]);
      if (std::hypot(x.x() - centre.x(), x.y() - centre.y()) < missile.radius + model_.radii[k])
        top = std::max(top, x.z() + model_.radii[k]);
    }
    if (top < -1e299) top = h;
    face_z_ = top + p.missile.standoff_m;
    rear_z_ = bottom;
    const double tip_local = missile.nose == NoseShape::Flat ? missile.nose_base_z : missile.nose_base_z + missile.radius;
    missile.position = Vec3(centre.x(), centre.y(), face_z_ + tip_local);
    missile.velocity = Vec3(0.0, 0.0, -p.missile.velocity_m_s);
    direction_ = -Vec3::UnitZ();
    missile_length_ = tip_local - missile.tail_z;
    sim_.bodies.push_back(missile);
    tip0_ = sim_.bodies[0].nose_tip();
    thickness_ = face_z_ - p.missile.standoff_m - rear_z_;
  }

  double penetration() const { return (sim_.bodies[0].nose_tip() - tip0_).dot(direction_) - sim_.params.missile.standoff_m; }
  double missile_velocity() const { return sim_.bodies[0].velocity.dot(direction_); }
  // Force of the slab on the missile against its motion (> 0 when it brakes).
  double missile_force() const { return -sim_.bodies[0].force.dot(direction_); }

  Simulation& simulation() override { return sim_; }

 protected:
  LoopControl start(const RunSettings& settings) override {
    const Params& p = sim_.params;
    if (!settings.quiet) {
      print_packing(model_.packing);
      std::printf("slab: %zu concrete DEs (%zu taken out: overlapping a bar), %zu rebar DEs, "
                  "%zu fixed; concrete solid fraction %.4f, DE density %.0f kg/m3\n",
                  model_.n_concrete, model_.removed_for_rebar, model_.n_rebar,
                  static_cast<std::size_t>(std::count(model_.fixed.begin(), model_.fixed.end(), 1)),
                  model_.concrete_solid_fraction, concrete_density_);
    }
    sim_.initialise();
    const SimulationParams& sp = p.simulation;
    const auto default_steps = static_cast<std::int64_t>(std::ceil(kDefaultDuration / sim_.dt - 1e-9));
    LoopControl control = loop_control(sp, sim_.dt, default_steps, 1, 1);
    if (sp.series_every <= 0)
      control.series_every = std::max<std::int64_t>(1, std::llround(kSeriesInterval / sim_.dt));
    if (sp.vtk_every == 0) control.vtk_every = std::max<std::int64_t>(1, std::llround(kVtkInterval / sim_.dt));
    control.columns.push_back({"t_s", [](const Simulation& s) { return s.time; }});
    control.columns.push_back({"penetration_m", [this](const Simulation&) { return penetration(); }});
    control.columns.push_back({"missile_velocity_m_s", [this](const Simulation&) { return missile_velocity(); }});
    control.columns.push_back({"missile_force_n", [this](const Simulation&) { return missile_force(); }});
    control.columns.push_back({"missile_kinetic_energy_j", [](const Simulation& s) {
                                 const RigidBody& b = s.bodies[0];
                                 return 0.5 * b.mass * b.velocity.squaredNorm();
                               }});
    control.columns.push_back({"damping_missile_zone_j",
                               [](const Simulation& s) { return s.energy.damping_by_region[kMissileRegion]; }});
    control.columns.push_back({"damping_border_zone_j",
                               [](const Simulation& s) { return s.energy.damping_by_region[kBorderRegion]; }});
    control.columns.push_back({"damping_free_span_j",
                               [](const Simulation& s) { return s.energy.damping_by_region[kSpanRegion]; }});
    control.columns.push_back({"missile_contacts", [](const Simulation& s) {
                                 double n = 0;
                                 for (const BodyContact& c : s.body_contacts) n += c.normal_force < 0.0;
                                 return n;
                               }});
    // The link-state maxima come from the statistics each series sample computes.
    add_standard_outputs(control, true, [this](const Simulation& s, const LinkStatistics& st) { maxima_.track(s, st); });

    const fs::path out(settings.out_dir);
    fs::create_directories(out / "sections");
    control.observe = [this, out](const Simulation& s) {
      const double pen = penetration();
      if (pen > max_penetration_) {
        max_penetration_ = pen;
        time_of_max_penetration_ = s.time;
      }
      while (next_section_ < std::size(kSectionTimes) && s.time >= kSectionTimes[next_section_] - 0.5 * s.dt) {
        ScopedPhase timer(sim_.timers, Phase::Output);
        write_section(out / "sections", kSectionTimes[next_section_]);
        ++next_section_;
      }
    };
    // Early stop: the missile has been at rest or moving back (velocity along its
    // axis under 1 % of V0) for kRestWindow, so it does not come back (the
    // concrete it pushed may still be moving away), or it has perforated and
    // its tail is past the rear face.
    control.stop = [this](Simulation& s, std::string& reason) {
      const double v = missile_velocity();
      if (v > kRestFraction * sim_.params.missile.velocity_m_s) {
        rest_since_ = -1.0;
      } else if (rest_since_ < 0.0) {
        rest_since_ = s.time;
      } else if (s.time - rest_since_ >= kRestWindow) {
        reason = fmt::format("the missile came to rest at {:.4g} mm (velocity {:.3g} m/s since t = {:.4g} ms)",
                             1e3 * penetration(), v, 1e3 * rest_since_);
        return true;
      }
      if (penetration() > thickness_ + missile_length_ + 2.0 * sim_.params.packing.r_max_m) {
        reason = fmt::format("the missile perforated and left the slab (t = {:.4g} ms)", 1e3 * s.time);
        return true;
      }
      return false;
    };
    // What observe and stop accumulate, for the checkpoints.
    control.save_state = [this](std::map<std::string, std::vector<double>>& state) {
      state["next_section"] = {static_cast<double>(next_section_)};
      state["rest_since_s"] = {rest_since_};
      state["max_penetration"] = {max_penetration_, time_of_max_penetration_};
      state["hardening_max"] = {maxima_.hardening, maxima_.time_of_hardening};
      state["tension_max"] = {maxima_.tension, maxima_.time_of_tension};
    };
    control.restore_state = [this, &settings](const std::map<std::string, std::vector<double>>& state) {
      auto values = [&](const std::string& name, std::size_t n) {
        const auto it = state.find(name);
        if (it == state.end() || it->second.size() != n)
          throw CheckpointError(settings.restart_from, "damaged: no scenario_state " + name + " of " + std::to_string(n));
        return it->second;
      };
      next_section_ = static_cast<std::size_t>(values("next_section", 1)[0]);
      rest_since_ = values("rest_since_s", 1)[0];
      const auto pen = values("max_penetration", 2), hard = values("hardening_max", 2), tens = values("tension_max", 2);
      max_penetration_ = pen[0], time_of_max_penetration_ = pen[1];
      maxima_.hardening = hard[0], maxima_.time_of_hardening = hard[1];
      maxima_.tension = tens[0], maxima_.time_of_tension = tens[1];
    };
    return control;
  }

  nlohmann::json conclude(const LoopResult& loop, const std::string& out_dir) override {
    const Params& p = sim_.params;
    const fs::path out(out_dir);
    // The final state counted on a copy: the run may go on after this.
    LinkMaxima maxima = maxima_;
    maxima.track(sim_, link_statistics(sim_));
    fs::create_directories(out / "sections");
    write_section(out / "sections", -1.0);
    write_final_csv((out / "final.csv").string(), sim_);
    write_damage_csv((out / "damage.csv").string());

    nlohmann::json j = standard_summary(sim_, loop, p.simulation.name, "impact");
    summarise(j, maxima);
    j["packing"] = packing_report(model_.packing, p.packing);
    if (!settings().quiet) {
      std::fputs(performance_report(sim_, loop).c_str(), stdout);
      const bool perforated = j["perforated"];
      std::printf("impact: %s; residual velocity %.4g m/s; maximum penetration %.4g mm of %.4g mm; "
                  "links in hardening max %.3g %% (ever %.3g %%), in tension max %.3g %%, broken %.3g %%; "
                  "wall time %.1f s\n",
                  perforated ? "PERFORATED" : "not perforated", static_cast<double>(j["residual_velocity_m_s"]),
                  1e3 * max_penetration_, 1e3 * thickness_, 100.0 * maxima.hardening,
                  100.0 * static_cast<double>(j["hardening_fraction_ever"]), 100.0 * maxima.tension,
                  100.0 * static_cast<double>(j["broken_fraction"]), loop.wall_s);
      if (!loop.stop_reason.empty()) std::printf("stopped early: %s\n", loop.stop_reason.c_str());
    }
    return j;
  }

 private:
  // The DEs cut by the mid-plane y = Ly/2 and the links whose midpoint lies
  // within r_max of it, at time t (t < 0: the end of the run). Each rank forms
  // the rows of its own DEs and interactions, which it holds up to date with the
  // DEs at their other ends (the damage of a DE counts its links, its own
  // interactions or its ghosts), and rank 0 writes them in rank order: the rows
  // one rank writes, in its order. Nothing but the rows is copied.
  void write_section(const fs::path& dir, double t) const {
    const std::string tag = t < 0 ? std::string("final") : fmt::format("t{:.3f}ms", 1e3 * t);
    const double y_mid = 0.5 * sim_.params.slab.size_m[1];
    const double band = sim_.params.packing.r_max_m;
    const ParticleStore& P = sim_.particles;
    const InteractionStore& s = sim_.interactions;
    const auto [de_begin, de_end] = sim_.own_des();
    const auto [k_begin, k_end] = sim_.own_interactions();
    const std::vector<double> damage = damage_per_de(sim_);
    std::string de_rows, link_rows;
    for (std::size_t k = de_begin; k < de_end; ++k) {
      if (std::fabs(P.position[k].y() - y_mid) > P.radius[k]) continue;
      de_rows += fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{},{:.6g},{:.6g}\n", P.position[k].x(), P.position[k].y(),
                             P.position[k].z(), P.radius[k], material_name(P.material[k]), damage[k],
                             P.velocity[k].norm());
    }
    // The links (intact or broken) and the contacts that have compacted; reached_hardening
    // marks those of the paper's hardening count (docs/model.md).
    for (std::size_t k = k_begin; k < k_end; ++k) {
      const LinkHistory& hist = s.history[k];
      const bool contact = hist.kind == InteractionKind::Contact;
      if (!(hist.flags & (kWasCohesive | kWasSteel)) && !(contact && hist.max_closure > 0.0)) continue;
      const Vec3 mid = 0.5 * (P.position[s.first[k]] + P.position[s.second[k]]);
      if (std::fabs(mid.y() - y_mid) > band) continue;
      const bool reached = contact ? hist.max_closure > 0.0 && s.normal_force[k] < 0.0
                                   : hist.kind == InteractionKind::ConcreteLink && (hist.flags & kEverHardened);
      link_rows += fmt::format("{:.6g},{:.6g},{},{},{},{},{:.6g},{}\n", mid.x(), mid.z(),
                               link_state_name(reported_state(hist)), (hist.flags & kEverHardened) ? 1 : 0,
                               reached ? 1 : 0, (hist.flags & kBrokeInShear) ? 1 : 0, s.normal_force[k],
                               (hist.flags & kWasSteel) ? 1 : 0);
    }
    de_rows = comm::texts_on_rank0(de_rows);
    link_rows = comm::texts_on_rank0(link_rows);
    if (comm::rank() != 0) return;
    write_file_atomically((dir / ("des_" + tag + ".csv")).string(), [&](const std::string& temporary) {
      std::ofstream des(temporary);
      des << "# t_s=" << fmt::format("{:.9g}", sim_.time) << " section y_m=" << y_mid << "\n";
      des << "x_m,y_m,z_m,radius_m,material,damage,speed_m_s\n" << de_rows;
    });
    write_file_atomically((dir / ("links_" + tag + ".csv")).string(), [&](const std::string& temporary) {
      std::ofstream links(temporary);
      links << "# t_s=" << fmt::format("{:.9g}", sim_.time) << " section y_m=" << y_mid << " band_m=" << band << "\n";
      links << "x_m,z_m,state,ever_hardened,reached_hardening,broke_in_shear,normal_force_n,steel\n" << link_rows;
    });
  }

  // The damage of each DE, a row each: each rank forms its own DEs' rows (their
  // links are its own interactions or its ghosts), rank 0 writes them in rank order.
  void write_damage_csv(const std::string& path) const {
    const std::vector<double> damage = damage_per_de(sim_);
    const auto [begin, end] = sim_.own_des();
    std::string rows;
    for (std::size_t p = begin; p < end; ++p) rows += fmt::format("{:.6g}\n", damage[p]);
    rows = comm::texts_on_rank0(rows);
    if (comm::rank() == 0) write_text_atomically(path, "damage\n" + rows);
  }

  void summarise(nlohmann::json& j, const LinkMaxima& maxima) const {
    const Params& p = sim_.params;
    const double v_end = missile_velocity();
    const bool perforated = max_penetration_ >= thickness_;
    j["concrete_law"] = concrete_law_name(p.concrete.law);
    j["max_penetration_m"] = max_penetration_;
    j["time_of_max_penetration_s"] = time_of_max_penetration_;
    j["perforated"] = perforated;
    // What the run shows of the perforation: "undecided" when it ended (at its
    // duration) with the missile not through and still moving in, faster than
    // the rest threshold of the early stop: run longer, it may yet perforate.
    j["outcome"] = perforated                                                   ? "perforated"
                   : v_end > kRestFraction * sim_.params.missile.velocity_m_s ? "undecided"
                                                                              : "not_perforated";
    j["residual_velocity_m_s"] = perforated ? std::max(0.0, v_end) : 0.0;
    j["missile_final_velocity_m_s"] = v_end;
    j["final_penetration_m"] = penetration();
    const LinkStatistics& st = maxima.final_stats;
    j["hardening_fraction_max"] = maxima.hardening;
    j["time_of_hardening_fraction_max_s"] = maxima.time_of_hardening;
    j["hardening_fraction_ever"] = st.fraction(st.ever_hardened);
    j["tension_fraction_max"] = maxima.tension;
    j["time_of_tension_fraction_max_s"] = maxima.time_of_tension;
    j["broken_fraction"] = st.fraction(st.broken);
    j["broken_in_shear_fraction"] = st.fraction(st.broken_in_shear);
    j["n_concrete_links_initial"] = st.initial_cohesive;

    // Concrete thrown out beyond either face by more than the largest radius.
    double scabbed = 0.0, spalled = 0.0;
    const ParticleStore& P = sim_.particles;
    for (std::size_t k = 0; k < P.size(); ++k) {
      if (P.material[k] != Material::Concrete) continue;
      if (P.position[k].z() < rear_z_ - p.packing.r_max_m) scabbed += P.mass[k];
      if (P.position[k].z() > face_z_ - p.missile.standoff_m + p.packing.r_max_m) spalled += P.mass[k];
    }
    j["scabbed_mass_kg"] = scabbed;
    j["spalled_mass_kg"] = spalled;

    const RigidBody& m = sim_.bodies[0];
    j["missile"] = {{"mass_kg", m.mass},
                    {"diameter_m", 2.0 * m.radius},
                    {"length_m", missile_length_},
                    {"nose", p.missile.nose == NoseShape::Flat ? "flat" : "hemispherical"},
                    {"velocity_m_s", p.missile.velocity_m_s},
                    {"kinetic_energy_initial_j", 0.5 * m.mass * p.missile.velocity_m_s * p.missile.velocity_m_s},
                    {"kinetic_energy_final_j", 0.5 * m.mass * m.velocity.squaredNorm()}};
    const double reinforcement = p.rebar.enabled ? reinforcement_pct_each_way_each_face(p.slab, p.rebar) : 0.0;
    const std::vector<double> layers = p.rebar.enabled ? rebar_layer_heights(p.slab, p.rebar) : std::vector<double>{};
    std::vector<double> layer_depths;  // from the front face, for the penetration plot
    for (double z : layers) layer_depths.push_back(face_z_ - p.missile.standoff_m - z);
    // The slab's mass (SPEC 6), DEs fixed or free, from the masses the DEs were given.
    double concrete_mass = 0.0, rebar_mass = 0.0;
    for (std::size_t k = 0; k < P.size(); ++k) (P.material[k] == Material::Steel ? rebar_mass : concrete_mass) += P.mass[k];
    j["slab_mass_kg"] = concrete_mass + rebar_mass;
    j["damping_by_region_j"] = {{"missile_zone", sim_.energy.damping_by_region[kMissileRegion]},
                                {"border_zone", sim_.energy.damping_by_region[kBorderRegion]},
                                {"free_span", sim_.energy.damping_by_region[kSpanRegion]},
                                {"fixed", sim_.energy.damping_by_region[kFixedRegion]}};
    j["slab"] = {{"size_m", p.slab.size_m},
                 {"thickness_m", thickness_},
                 {"n_concrete_des", model_.n_concrete},
                 {"n_rebar_des", model_.n_rebar},
                 {"n_fixed_des", std::count(model_.fixed.begin(), model_.fixed.end(), 1)},
                 {"concrete_removed_for_rebar", model_.removed_for_rebar},
                 {"concrete_solid_fraction", model_.concrete_solid_fraction},
                 {"concrete_de_density_kg_m3", concrete_density_},
                 {"rebar_de_density_kg_m3", rebar_density_},
                 {"concrete_volume_m3", model_.concrete_volume},
                 {"rebar_volume_m3", model_.rebar_volume},
                 {"concrete_mass_kg", concrete_mass},
                 {"rebar_mass_kg", rebar_mass},
                 {"max_concrete_steel_overlap_ratio", model_.max_overlap_ratio},
                 {"reinforcement_pct_each_way_each_face", reinforcement},
                 {"rebar_layer_depths_m", layer_depths},
                 {"rebar_cover_m", p.rebar.enabled ? p.rebar.cover_m : 0.0}};

    // The design formulae for this missile and slab (SPEC 8), with f_c = 40 MPa,
    // the calibration target of the concrete.
    LiChenInput lc;
    lc.mass_kg = m.mass;
    lc.velocity_m_s = p.missile.velocity_m_s;
    lc.diameter_m = 2.0 * m.radius;
    lc.density_kg_m3 = p.concrete.density_kg_m3;
    lc.nose = p.missile.nose;
    const LiChenResult li = li_chen_penetration(lc);
    FullardInput fu;
    fu.mass_kg = m.mass;
    fu.diameter_m = 2.0 * m.radius;
    fu.thickness_m = thickness_;
    fu.density_kg_m3 = p.concrete.density_kg_m3;
    fu.reinforcement_pct = reinforcement;
    j["formulae"] = {{"fc_pa", lc.fc_pa},
                     {"li_chen_x_m", li.x_m},
                     {"li_chen_x_over_d", li.x_over_d},
                     {"li_chen_branch", li.branch},
                     {"li_chen_seed_eq13_x_m", li.seed_eq13_x_m},
                     {"fullard_ballistic_limit_m_s", fullard_ballistic_limit_m_s(fu)},
                     {"reinforcement_pct", reinforcement}};
  }

  Simulation sim_;
  SlabModel model_;
  Vec3 tip0_ = Vec3::Zero();
  Vec3 direction_ = -Vec3::UnitZ();
  double concrete_density_ = 0.0;  // kg/m^3, of the concrete DEs
  double rebar_density_ = 0.0;     // kg/m^3, of the rebar DEs
  double face_z_ = 0.0, rear_z_ = 0.0, thickness_ = 0.0, missile_length_ = 0.0;
  double rest_since_ = -1.0;  // s, time since which the missile has been at rest (< 0: moving)
  double max_penetration_ = 0.0, time_of_max_penetration_ = 0.0;
  std::size_t next_section_ = 0;  // the next of kSectionTimes to write
  LinkMaxima maxima_;
};

}  // namespace

std::unique_ptr<PreparedRun> prepare_impact(const Scenario& scenario) { return std::make_unique<ImpactRun>(scenario); }

}  // namespace demcrete
