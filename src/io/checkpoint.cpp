// The checkpoint file (docs/reliability.md has the layout). One list of fields,
// CheckpointAccess::visit, is walked by the writer and by the reader alike, so the
// two cannot disagree on a name, a type or the order the checksum runs over.
#include "io/checkpoint.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <tuple>
#include <type_traits>

#include <fmt/format.h>

#include "core/comm.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_hdf5.hpp"

#ifndef DEMCRETE_VERSION
#define DEMCRETE_VERSION "unknown"
#endif

namespace demcrete {

const char* demcrete_version() { return DEMCRETE_VERSION; }

std::string checkpoint_name(std::int64_t index) { return "checkpoint-" + std::to_string(index % 2) + ".h5"; }

namespace {

namespace fs = std::filesystem;

constexpr const char* kFormatName = "demcrete checkpoint";
constexpr const char* kPieceFormatName = "demcrete checkpoint piece";

using namespace checkpoint_hdf5;

// The rows of a store a piece of the file covers. Writing: [begin, end) (end
// npos: to the store's end). Reading: the rows read are put from `begin` on, the
// store cut or grown to begin + the rows read (a piece after the earlier ones).
struct Rows {
  std::size_t begin = 0, end = std::string::npos;
  template <class V>
  std::size_t end_in(const V& v) const {
    return std::min(end, v.size());
  }
};

// An array of a store as it is, over `rows`.
template <class Io, class Vector>
void rows_of(Io& io, const std::string& name, Vector& v, Rows rows) {
  if constexpr (Io::writing) {
    const std::size_t end = std::max(rows.begin, rows.end_in(v));
    io.values(name, v.data() + std::min(rows.begin, v.size()), end - rows.begin);
  } else {
    v.resize(rows.begin);
    io.append(name, v);
  }
}

// One column of a struct array (the packed LinkHistory, walls, bodies, their
// contacts), over `rows`: copied field by field through get/set.
template <class T, class Io, class Objects, class Get, class Set>
void column(Io& io, const std::string& name, Objects& objects, Get get, Set set, Rows rows = {}) {
  std::vector<T> v;
  if constexpr (Io::writing) {
    const std::size_t end = std::max(rows.begin, rows.end_in(objects));
    v.reserve(end - rows.begin);
    for (std::size_t k = rows.begin; k < end; ++k) v.push_back(static_cast<T>(get(objects[k])));
  }
  io.values(name, v);
  if constexpr (!Io::writing) {
    objects.resize(rows.begin + v.size());
    for (std::size_t k = 0; k < v.size(); ++k) set(objects[rows.begin + k], v[k]);
  }
}

// The same for a field stored as it is. A plain field is copied by its bytes:
// a field of the packed LinkHistory may sit at an address its type does not
// align, which a typed load through a pointer to member would assume. Class
// fields (the Vec3 of walls and bodies, in structs that are not packed) are
// assigned.
template <class T, class Io, class Objects, class Struct, class Field>
void column(Io& io, const std::string& name, Objects& objects, Field Struct::*field, Rows rows = {}) {
  column<T>(
      io, name, objects,
      [field](const Struct& o) {
        if constexpr (std::is_trivially_copyable_v<Field>) {
          Field value;
          std::memcpy(&value, &(o.*field), sizeof value);
          return value;
        } else {
          return o.*field;
        }
      },
      [field](Struct& o, const T& v) {
        const Field value = static_cast<Field>(v);
        if constexpr (std::is_trivially_copyable_v<Field>) {
          std::memcpy(&(o.*field), &value, sizeof value);
        } else {
          o.*field = value;
        }
      },
      rows);
}

// The list of a checkpoint's pieces, in its main file.
template <class Io, class Pieces>
void piece_list(Io& io, Pieces& pieces) {
  std::string files;
  std::vector<std::int64_t> des, interactions;
  std::vector<std::uint64_t> checksums;
  if constexpr (Io::writing) {
    for (const CheckpointPiece& p : pieces) {
      files += p.file + "\n";
      des.push_back(p.des);
      interactions.push_back(p.interactions);
      checksums.push_back(p.checksum);
    }
  }
  io.text("pieces/files", files);  // one name a line
  io.values("pieces/des", des);
  io.values("pieces/interactions", interactions);
  io.values("pieces/checksums", checksums);
  if constexpr (!Io::writing) {
    pieces.clear();
    std::size_t start = 0;
    for (std::size_t k = 0; k < des.size(); ++k) {
      const std::size_t end = files.find('\n', start);
      if (end == std::string::npos) io.fail("damaged: pieces/files has fewer names than pieces/des");
      const std::string file = files.substr(start, end - start);
      // A name in the folder, never a path elsewhere.
      if (file.empty() || file.find('/') != std::string::npos || file.find("..") != std::string::npos || des[k] < 0 ||
          interactions[k] < 0)
        io.fail("damaged: pieces lists \"" + file + "\"");
      pieces.push_back({file, des[k], interactions[k], checksums[k]});
      start = end + 1;
    }
    if (pieces.empty()) io.fail("damaged: pieces lists no piece");
  }
}

template <class Io, class Ledger>
void ledger(Io& io, const std::string& g, Ledger& e) {
  io.scalar(g + "/damping", e.damping);
  io.scalar(g + "/friction", e.friction);
  io.scalar(g + "/plastic", e.plastic);
  io.scalar(g + "/rupture", e.rupture);
  io.scalar(g + "/boundary_work", e.boundary_work);
  io.scalar(g + "/gravity_work", e.gravity_work);
  std::vector<double> regions(e.damping_by_region.begin(), e.damping_by_region.end());
  io.values(g + "/damping_by_region", regions);
  if constexpr (!Io::writing) {
    if (regions.size() != e.damping_by_region.size()) io.fail("damaged: " + g + "/damping_by_region");
    std::copy(regions.begin(), regions.end(), e.damping_by_region.begin());
  }
}

template <class Io, class Entries>
void pvd(Io& io, const std::string& g, Entries& entries) {
  std::vector<double> times;
  std::vector<std::int32_t> parts;
  std::string files;
  if constexpr (Io::writing) {
    for (const PvdEntry& e : entries) {
      times.push_back(e.time);
      parts.push_back(e.part);
      files += e.file + "\n";
    }
  }
  io.values(g + "/time", times);
  io.values(g + "/part", parts);
  io.text(g + "/files", files);  // one name a line
  if constexpr (!Io::writing) {
    entries.clear();
    std::size_t start = 0;
    for (std::size_t k = 0; k < times.size(); ++k) {
      const std::size_t end = files.find('\n', start);
      if (end == std::string::npos) io.fail("damaged: " + g + "/files has fewer names than times");
      entries.push_back({times[k], files.substr(start, end - start), parts[k]});
      start = end + 1;
    }
  }
}

template <class Io, class Record>
void visit_record(Io& io, Record& r) {
  io.text("run/scenario_text", r.source.text);
  io.text("run/scenario_file", r.source.file);
  io.text("run/scenario_directory", r.source.directory);
  io.text("run/scenario_default_name", r.source.default_name);
  std::string sets = nlohmann::json(r.source.sets).dump();
  io.text("run/scenario_sets_json", sets);
  if constexpr (!Io::writing) {
    const nlohmann::json j = nlohmann::json::parse(sets, nullptr, false);
    if (!j.is_array()) io.fail("damaged: run/scenario_sets_json");
    r.source.sets.clear();
    for (const auto& s : j) r.source.sets.push_back(s.is_string() ? s.get<std::string>() : std::string());
  }
  io.scalar("run/loop_first_step", r.loop_first_step);
  io.scalar("run/series_rows", r.series_rows);
  io.scalar("run/series_bytes", r.series_bytes);
  io.scalar("run/checkpoints_written", r.checkpoints_written);
  io.scalar("run/max_abs_balance_error", r.max_abs_balance_error);
  io.scalar("run/final_balance_error", r.final_balance_error);
  pvd(io, "run/pvd_particles", r.particle_snapshots);
  pvd(io, "run/pvd_links", r.link_snapshots);
  pvd(io, "run/pvd_bodies", r.body_snapshots);
  std::string names;
  if constexpr (Io::writing)
    for (const auto& [name, values] : r.scenario_state) names += name + "\n";
  io.text("scenario_state/names", names);  // one name a line
  std::size_t start = 0;
  for (std::size_t end; (end = names.find('\n', start)) != std::string::npos; start = end + 1) {
    const std::string name = names.substr(start, end - start);
    if constexpr (Io::writing) io.values("scenario_state/values/" + name, r.scenario_state.at(name));
    else io.values("scenario_state/values/" + name, r.scenario_state[name]);
  }
}

}  // namespace

// Friend of Simulation: the state the step reads, its private part included.
struct CheckpointAccess {
  // The whole state, or, when the file lists pieces (`pieces` not null: written
  // from it, or read into it), all but the DEs and the interactions, which the
  // pieces hold.
  template <class Io, class Sim, class Pieces>
  static void visit(Io& io, Sim& sim, Pieces* pieces) {
    if (pieces) {
      piece_list(io, *pieces);
    } else {
      visit_des(io, sim, Rows{});
      visit_interactions(io, sim, Rows{});
    }

    auto& W = sim.walls;
    column<Vec3>(io, "walls/point", W, &Wall::point);
    column<Vec3>(io, "walls/normal", W, &Wall::normal);
    column<Vec3>(io, "walls/velocity", W, &Wall::velocity);
    column<double>(io, "walls/tan_friction", W, &Wall::tan_friction);
    column<Vec3>(io, "walls/force", W, &Wall::force);
    io.values("walls/point_at_build", sim.wall_point_at_build_);

    auto& B = sim.bodies;
    using Body = RigidBody;
    column<double>(io, "bodies/mass", B, &Body::mass);
    column<Vec3>(io, "bodies/inertia_body", B, &Body::inertia_body);
    column<Vec3>(io, "bodies/position", B, &Body::position);
    column<Vec3>(io, "bodies/velocity", B, &Body::velocity);
    column<Vec3>(io, "bodies/angular_velocity", B, &Body::angular_velocity);
    using Quat = std::array<double, 4>;  // w, x, y, z
    column<Quat>(io, "bodies/orientation_wxyz", B,
                 [](const Body& b) { return Quat{b.orientation.w(), b.orientation.x(), b.orientation.y(), b.orientation.z()}; },
                 [](Body& b, const Quat& q) { b.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]); });
    column<Vec3>(io, "bodies/force", B, &Body::force);
    column<Vec3>(io, "bodies/torque", B, &Body::torque);
    column<std::uint8_t>(io, "bodies/fixed", B, [](const Body& b) { return b.fixed; },
                         [](Body& b, std::uint8_t v) { b.fixed = v != 0; });
    column<std::uint8_t>(io, "bodies/nose", B, [](const Body& b) { return static_cast<std::uint8_t>(b.nose); },
                         [](Body& b, std::uint8_t v) { b.nose = static_cast<NoseShape>(v); });
    column<double>(io, "bodies/radius", B, &Body::radius);
    column<double>(io, "bodies/tail_z", B, &Body::tail_z);
    column<double>(io, "bodies/nose_base_z", B, &Body::nose_base_z);
    column<double>(io, "bodies/tan_friction", B, &Body::tan_friction);
    io.values("bodies_at_build/position", sim.body_position_at_build_);
    io.values("bodies_at_build/rotation_since_build", sim.body_rotation_since_build_);

