// A checkpoint holds everything the step reads (docs/reliability.md): a
// simulation rebuilt from its input and read back from a checkpoint steps on to
// the same bits as the one that wrote it, links, contacts, a wall and the
// missile with its compacting contacts included.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "build/lattice.hpp"
#include "io/checkpoint.hpp"
#include "test_helpers.hpp"

namespace demcrete {
namespace {

// A bonded block on a frictional floor, hit by a flat missile, with gravity,
// damping and damping regions.
Simulation impact_on_block() {
  Simulation sim = test::empty_simulation();
  sim.params.simulation.cohesive = true;
  sim.params.simulation.damping = 0.05;
  sim.params.simulation.gravity = Vec3(0.0, 0.0, -9.81);
  sim.params.missile.contact_hardening = true;
  const double r = 0.005;
  for (const Vec3& x : fcc_block({0.05, 0.05, 0.04}, r)) sim.particles.add(x, r, 2400.0, Material::Concrete, false);
  double top = 0.0;
  for (const Vec3& x : sim.particles.position) top = std::max(top, x.z() + r);
  sim.walls.push_back(test::plane(Vec3::Zero(), Vec3::UnitZ(), 20.0));
  MissileParams mp;
  mp.mass_kg = 0.5;
  mp.diameter_m = 0.03;
  mp.friction_deg = 20.0;
  RigidBody missile = make_missile(mp);
  missile.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Vec3::UnitX()));
  missile.position = Vec3(0.025, 0.025, top + 0.0005 + missile.nose_base_z);
  missile.velocity = Vec3(0.0, 0.0, -80.0);
  missile.angular_velocity = Vec3(5.0, 0.0, 0.0);
  sim.bodies.push_back(missile);
  sim.damping_region.resize(sim.particles.size());
  for (std::size_t k = 0; k < sim.damping_region.size(); ++k) sim.damping_region[k] = k % 4;
  sim.initialise();
  return sim;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
// Field by field: LinkHistory has a padding byte, whose content is not state.
bool same_bits(const std::vector<LinkHistory>& a, const std::vector<LinkHistory>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!same_bits(a[k].d_init, b[k].d_init) || !same_bits(a[k].max_closure, b[k].max_closure) ||
        !same_bits(a[k].max_opening, b[k].max_opening) || a[k].state != b[k].state || a[k].flags != b[k].flags ||
        a[k].kind != b[k].kind)
      return false;
  return true;
}

std::string temporary_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()) + ".h5")).string();
}

// Both step on 400 steps to the same bits, and the run did something worth checking.
void expect_same_continuation(Simulation& a, Simulation& b) {
  for (int s = 0; s < 400; ++s) {
    a.step();
    b.step();
  }
  EXPECT_TRUE(same_bits(a.particles.position, b.particles.position));
  EXPECT_TRUE(same_bits(a.particles.velocity, b.particles.velocity));
  EXPECT_TRUE(same_bits(a.particles.angular_velocity, b.particles.angular_velocity));
  EXPECT_TRUE(same_bits(a.interactions.shear_force, b.interactions.shear_force));
  EXPECT_TRUE(same_bits(a.interactions.normal_force, b.interactions.normal_force));
  EXPECT_TRUE(same_bits(a.interactions.history, b.interactions.history));
  ASSERT_EQ(a.body_contacts.size(), b.body_contacts.size());
  for (std::size_t c = 0; c < a.body_contacts.size(); ++c) {
    EXPECT_TRUE(same_bits(a.body_contacts[c].max_closure, b.body_contacts[c].max_closure));
    EXPECT_TRUE(same_bits(a.body_contacts[c].normal_force, b.body_contacts[c].normal_force));
  }
  EXPECT_TRUE(same_bits(a.bodies[0].position.z(), b.bodies[0].position.z()));
  EXPECT_TRUE(same_bits(a.bodies[0].velocity.z(), b.bodies[0].velocity.z()));
  EXPECT_TRUE(same_bits(a.bodies[0].orientation.x(), b.bodies[0].orientation.x()));
  EXPECT_TRUE(same_bits(a.walls[0].force.z(), b.walls[0].force.z()));
  EXPECT_TRUE(same_bits(a.kinetic_energy(), b.kinetic_energy()));
  EXPECT_TRUE(same_bits(a.elastic_energy(), b.elastic_energy()));
  EXPECT_TRUE(same_bits(a.energy_snapshot().balance_error(), b.energy_snapshot().balance_error()));
  for (int r = 0; r < 4; ++r) EXPECT_TRUE(same_bits(a.energy.damping_by_region[r], b.energy.damping_by_region[r]));
  EXPECT_EQ(a.rebuild_count, b.rebuild_count);
  EXPECT_EQ(a.body_rebuild_count, b.body_rebuild_count);
  // The run did something worth checking: links broke or hardened, the missile slowed.
  EXPECT_LT(-a.bodies[0].velocity.z(), 80.0);
}