    auto& C = sim.body_contacts;
    using Contact = BodyContact;
    column<std::uint32_t>(io, "body_contacts/body", C, &Contact::body);
    column<std::uint32_t>(io, "body_contacts/particle", C, &Contact::particle);
    column<Vec3>(io, "body_contacts/shear", C, &Contact::shear);
    column<Vec3>(io, "body_contacts/force_on_particle", C, &Contact::force_on_particle);
    column<Vec3>(io, "body_contacts/torque_on_particle", C, &Contact::torque_on_particle);
    column<Vec3>(io, "body_contacts/contact_point", C, &Contact::contact_point);
    column<double>(io, "body_contacts/normal_force", C, &Contact::normal_force);
    column<double>(io, "body_contacts/dissipated", C, &Contact::dissipated);
    column<double>(io, "body_contacts/plastic", C, &Contact::plastic);
    column<double>(io, "body_contacts/stored", C, &Contact::stored);
    column<double>(io, "body_contacts/overlap", C, &Contact::overlap);
    column<double>(io, "body_contacts/max_closure", C, &Contact::max_closure);
    column<std::uint8_t>(io, "body_contacts/state", C, [](const Contact& c) { return static_cast<std::uint8_t>(c.state); },
                         [](Contact& c, std::uint8_t v) { c.state = static_cast<LinkState>(v); });

    io.scalar("simulation/dt", sim.dt);
    io.scalar("simulation/dt_critical", sim.dt_critical);
    io.scalar("simulation/time", sim.time);
    io.scalar("simulation/step_count", sim.step_count);
    io.scalar("simulation/rebuild_count", sim.rebuild_count);
    io.scalar("simulation/body_rebuild_count", sim.body_rebuild_count);
    io.scalar("simulation/skin", sim.skin_);
    io.scalar("simulation/tan_friction", sim.tan_friction_);
    io.scalar("simulation/max_displacement", sim.max_displacement_);
    io.scalar("simulation/max_displacement_bodies", sim.max_displacement_bodies_);
    io.scalar("simulation/kinetic", sim.kinetic_);
    io.scalar("simulation/elastic", sim.elastic_);
    io.scalar("simulation/initial_energy", sim.initial_energy_);
    std::int64_t initial_links = static_cast<std::int64_t>(sim.initial_links_);
    std::uint8_t first_evaluation = sim.first_evaluation_, rebuild_requested = sim.rebuild_requested_;
    io.scalar("simulation/initial_links", initial_links);
    io.scalar("simulation/first_evaluation", first_evaluation);
    io.scalar("simulation/rebuild_requested", rebuild_requested);
    if constexpr (!Io::writing) {
      sim.initial_links_ = static_cast<std::size_t>(initial_links);
      sim.first_evaluation_ = first_evaluation != 0;
      sim.rebuild_requested_ = rebuild_requested != 0;
    }
    ledger(io, "energy", sim.energy);
    ledger(io, "energy_half_step_ahead", sim.half_step_ahead_);
  }

  // The DEs over `rows` (a checkpoint file holds them all, a piece a rank's own),
  // with their damping regions (none: all in region 0).
  template <class Io, class Sim>
  static void visit_des(Io& io, Sim& sim, Rows rows) {
    auto& P = sim.particles;
    rows_of(io, "particles/position", P.position, rows);
    rows_of(io, "particles/velocity", P.velocity, rows);
    rows_of(io, "particles/angular_velocity", P.angular_velocity, rows);
    rows_of(io, "particles/force", P.force, rows);
    rows_of(io, "particles/torque", P.torque, rows);
    rows_of(io, "particles/radius", P.radius, rows);
    rows_of(io, "particles/mass", P.mass, rows);
    column<std::uint8_t>(
        io, "particles/material", P.material, [](Material m) { return static_cast<std::uint8_t>(m); },
        [](Material& m, std::uint8_t v) { m = static_cast<Material>(v); }, rows);
    rows_of(io, "particles/fixed", P.fixed, rows);
    if constexpr (Io::writing) {
      rows_of(io, "damping_region/region", sim.damping_region, sim.damping_region.empty() ? Rows{0, 0} : rows);
    } else {
      std::vector<std::uint8_t> region;
      io.values("damping_region/region", region);
      if (rows.begin == 0) sim.damping_region.clear();
      if (!region.empty()) {
        if (sim.damping_region.size() != rows.begin) io.fail("damaged: damping_region/region of some DEs only");
        sim.damping_region.insert(sim.damping_region.end(), region.begin(), region.end());
      }
    }
  }

  // The interactions over `rows` (a checkpoint file holds them all, a piece a
  // rank's own), and their wake levels (all awake when the step has none yet).
  template <class Io, class Sim>
  static void visit_interactions(Io& io, Sim& sim, Rows rows) {
    auto& S = sim.interactions;
    rows_of(io, "interactions/first", S.first, rows);
    rows_of(io, "interactions/second", S.second, rows);
    // LinkHistory is packed: copied field by field.
    column<double>(io, "interactions/d_init", S.history, &LinkHistory::d_init, rows);
    column<double>(io, "interactions/max_closure", S.history, &LinkHistory::max_closure, rows);
    column<double>(io, "interactions/max_opening", S.history, &LinkHistory::max_opening, rows);
    column<std::uint8_t>(
        io, "interactions/state", S.history, [](const LinkHistory& h) { return static_cast<std::uint8_t>(h.state); },
        [](LinkHistory& h, std::uint8_t v) { h.state = static_cast<LinkState>(v); }, rows);
    column<std::uint8_t>(io, "interactions/flags", S.history, &LinkHistory::flags, rows);
    column<std::uint8_t>(
        io, "interactions/kind", S.history, [](const LinkHistory& h) { return static_cast<std::uint8_t>(h.kind); },
        [](LinkHistory& h, std::uint8_t v) { h.kind = static_cast<InteractionKind>(v); }, rows);
    rows_of(io, "interactions/shear_force", S.shear_force, rows);
    rows_of(io, "interactions/moment", S.moment, rows);
    rows_of(io, "interactions/normal_force", S.normal_force, rows);
    if constexpr (Io::writing) {
      if (sim.apart_wake_.size() == S.size()) {
        rows_of(io, "apart_wake/level", sim.apart_wake_, rows);
      } else {
        const std::vector<std::uint8_t> awake(rows.end_in(S.first) - rows.begin, 0);
        io.values("apart_wake/level", awake);
      }
    } else {
      rows_of(io, "apart_wake/level", sim.apart_wake_, rows);
    }
  }

  // The first shares of the n DEs the pieces hold, for a read by share (whole
  // blocks of about as many DEs each): this rank's [begin, end).
  static std::pair<std::size_t, std::size_t> first_share(Simulation& sim, std::size_t n) {
    sim.start_shares(n);
    return {sim.rank_begin(), sim.rank_end()};
  }

  // The interactions read from `from` on kept if their `first` is in [lo, hi).
  static void keep_interactions(Simulation& sim, std::size_t from, std::size_t lo, std::size_t hi) {
    auto& S = sim.interactions;
    const std::size_t n = S.size();
    std::vector<std::uint8_t> kept(n - from);
    for (std::size_t k = from; k < n; ++k) kept[k - from] = S.first[k] >= lo && S.first[k] < hi;
    const auto compact = [&](auto& v) {
      std::size_t out = from;
      for (std::size_t k = from; k < v.size(); ++k)
        if (kept[k - from]) v[out++] = v[k];
      v.resize(out);
    };
    S.for_each_array(compact);
    compact(sim.apart_wake_);
  }

  // After a read by share: the shares set from the interactions every rank kept,
  // as at a build (core/decomposition.cpp), every rank at once.
  static void share_out(Simulation& sim) {
    sim.fresh_.assign(sim.particles.size(), 1);  // (every DE read: up to date on every rank)
    sim.ranks_assigned_at_ = -1;
    sim.assign_ranks();
    release_freed_memory();  // the pieces read, the set-up's store replaced
  }

  // After reading: what the step derives from the state (the per-DE index of
  // the interactions), as the last neighbour build left it.
  static void finish_read(Simulation& sim, bool by_share) {
    if (!by_share) sim.forget_shares();  // (those the set-up assigned: every rank holds the whole state)
    const std::size_t n = sim.particles.size();
    sim.interactions.build_adjacency(n, Simulation::force_block_size(n));
    sim.pair_buffer_.clear();
    sim.force_block_seconds_.clear();
    sim.gather_block_seconds_.clear();
    sim.initialised_ = true;
  }
};