TEST(Checkpoint, ContinuesWithTheSameBits) {
  Simulation a = impact_on_block();
  for (int s = 0; s < 400; ++s) a.step();
  ASSERT_FALSE(a.body_contacts.empty());
  RunRecord record;
  record.source.text = "[simulation]\nsteps = 3\n";
  record.source.sets = {"simulation.name=x", "a.b=\"two\nlines\""};
  record.scenario_state["maximum"] = {1.0, 2.5};
  record.scenario_state["empty"] = {};
  record.particle_snapshots = {{0.0, "particles_00000000.vtu", 0}, {1e-4, "particles_00000400.vtu", 0}};
  record.series_rows = 41;
  const std::string path = temporary_file("demcrete-checkpoint");
  write_checkpoint(path, a, record);

  Simulation b = impact_on_block();  // rebuilt from the same input, at t = 0
  RunRecord back;
  read_checkpoint(path, b, back);
  std::filesystem::remove(path);
  EXPECT_EQ(back.source.text, record.source.text);
  EXPECT_EQ(back.source.sets, record.source.sets);
  EXPECT_EQ(back.scenario_state, record.scenario_state);
  ASSERT_EQ(back.particle_snapshots.size(), 2u);
  EXPECT_EQ(back.particle_snapshots[1].file, "particles_00000400.vtu");
  EXPECT_EQ(back.series_rows, 41);
  EXPECT_EQ(back.step_count, 400);

  expect_same_continuation(a, b);
}