std::string checkpoint_piece_name(std::int64_t index, std::int64_t step, int rank, int ranks) {
  return fmt::format("checkpoint-{}.step-{}.rank-{}-of-{}.h5", index % 2, step, rank, ranks);
}

CheckpointPiece write_checkpoint_piece(const std::string& path, const Simulation& sim,
                                       std::pair<std::size_t, std::size_t> des,
                                       std::pair<std::size_t, std::size_t> interactions, int rank, int ranks) {
  silence_hdf5();
  CheckpointPiece piece{fs::path(path).filename().string(), static_cast<std::int64_t>(des.second - des.first),
                        static_cast<std::int64_t>(interactions.second - interactions.first), 0};
  write_file_atomically(path, [&](const std::string& temporary) {
    Writer w(temporary);
    w.header_text("format", kPieceFormatName);
    w.header_scalar("format_version", kCheckpointPiecesFormat);
    w.header_text("demcrete_version", demcrete_version());
    w.scalar("piece/step_count", sim.step_count);
    w.scalar("piece/rank", static_cast<std::int64_t>(rank));
    w.scalar("piece/ranks", static_cast<std::int64_t>(ranks));
    CheckpointAccess::visit_des(w, sim, Rows{des.first, des.second});
    CheckpointAccess::visit_interactions(w, sim, Rows{interactions.first, interactions.second});
    piece.checksum = w.checksum.hash;
    w.header_scalar("checksum_fnv1a64", piece.checksum);
    w.close();
  }, Durability::Synced);
  return piece;
}

void write_checkpoint(const std::string& path, const Simulation& sim, const RunRecord& record,
                      const std::vector<CheckpointPiece>& pieces) {
  silence_hdf5();
  write_file_atomically(path, [&](const std::string& temporary) {
    {
      Writer w(temporary);
      w.header_text("format", kFormatName);
      w.header_scalar("format_version", pieces.empty() ? kCheckpointFormat : kCheckpointPiecesFormat);
      w.header_text("demcrete_version", demcrete_version());
      CheckpointAccess::visit(w, sim, pieces.empty() ? nullptr : &pieces);
      visit_record(w, record);
      w.header_scalar("checksum_fnv1a64", w.checksum.hash);
      w.close();
    }
  }, Durability::Synced);
}

namespace {

// The header every file of a checkpoint carries: its format, the version that
// wrote it, its checksum (returned).
std::uint64_t check_header(Reader& r, const char* format_name, std::int64_t& format) {
  if (r.header_text("format") != format_name)
    r.fail(std::string("not a ") + format_name + " (no format attribute \"" + format_name + "\")");
  if (!r.header_scalar("format_version", format) ||
      (format != kCheckpointFormat && format != kCheckpointPiecesFormat))
    r.fail("checkpoint format " + std::to_string(format) + ", this demcrete reads formats " +
           std::to_string(kCheckpointFormat) + " and " + std::to_string(kCheckpointPiecesFormat));
  const std::string version = r.header_text("demcrete_version");
  if (version != demcrete_version())
    r.fail("written by demcrete " + version + ", this is demcrete " + demcrete_version() +
           "; restart it with the version that wrote it");
  std::uint64_t checksum = 0;
  if (!r.header_scalar("checksum_fnv1a64", checksum)) r.fail("damaged: no checksum attribute");
  return checksum;
}

}  // namespace