// A checkpoint in pieces (format 2, as several MPI ranks write it): the DEs and
// the store in three pieces of uneven length, one empty, read back whole to the
// same bits.
TEST(Checkpoint, InPiecesContinuesWithTheSameBits) {
  Simulation a = impact_on_block();
  for (int s = 0; s < 400; ++s) a.step();
  const std::filesystem::path folder = temporary_file("demcrete-checkpoint-pieces");
  std::filesystem::create_directories(folder);
  const std::size_t n = a.particles.size(), m = a.interactions.size();
  const std::size_t de_cuts[4] = {0, n / 2, n / 2, n}, cuts[4] = {0, m / 3, m / 3, m};
  std::vector<CheckpointPiece> pieces;
  for (int r = 0; r < 3; ++r)
    pieces.push_back(write_checkpoint_piece((folder / checkpoint_piece_name(0, a.step_count, r, 3)).string(), a,
                                            {de_cuts[r], de_cuts[r + 1]}, {cuts[r], cuts[r + 1]}, r, 3));
  EXPECT_EQ(pieces[1].des, 0);
  EXPECT_EQ(pieces[1].interactions, 0);
  EXPECT_EQ(pieces[2].file, "checkpoint-0.step-400.rank-2-of-3.h5");
  RunRecord record;
  record.series_rows = 41;
  const std::string path = (folder / checkpoint_name(0)).string();
  write_checkpoint(path, a, record, pieces);

  // A run killed while writing the next checkpoint 0 has written its pieces (of
  // another step, so under other names) but not its main file: this one is whole.
  {
    Simulation later = impact_on_block();
    for (int s = 0; s < 410; ++s) later.step();
    const std::size_t later_m = later.interactions.size();
    for (std::size_t r = 0; r < 2; ++r)
      write_checkpoint_piece((folder / checkpoint_piece_name(0, later.step_count, int(r), 2)).string(), later,
                             {r * n / 2, (r + 1) * n / 2}, {r * later_m / 2, (r + 1) * later_m / 2}, int(r), 2);
  }
  Simulation b = impact_on_block();
  RunRecord back;
  read_checkpoint(path, b, back);
  EXPECT_EQ(back.series_rows, 41);
  EXPECT_EQ(back.step_count, 400);
  EXPECT_EQ(b.particles.size(), n);
  EXPECT_EQ(b.interactions.size(), m);
  EXPECT_EQ(b.damping_region, a.damping_region);
  expect_same_continuation(a, b);
  // A check (rank 0's of both checkpoints at a restart) reads every piece but keeps
  // no interaction; on one rank a read by share keeps them all.
  {
    Simulation checked = impact_on_block(), shared = impact_on_block();
    RunRecord r1, r2;
    read_checkpoint(path, checked, r1, KeptInteractions::None);
    EXPECT_EQ(r1.step_count, 400);
    EXPECT_EQ(checked.particles.size(), n);
    EXPECT_EQ(checked.interactions.size(), 0u);
    read_checkpoint(path, shared, r2, KeptInteractions::ByShare);
    EXPECT_EQ(shared.interactions.size(), m);
    EXPECT_EQ(inspect_checkpoint(path).step_count, 400);
  }

  // A piece of another checkpoint in its place, or none: refused, naming the file.
  Simulation c = impact_on_block();
  std::filesystem::copy_file(folder / pieces[0].file, folder / pieces[2].file,
                             std::filesystem::copy_options::overwrite_existing);
  try {
    read_checkpoint(path, c, back);
    FAIL() << "a piece that is not the one listed was read";
  } catch (const CheckpointError& e) {
    EXPECT_EQ(e.file(), (folder / pieces[2].file).string()) << e.formatted();
    EXPECT_NE(e.formatted().find("another checksum"), std::string::npos) << e.formatted();
  }
  std::filesystem::remove(folder / pieces[2].file);
  try {
    read_checkpoint(path, c, back);
    FAIL() << "a checkpoint without its piece was read";
  } catch (const CheckpointError& e) {
    EXPECT_EQ(e.formatted(), "error: " + path + ": its piece " + pieces[2].file + " is missing from the folder");
  }
  // Once checkpoint 0 is replaced, the pieces of the one it replaced (and those a
  // killed run left) go; the others stay.
  std::ofstream(folder / checkpoint_piece_name(0, 200, 0, 2)) << "old";
  std::ofstream(folder / checkpoint_piece_name(1, 300, 0, 2)) << "the other checkpoint's";
  remove_stale_checkpoint_pieces(folder.string(), 0, pieces);
  EXPECT_FALSE(std::filesystem::exists(folder / checkpoint_piece_name(0, 200, 0, 2)));
  EXPECT_FALSE(std::filesystem::exists(folder / checkpoint_piece_name(0, 410, 1, 2)));
  EXPECT_TRUE(std::filesystem::exists(folder / checkpoint_piece_name(1, 300, 0, 2)));
  EXPECT_TRUE(std::filesystem::exists(folder / pieces[0].file));
  // At a restart, in both K, those that no main file lists (here there is no
  // checkpoint 1); a kill may have left them after the main file was replaced.
  std::ofstream(folder / checkpoint_piece_name(0, 390, 0, 2)) << "the replaced checkpoint's";
  remove_unlisted_checkpoint_pieces(folder.string());
  EXPECT_FALSE(std::filesystem::exists(folder / checkpoint_piece_name(0, 390, 0, 2)));
  EXPECT_FALSE(std::filesystem::exists(folder / checkpoint_piece_name(1, 300, 0, 2)));
  EXPECT_TRUE(std::filesystem::exists(folder / pieces[0].file));
  EXPECT_TRUE(std::filesystem::exists(folder / pieces[1].file));
  std::filesystem::remove_all(folder);
}

TEST(Checkpoint, RefusesWhatIsNotOne) {
  const std::string path = temporary_file("demcrete-not-a-checkpoint");
  std::ofstream(path) << "x,y,z\n";
  Simulation sim;
  RunRecord record;
  try {
    read_checkpoint(path, sim, record);
    FAIL() << "a CSV file was read as a checkpoint";
  } catch (const CheckpointError& e) {
    EXPECT_EQ(e.formatted().rfind("error: " + path + ": ", 0), 0u) << e.formatted();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace demcrete