void read_checkpoint(const std::string& path, Simulation& sim, RunRecord& record, KeptInteractions kept) {
  Reader r(path);
  std::int64_t format = 0;
  const std::uint64_t checksum = check_header(r, kFormatName, format);
  std::vector<CheckpointPiece> pieces;
  CheckpointAccess::visit(r, sim, format == kCheckpointPiecesFormat ? &pieces : nullptr);
  visit_record(r, record);
  if (r.checksum.hash != checksum) r.fail("damaged: the checksum of its data does not match the one it records");
  const bool by_share = kept == KeptInteractions::ByShare && !pieces.empty() && comm::ranks() > 1;
  if (!pieces.empty()) {
    // The DEs and the interactions, piece after piece in rank order, each the one this file lists.
    const fs::path folder = fs::path(path).parent_path();
    std::size_t des = 0, interactions = 0;  // read so far (the interactions: kept so far)
    std::size_t all_des = 0, interactions_read = 0;
    for (const CheckpointPiece& listed : pieces) all_des += static_cast<std::size_t>(std::max<std::int64_t>(0, listed.des));
    // The interactions kept: those whose `first` is in [keep_lo, keep_hi).
    std::size_t keep_lo = 0, keep_hi = SIZE_MAX;
    if (kept == KeptInteractions::None) keep_hi = 0;
    if (by_share) std::tie(keep_lo, keep_hi) = CheckpointAccess::first_share(sim, all_des);
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const CheckpointPiece& listed = pieces[k];
      const std::string file = (folder / listed.file).string();
      std::error_code ec;
      if (!fs::exists(file, ec)) r.fail("its piece " + listed.file + " is missing from the folder");
      Reader p(file);
      std::int64_t piece_format = 0;
      if (check_header(p, kPieceFormatName, piece_format) != listed.checksum)
        p.fail("not the piece " + fs::path(path).filename().string() + " lists (another checksum)");
      if (piece_format != kCheckpointPiecesFormat) p.fail("damaged: a piece of format " + std::to_string(piece_format));
      std::int64_t step = -1, rank = -1, ranks = -1;
      p.scalar("piece/step_count", step);
      p.scalar("piece/rank", rank);
      p.scalar("piece/ranks", ranks);
      if (step != sim.step_count || rank != static_cast<std::int64_t>(k) ||
          ranks != static_cast<std::int64_t>(pieces.size()))
        p.fail("damaged: it is piece " + std::to_string(rank) + " of " + std::to_string(ranks) + " at step " +
               std::to_string(step) + ", not the piece " + std::to_string(k) + " of " + std::to_string(pieces.size()) +
               " at step " + std::to_string(sim.step_count) + " that its checkpoint lists");
      CheckpointAccess::visit_des(p, sim, Rows{des});
      CheckpointAccess::visit_interactions(p, sim, Rows{interactions});
      if (p.checksum.hash != listed.checksum)
        p.fail("damaged: the checksum of its data does not match the one it records");
      const std::size_t piece_des = sim.particles.size() - des;
      const std::size_t piece_interactions = sim.interactions.size() - interactions;
      if (static_cast<std::int64_t>(piece_des) != listed.des ||
          static_cast<std::int64_t>(piece_interactions) != listed.interactions)
        p.fail("damaged: it holds " + std::to_string(piece_des) + " DEs and " + std::to_string(piece_interactions) +
               " interactions, its checkpoint lists " + std::to_string(listed.des) + " and " +
               std::to_string(listed.interactions));
      // Every interaction read checked, the kept ones and the others.
      const InteractionStore& S = sim.interactions;
      for (std::size_t q = interactions; q < S.size(); ++q)
        if (S.first[q] >= S.second[q] || S.second[q] >= all_des)
          p.fail("damaged: interaction " + std::to_string(interactions_read + q - interactions) +
                 " names DEs out of order or range");
      interactions_read += piece_interactions;
      if (keep_lo > 0 || keep_hi < SIZE_MAX) CheckpointAccess::keep_interactions(sim, interactions, keep_lo, keep_hi);
      des = sim.particles.size();
      interactions = sim.interactions.size();
    }
  }
  const std::size_t n = sim.particles.size();
  if (!sim.damping_region.empty() && sim.damping_region.size() != n)
    r.fail("damaged: damping_region/region has " + std::to_string(sim.damping_region.size()) + " rows for " +
           std::to_string(n) + " DEs");
  for (std::size_t k = 0; k < sim.interactions.size(); ++k)
    if (sim.interactions.first[k] >= sim.interactions.second[k] || sim.interactions.second[k] >= n)
      r.fail("damaged: interaction " + std::to_string(k) + " names DEs out of order or range");
  CheckpointAccess::finish_read(sim, by_share);
  if (by_share) CheckpointAccess::share_out(sim);
  record.step_count = sim.step_count;
  record.time = sim.time;
}

void remove_stale_checkpoint_pieces(const std::string& folder, std::int64_t index,
                                    const std::vector<CheckpointPiece>& keep) {
  const std::string prefix = "checkpoint-" + std::to_string(index % 2) + ".step-";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || entry.path().extension() != ".h5") continue;
    if (std::none_of(keep.begin(), keep.end(), [&](const CheckpointPiece& p) { return p.file == name; }))
      fs::remove(entry.path(), ec);  // (one left behind is only a file nothing reads)
  }
}

void remove_unlisted_checkpoint_pieces(const std::string& folder) {
  for (int k = 0; k < 2; ++k) {
    const std::string main = (fs::path(folder) / checkpoint_name(k)).string();
    std::vector<CheckpointPiece> listed;
    std::error_code ec;
    if (fs::exists(main, ec)) {
      try {
        Reader r(main);
        std::int64_t format = 0;
        if (!r.header_scalar("format_version", format)) continue;
        if (format == kCheckpointPiecesFormat) {
          std::string files;
          r.text("pieces/files", files);
          for (std::size_t start = 0, end; (end = files.find('\n', start)) != std::string::npos; start = end + 1)
            listed.push_back({files.substr(start, end - start), 0, 0, 0});
        }
      } catch (const CheckpointError&) {
        continue;  // (a main file it cannot read: nothing of its checkpoint is removed)
      }
    }
    remove_stale_checkpoint_pieces(folder, k, listed);
  }
}

RunRecord inspect_checkpoint(const std::string& path) {
  Simulation scratch;
  RunRecord record;
  read_checkpoint(path, scratch, record, KeptInteractions::None);
  return record;
}

std::string latest_checkpoint(const std::string& path, RunRecord* record) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    RunRecord r = inspect_checkpoint(path);
    if (record) *record = std::move(r);
    return path;
  }
  if (!fs::is_directory(path, ec)) throw CheckpointError(path, "no such run folder or checkpoint file");
  std::string best;
  std::int64_t best_step = -1;
  for (int k = 0; k < 2; ++k) {
    const std::string file = (fs::path(path) / checkpoint_name(k)).string();
    if (!fs::exists(file, ec)) continue;
    RunRecord r = inspect_checkpoint(file);
    if (r.step_count > best_step) {
      best_step = r.step_count;
      best = file;
      if (record) *record = std::move(r);
    }
  }
  if (best.empty()) throw CheckpointError(path, "no checkpoint-0.h5 or checkpoint-1.h5 in this folder: nothing to restart from");
  return best;
}

}  // namespace demcrete
