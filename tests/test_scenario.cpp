// Scenario files and --set (SPEC 3.8, 7): defaults, every type, every rejection
// with its file, line and a message naming the key and what is expected.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/scenario.hpp"
#include "scenario/default_scenario.hpp"

namespace demcrete {
namespace {

namespace fs = std::filesystem;

class ScenarioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("demcrete_scenario_" + std::string(info->name()) + "_" + std::to_string(::getpid()) + "_" +
            std::to_string(counter++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `text` to dir_/name and returns the path.
  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }
  std::string write_block_csv(const std::string& name) {
    return write(name, "x,y,z,radius,vx,vy,vz,material,fixed\n0,0,0,0.01,0,0,0,concrete,0\n");
  }

  // A scenario that is valid apart from what `text` adds: an "impact" one needs no file.
  Scenario load(const std::string& text, const std::vector<std::string>& sets = {}) {
    return load_scenario_file(write("case.toml", text), sets);
  }

  fs::path dir_;
};

// Runs `action`, expects an InputError at file:line whose message holds every part.
void expect_input_error(const std::function<void()>& action, const std::string& file, long line,
                        const std::vector<std::string>& parts) {
  try {
    action();
    ADD_FAILURE() << "no InputError; expected one at " << file << ":" << line;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file) << e.formatted();
    EXPECT_EQ(e.line(), line) << e.formatted();
    for (const auto& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
        << "message lacks '" << part << "': " << e.formatted();
    EXPECT_EQ(e.formatted().find('\n'), std::string::npos) << "not one line: " << e.formatted();
  }
}

TEST_F(ScenarioTest, DefaultsAreThoseOfSpec38) {
  const Scenario s = load("[simulation]\ntype = \"impact\"\n");
  const Params& p = s.params;
  EXPECT_EQ(p.simulation.type, "impact");
  EXPECT_EQ(p.simulation.name, "case");  // the file's stem
  EXPECT_EQ(p.concrete.law, ConcreteLaw::Hardening);
  EXPECT_EQ(p.concrete.density_kg_m3, 2400.0);
  EXPECT_EQ(p.concrete.young_pa, 30e9);
  // C is not here: calibrated on the slab's concrete, not Table 1's 4 MPa (docs/model.md, Deviations).
  EXPECT_EQ(p.concrete.friction_deg, 30.0);
  EXPECT_EQ(p.concrete.softening, 5.0);
  EXPECT_EQ(p.concrete.tension_ratio, 0.1);
  EXPECT_EQ(p.concrete.zeta1, 10.0);
  EXPECT_EQ(p.concrete.zeta2, 0.4);
  EXPECT_TRUE(p.concrete.shear_breaks_link);
  EXPECT_EQ(p.steel.young_pa, 200e9);
  EXPECT_EQ(p.steel.yield_pa, 500e6);
  EXPECT_EQ(p.steel.rupture_strain, 0.10);
  EXPECT_EQ(p.steel.density_kg_m3, 7850.0);
  EXPECT_EQ(p.missile.mass_kg, 34.5);
  EXPECT_EQ(p.missile.diameter_m, 0.278);
  EXPECT_EQ(p.missile.velocity_m_s, 151.0);
  EXPECT_EQ(p.missile.nose, NoseShape::Flat);
  EXPECT_EQ(p.missile.friction_deg, 20.0);
  EXPECT_EQ(p.slab.size_m, (std::array<double, 3>{1.46, 1.46, 0.208}));
  EXPECT_EQ(p.slab.fixed_border_m, 0.10);
  EXPECT_EQ(p.packing.r_min_m, 0.005);
  EXPECT_EQ(p.packing.r_max_m, 0.02);
  EXPECT_EQ(p.link.r1_m, 0.01);
  EXPECT_EQ(p.link.r2_m, 0.01);
  EXPECT_TRUE(p.walls.empty());
  EXPECT_TRUE(p.particles.file.empty());
  EXPECT_EQ(s.file, (dir_ / "case.toml").string());
  EXPECT_EQ(s.directory, dir_.string());
}

TEST_F(ScenarioTest, ReadsEveryTypeOfValue) {
  const Scenario s = load(
      "[simulation]\n"
      "type = \"uniaxial\"\n"
      "name = \"cyl\"\n"
      "steps = 1e3\n"            // an integral float is an integer
      "damping = 0\n"            // an integer is a float
      "gravity = [0, 0.0, -9.81]\n"
      "cohesive = true\n"
      "seed = -7\n"
      "[concrete]\n"
      "law = \"brittle\"\n"
      "young_pa = 35e9\n"
      "interaction_range = 1\n"
      "[missile]\n"
      "nose = \"hemispherical\"\n"
      "[slab]\n"
      "size_m = [2, 3, 0.8]\n"
      "[[walls]]\n"
      "point_m = [0, 0, 1]\n"
      "normal = [0, 0, -2]\n"
      "velocity_m_s = [0, 0, -0.01]\n"
      "[[walls]]\n"
      "normal = [3, 4, 0]\n"
      "friction_deg = 10\n");
  const Params& p = s.params;
  EXPECT_EQ(p.simulation.type, "uniaxial");
  EXPECT_EQ(p.simulation.name, "cyl");
  EXPECT_EQ(p.simulation.steps, 1000);
  EXPECT_EQ(p.simulation.damping, 0.0);
  EXPECT_EQ(p.simulation.gravity, Vec3(0, 0, -9.81));
  EXPECT_TRUE(p.simulation.cohesive);
  EXPECT_EQ(p.simulation.seed, -7);
  EXPECT_EQ(p.concrete.law, ConcreteLaw::Brittle);
  EXPECT_EQ(p.concrete.young_pa, 35e9);
  EXPECT_EQ(p.concrete.interaction_range, 1.0);
  EXPECT_EQ(p.missile.nose, NoseShape::Hemispherical);
  EXPECT_EQ(p.slab.size_m, (std::array<double, 3>{2, 3, 0.8}));
  ASSERT_EQ(p.walls.size(), 2u);
  EXPECT_EQ(p.walls[0].point_m, Vec3(0, 0, 1));
  EXPECT_EQ(p.walls[0].normal, Vec3(0, 0, -1));  // normalised
  EXPECT_EQ(p.walls[0].velocity_m_s, Vec3(0, 0, -0.01));
  EXPECT_EQ(p.walls[0].friction_deg, 0.0);
  EXPECT_NEAR(p.walls[1].normal.x(), 0.6, 1e-15);  // [3,4,0]/5
  EXPECT_NEAR(p.walls[1].normal.y(), 0.8, 1e-15);
  EXPECT_EQ(p.walls[1].normal.z(), 0.0);
  EXPECT_EQ(p.walls[1].point_m, Vec3::Zero());
  EXPECT_EQ(p.walls[1].friction_deg, 10.0);
}

TEST_F(ScenarioTest, MalformedTomlGivesItsLine) {
  const std::string path = write("bad.toml", "[simulation]\ntype = \"impact\"\ndamping = \n");
  expect_input_error([&] { load_scenario_file(path, {}); }, path, 3, {"malformed TOML"});
  const std::string dup = write("dup.toml", "[concrete]\nzeta1 = 1\nzeta1 = 2\n");
  expect_input_error([&] { load_scenario_file(dup, {}); }, dup, 3, {"malformed TOML"});
}

TEST_F(ScenarioTest, UnknownKeysAndSections) {
  const std::string path = (dir_ / "case.toml").string();
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n[concrete]\nyoung_pa = 1e9\nzeta3 = 1\n"); },
                     path, 5, {"unknown key 'concrete.zeta3'", "known keys in [concrete]", "zeta1", "zeta2"});
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n\n[concret]\nzeta1 = 1\n"); }, path, 4,
                     {"unknown section [concret]", "[concrete]", "[[walls]]"});
  expect_input_error([&] { load("type = \"impact\"\n"); }, path, 1, {"unknown key 'type' at top level", "[simulation]"});
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n[concrete.extra]\nx = 1\n"); }, path, 3,
                     {"unknown key 'concrete.extra'"});
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n[[walls]]\nnormal = [0,0,1]\norigin = [0,0,0]\n"); },
                     path, 5, {"unknown key 'walls.0.origin'", "point_m"});
  expect_input_error([&] { load("concrete = 3\n"); }, path, 1, {"'concrete' must be a section", "integer 3"});
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n[walls]\nnormal = [0,0,1]\n"); }, path, 3,
                     {"walls: expected an array of tables [[walls]]", "got table"});
}

TEST_F(ScenarioTest, WrongTypesNameTheKeyAndTheExpectedType) {
  const std::string path = (dir_ / "case.toml").string();
  const std::string head = "[simulation]\ntype = \"impact\"\n";  // lines 1-2
  expect_input_error([&] { load(head + "[concrete]\nyoung_pa = \"big\"\n"); }, path, 4,
                     {"concrete.young_pa: expected a number (float), got string \"big\""});
  expect_input_error([&] { load(head + "steps = 2.5\n"); }, path, 3, {"simulation.steps: expected an integer, got float 2.5"});
  expect_input_error([&] { load(head + "cohesive = 1\n"); }, path, 3,
                     {"simulation.cohesive: expected a boolean (true or false), got integer 1"});
  expect_input_error([&] { load(head + "name = 5\n"); }, path, 3, {"simulation.name: expected a string, got integer 5"});
  expect_input_error([&] { load(head + "gravity = 9.81\n"); }, path, 3,
                     {"simulation.gravity: expected an array of 3 numbers, got float 9.81"});
  expect_input_error([&] { load(head + "gravity = [0, -9.81]\n"); }, path, 3,
                     {"simulation.gravity: expected an array of 3 numbers, got array of 2"});
  expect_input_error([&] { load(head + "gravity = [0,\n  \"down\",\n  0]\n"); }, path, 4,
                     {"simulation.gravity: expected an array of 3 finite numbers, element 1 is string"});
  expect_input_error([&] { load(head + "[missile]\nnose = 1\n"); }, path, 4,
                     {"missile.nose: expected one of \"flat\", \"hemispherical\", got integer 1"});
}

struct RangeCase {
  std::string section, key, value, expected;
};

TEST_F(ScenarioTest, OutOfRangeValuesAreRejectedAtTheirLine) {
  const std::vector<RangeCase> cases = {
      {"concrete", "softening", "0", "(0, 1e+06]"},
      {"concrete", "zeta1", "-1", "(0, 1e+06]"},
      {"concrete", "zeta1", "1e300", "(0, 1e+06]"},
      {"concrete", "zeta2", "0", "(0, 1e+06]"},
      {"concrete", "tension_ratio", "0", "(0, 1e+06]"},
      {"concrete", "interaction_range", "0.99", "[1, 10]"},
      {"concrete", "density_kg_m3", "0", "[1, 1e+05]"},
      {"concrete", "density_kg_m3", "1e-300", "[1, 1e+05]"},
      {"concrete", "young_pa", "-30e9", "[1000, 1e+13]"},
      {"concrete", "young_pa", "1e300", "[1000, 1e+13]"},
      {"concrete", "friction_deg", "90", "[0, 90)"},
      {"concrete", "friction_deg", "-1", "[0, 90)"},
      {"concrete", "law", "\"plastic\"", "\"hardening\", \"brittle\""},
      {"concrete", "young_pa", "nan", "finite"},
      {"concrete", "young_pa", "inf", "finite"},
      {"steel", "young_pa", "0", "[1000, 1e+13]"},
      {"steel", "density_kg_m3", "-7850", "[1, 1e+05]"},
      {"missile", "mass_kg", "0", "(0, 1e+06]"},
      {"missile", "diameter_m", "0", "(0, 1000]"},
      {"missile", "velocity_m_s", "1e300", "[0, 10000]"},
      {"missile", "friction_deg", "95", "[0, 90)"},
      {"missile", "nose", "\"cone\"", "\"flat\", \"hemispherical\""},
      {"missile", "nose", "\"ogive\"", "\"flat\", \"hemispherical\""},  // no contact surface for it
      {"packing", "r_min_m", "0", "[1e-06, 1]"},
      {"packing", "r_max_m", "-0.02", "[1e-06, 1]"},
      {"packing", "r_max_m", "1e300", "[1e-06, 1]"},
      {"slab", "size_m", "[1.46, 0, 0.2]", "3 numbers (0, 1000]"},
      {"link", "r1_m", "0", "[1e-06, 1]"},
      {"simulation", "damping", "1", "[0, 1)"},
      {"simulation", "damping", "-0.1", "[0, 1)"},
      {"simulation", "dt_safety", "0", "(0, 1]"},
      {"simulation", "dt_safety", "1.5", "(0, 1]"},
      {"simulation", "steps", "-1", "[1, 10000000000]"},
      {"simulation", "steps", "0", "[1, 10000000000]"},
      {"simulation", "steps", "1e18", "[1, 10000000000]"},
      {"simulation", "duration_s", "-0.01", "(0, 1000]"},
      {"simulation", "duration_s", "0", "(0, 1000]"},
      {"simulation", "duration_s", "1e20", "(0, 1000]"},
      {"simulation", "threads", "-2", "[0,"},
      {"simulation", "gravity", "[0, nan, 0]", "finite"},
      {"simulation", "gravity", "[0, 0, -1e300]", "[-10000, 10000]"},
      {"simulation", "name", "\"\"", "plain file name"},
  };
  const std::string path = (dir_ / "case.toml").string();
  for (const auto& c : cases) {
    SCOPED_TRACE(c.section + "." + c.key + " = " + c.value);
    // The key sits on line 4, after an unrelated valid section.
    const std::string head = c.section == "simulation" ? "[simulation]\ntype = \"impact\"\n\n"
                                                       : "[simulation]\ntype = \"impact\"\n[" + c.section + "]\n";
    expect_input_error([&] { load(head + c.key + " = " + c.value + "\n"); }, path, 4,
                       {c.section + "." + c.key + ": ", "expected", c.expected});
  }
  expect_input_error([&] { load("[simulation]\ntype = \"free\"\n[particles]\nfile = 3\n"); }, path, 4,
                     {"particles.file: expected a string"});
  expect_input_error([&] { load("[simulation]\ntype = \"impacts\"\n"); }, path, 2,
                     {"simulation.type: expected one of \"free\", \"impact\", \"uniaxial\", \"hydrostatic\", \"tension\", \"oedometric\", got"});
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n[[walls]]\nnormal = [0, 0, 0]\n"); }, path, 4,
                     {"walls.0.normal: ", "not a direction", "not all zero"});
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n[[walls]]\n[[walls]]\nfriction_deg = 90\n"); }, path,
                     5, {"walls.1.friction_deg: ", "[0, 90)"});
}

TEST_F(ScenarioTest, CrossChecks) {
  const std::string path = (dir_ / "case.toml").string();
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\nduration_s = 0.01\n\nsteps = 100\n"); }, path, 5,
                     {"simulation.steps and simulation.duration_s are both given", "only one"});
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n[packing]\nr_min_m = 0.03\n"); }, path, 4,
                     {"packing.r_min_m = 0.03 exceeds packing.r_max_m = 0.02", "r_min_m <= r_max_m"});
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n[packing]\nr_min_m = 0.01\nr_max_m = 0.008\n"); },
                     path, 5, {"exceeds packing.r_max_m"});
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n", {"packing.r_max_m=0.001"}); }, "--set", 0,
                     {"exceeds packing.r_max_m"});
}

TEST_F(ScenarioTest, SetOverridesTheFile) {
  const Scenario s = load("[simulation]\ntype = \"impact\"\nduration_s = 0.011\ngravity = [0, 0, -1]\n",
                          {"simulation.gravity=[0,0,-9.81]", "concrete.law=brittle", "missile.nose=\"hemispherical\"",
                           "missile.velocity_m_s=500", "simulation.cohesive=true", "concrete.young_pa = 32e9",
                           "simulation.name=run-2", "simulation.type=uniaxial", "simulation.steps=10",
                           "simulation.threads=4", "missile.mass_kg=100"});
  const Params& p = s.params;
  EXPECT_EQ(p.simulation.gravity, Vec3(0, 0, -9.81));
  EXPECT_EQ(p.concrete.law, ConcreteLaw::Brittle);
  EXPECT_EQ(p.missile.nose, NoseShape::Hemispherical);
  EXPECT_EQ(p.missile.velocity_m_s, 500.0);
  EXPECT_EQ(p.missile.mass_kg, 100.0);  // an integer for a float key
  EXPECT_TRUE(p.simulation.cohesive);
  EXPECT_EQ(p.concrete.young_pa, 32e9);
  EXPECT_EQ(p.simulation.name, "run-2");
  EXPECT_EQ(p.simulation.type, "uniaxial");
  EXPECT_EQ(p.simulation.threads, 4);
  // steps given with --set replaces the file's duration_s.
  EXPECT_EQ(p.simulation.steps, 10);
  EXPECT_EQ(p.simulation.duration_s, 0.0);
}

TEST_F(ScenarioTest, SetErrorsAreReportedAgainstSet) {
  const std::string head = "[simulation]\ntype = \"impact\"\n";
  expect_input_error([&] { load(head, {"concrete.zeta3=1"}); }, "--set", 0,
                     {"unknown key 'concrete.zeta3'", "known keys in [concrete]"});
  expect_input_error([&] { load(head, {"concret.zeta1=1"}); }, "--set", 0, {"unknown section [concret]"});
  expect_input_error([&] { load(head, {"steps=1"}); }, "--set", 0, {"unknown key 'steps'", "SECTION.KEY"});
  expect_input_error([&] { load(head, {"simulation.steps"}); }, "--set", 0, {"expected KEY=VALUE"});
  expect_input_error([&] { load(head, {"simulation.steps=abc"}); }, "--set", 0,
                     {"simulation.steps: expected an integer, got 'abc', which is not a TOML value"});
  expect_input_error([&] { load(head, {"simulation.damping=2"}); }, "--set", 0, {"simulation.damping: ", "[0, 1)"});
  expect_input_error([&] { load(head, {"simulation.gravity=[0,0]"}); }, "--set", 0,
                     {"simulation.gravity: expected an array of 3 numbers"});
  expect_input_error([&] { load(head, {"concrete.law=plastic"}); }, "--set", 0,
                     {"concrete.law: expected one of \"hardening\", \"brittle\", got string \"plastic\""});
  expect_input_error([&] { load(head, {"simulation.cohesive=yes"}); }, "--set", 0,
                     {"simulation.cohesive: expected a boolean"});
  expect_input_error([&] { load(head, {"simulation.young_pa=nan"}); }, "--set", 0, {"unknown key 'simulation.young_pa'"});
  expect_input_error([&] { load(head, {"concrete.young_pa=nan"}); }, "--set", 0, {"concrete.young_pa: ", "finite"});
  expect_input_error([&] { load(head, {"simulation.steps=5", "simulation.duration_s=0.1"}); }, "--set", 0,
                     {"simulation.steps and simulation.duration_s are both set"});
  expect_input_error([&] { load(head, {"walls.1.normal=[0,0,1]"}); }, "--set", 0, {"walls.N.KEY", "N in 0..0"});
  expect_input_error([&] { load(head, {"walls.0.side=1"}); }, "--set", 0, {"unknown key 'walls.0.side'"});
  expect_input_error([&] { load(head, {"walls.0.normal=[0,0,0]"}); }, "--set", 0, {"walls.0.normal: ", "not all zero"});
}

TEST_F(ScenarioTest, SetAddressesWalls) {
  const Scenario s = load("[simulation]\ntype = \"impact\"\n[[walls]]\nnormal = [0, 0, 1]\n",
                          {"walls.0.velocity_m_s=[0,0,0.5]", "walls.1.normal=[0,0,-4]", "walls.1.point_m=[0,0,1]"});
  ASSERT_EQ(s.params.walls.size(), 2u);
  EXPECT_EQ(s.params.walls[0].normal, Vec3(0, 0, 1));
  EXPECT_EQ(s.params.walls[0].velocity_m_s, Vec3(0, 0, 0.5));
  EXPECT_EQ(s.params.walls[1].normal, Vec3(0, 0, -1));
  EXPECT_EQ(s.params.walls[1].point_m, Vec3(0, 0, 1));
}

TEST_F(ScenarioTest, ApplySetAlone) {
  Params p;
  apply_set(p, "link.r1_m=0.02");
  apply_set(p, "link.d_init_m = 0.035");
  apply_set(p, "simulation.duration_s=0.5");
  apply_set(p, "simulation.steps=7");  // replaces duration_s
  apply_set(p, "simulation.name=\"quoted.name\"");
  apply_set(p, "particles.file=blocks/a b.csv");
  EXPECT_EQ(p.link.r1_m, 0.02);
  EXPECT_EQ(p.link.d_init_m, 0.035);
  EXPECT_EQ(p.simulation.steps, 7);
  EXPECT_EQ(p.simulation.duration_s, 0.0);
  EXPECT_EQ(p.simulation.name, "quoted.name");
  EXPECT_EQ(p.particles.file, "blocks/a b.csv");
  expect_input_error([&] { apply_set(p, "link.r2_m=-1"); }, "--set", 0, {"link.r2_m: ", "[1e-06, 1]"});
  EXPECT_EQ(p.link.r2_m, 0.01);  // a rejected value leaves the parameter alone
}

TEST_F(ScenarioTest, ParticleFileIsResolvedAgainstTheScenarioDirectory) {
  write_block_csv("sub/block.csv");
  write_block_csv("data/other.csv");
  const std::string scenario = write("sub/free.toml",
                                     "[simulation]\ntype = \"free\"\nsteps = 3\n[particles]\nfile = \"block.csv\"\n");
  const Scenario s = load_scenario_file(scenario, {});
  EXPECT_TRUE(fs::equivalent(s.params.particles.file, dir_ / "sub" / "block.csv")) << s.params.particles.file;
  EXPECT_EQ(fs::path(s.params.particles.file), (dir_ / "sub" / "block.csv").lexically_normal());
  EXPECT_EQ(s.params.simulation.name, "free");

  const std::string up = write("sub/up.toml", "[simulation]\nsteps = 3\n[particles]\nfile = \"../data/other.csv\"\n");
  EXPECT_EQ(fs::path(load_scenario_file(up, {}).params.particles.file), (dir_ / "data" / "other.csv").lexically_normal());

  const std::string absolute =
      write("sub/abs.toml", "[simulation]\nsteps = 3\n[particles]\nfile = \"" + (dir_ / "data/other.csv").string() + "\"\n");
  EXPECT_EQ(load_scenario_file(absolute, {}).params.particles.file, (dir_ / "data/other.csv").string());

  // An embedded scenario resolves against the directory it is given.
  const Scenario e =
      load_scenario_text("[simulation]\nsteps = 3\n[particles]\nfile = \"block.csv\"\n", "blocky", (dir_ / "sub").string(), {});
  EXPECT_EQ(e.file, "<embedded:blocky>");
  EXPECT_EQ(e.params.simulation.name, "blocky");
  EXPECT_EQ(fs::path(e.params.particles.file), (dir_ / "sub" / "block.csv").lexically_normal());

  // A path given with --set is taken as typed (relative to the working directory).
  const std::string given = (dir_ / "data" / "other.csv").string();
  EXPECT_EQ(load_scenario_file(scenario, {"particles.file=" + given}).params.particles.file, given);
}

TEST_F(ScenarioTest, FreeScenarioNeedsAnExistingParticleFile) {
  const std::string missing = write("m.toml", "[simulation]\ntype = \"free\"\n[particles]\nfile = \"nothere.csv\"\n");
  expect_input_error([&] { load_scenario_file(missing, {}); }, missing, 4,
                     {"particles.file: missing file", "nothere.csv"});
  const std::string no_key = write("k.toml", "[simulation]\ntype = \"free\"\n\n[particles]\n");
  expect_input_error([&] { load_scenario_file(no_key, {}); }, no_key, 4, {"particles.file is missing", "free"});
  const std::string no_table = write("t.toml", "[simulation]\nsteps = 1\ntype = \"free\"\n");
  expect_input_error([&] { load_scenario_file(no_table, {}); }, no_table, 3, {"particles.file is missing"});
  const std::string empty = write("e.toml", "");
  expect_input_error([&] { load_scenario_file(empty, {}); }, empty, 1, {"particles.file is missing"});
  const std::string impact = write("i.toml", "[simulation]\ntype = \"impact\"\n");
  expect_input_error([&] { load_scenario_file(impact, {"simulation.type=free"}); }, "--set", 0,
                     {"particles.file is missing"});
  expect_input_error([&] { load_scenario_file(impact, {"particles.file=/no/such/file.csv"}); }, "--set", 0,
                     {"particles.file: missing file '/no/such/file.csv'"});
  fs::create_directories(dir_ / "adir");
  const std::string directory = write("d.toml", "[particles]\nfile = \"adir\"\n");
  expect_input_error([&] { load_scenario_file(directory, {}); }, directory, 2, {"not a regular file"});
}

// simulation.name becomes out/<name>: a plain file name, from the file or --set.
TEST_F(ScenarioTest, NamesArePlainFileNames) {
  EXPECT_EQ(load("[simulation]\ntype = \"impact\"\nname = \"run-1.a_b\"\n").params.simulation.name, "run-1.a_b");
  for (const std::string& bad : std::vector<std::string>{"../../escape", "a/b", ".hidden", "x'; touch y; echo '", "a b", "",
                                std::string(101, 'a')}) {
    SCOPED_TRACE(bad);
    expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n", {"simulation.name=" + bad}); }, "--set",
                       0, {"simulation.name", "plain file name"});
  }
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n\nname = \"../x\"\n"); },
                     (dir_ / "case.toml").string(), 4, {"simulation.name"});
  expect_input_error([&] { load("[simulation]\ntype = \"impact\"\n", {std::string("simulation.name=a\0b", 19)}); },
                     "--set", 0, {"control byte", "a\\0b"});
  // A stem that is not a plain name gives one: other bytes become '_'.
  const std::string path = write(".my run's.toml", "[simulation]\ntype = \"impact\"\n");
  EXPECT_EQ(load_scenario_file(path, {}).params.simulation.name, "_my_run_s");
}

TEST_F(ScenarioTest, MissingScenarioFile) {
  const std::string path = (dir_ / "nope.toml").string();
  expect_input_error([&] { load_scenario_file(path, {}); }, path, 0, {"missing file"});
  expect_input_error([&] { load_scenario_file(dir_.string(), {}); }, dir_.string(), 0, {"is a directory"});
}

TEST_F(ScenarioTest, EmbeddedErrorsNameTheLabel) {
  expect_input_error([&] { load_scenario_text("[simulation]\n\ndamping = 3\n", "impact-reference", "", {}); },
                     "<embedded:impact-reference>", 3, {"simulation.damping: "});
}

// `demcrete run` with no argument runs examples/impact-reference.toml: the embedded
// text is the file's, byte for byte, and both parse to the same value of every key,
// given at the same lines; an error in the default names it "<embedded:impact-reference>".
TEST_F(ScenarioTest, EmbeddedDefaultIsTheReferenceExample) {
  const std::string example = std::string(DEMCRETE_SOURCE_DIR) + "/examples/impact-reference.toml";
  std::ifstream in(example, std::ios::binary);
  ASSERT_TRUE(in) << example;
  const std::string file_text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(default_scenario_toml(), file_text);
  EXPECT_EQ(default_scenario_label(), "impact-reference");

  const Scenario embedded = load_scenario_text(default_scenario_toml(), default_scenario_label(), ".", {});
  const Scenario from_file = load_scenario_file(example, {});
  EXPECT_EQ(embedded.file, "<embedded:impact-reference>");
  EXPECT_EQ(embedded.params.simulation.name, "impact-reference");
  EXPECT_EQ(embedded.params.simulation.type, "impact");
  const auto values = parameter_values(embedded.params);
  ASSERT_EQ(values.size(), parameter_values(from_file.params).size());
  for (std::size_t k = 0; k < values.size(); ++k) EXPECT_EQ(values[k], parameter_values(from_file.params)[k]);
  ASSERT_EQ(embedded.origins.size(), from_file.origins.size());
  for (const auto& [key, origin] : from_file.origins) {
    const auto it = embedded.origins.find(key);
    ASSERT_NE(it, embedded.origins.end()) << key;
    EXPECT_EQ(it->second.line, origin.line) << key;
    EXPECT_EQ(it->second.file, "<embedded:impact-reference>") << key;
  }
  // A rule over keys of the default (as the impact's checks make) points into it.
  const InputError error = embedded.error_at({"slab.size_m", "missile.diameter_m"}, "too wide");
  EXPECT_EQ(error.file(), "<embedded:impact-reference>");
  EXPECT_EQ(error.line(), from_file.origins.at("missile.diameter_m").line);
}

// Every described key takes its shown default back through --set: the schema's
// documentation, parser and storage agree.
TEST_F(ScenarioTest, DescribeParametersListsEveryKeyWithAParsableDefault) {
  const std::string text = describe_parameters();
  std::istringstream lines(text);
  std::string line;
  int count = 0;
  Params p;
  p.walls.resize(1);
  while (std::getline(lines, line)) {
    ++count;
    std::istringstream fields(line);
    std::string key, type;
    fields >> key >> type;
    // The default is the third column; for a vector it spans several words.
    std::string rest;
    std::getline(fields, rest);
    rest = rest.substr(rest.find_first_not_of(' '));
    std::string value = rest[0] == '[' ? rest.substr(0, rest.find(']') + 1) : rest.substr(0, rest.find("  "));
    if (rest.rfind("\"\"", 0) == 0) value = "\"\"";
    if (key.rfind("walls.N.", 0) == 0) key.replace(6, 1, "0");
    SCOPED_TRACE(line);
    if (key == "simulation.name") continue;  // default "" means "the file's stem"
    if (value == "none") continue;            // steps, duration_s: not given by default
    EXPECT_NO_THROW(apply_set(p, key + "=" + value));
  }
  for (const char* key : {"concrete.young_pa", "concrete.interaction_range", "steel.hardening_ratio", "missile.crh",
                          "slab.size_m", "packing.r_max_m", "simulation.gravity", "simulation.vtk_every",
                          "particles.file", "link.d_init_m", "walls.N.normal", "walls.N.friction_deg"})
    EXPECT_NE(text.find(std::string(key) + " "), std::string::npos) << key;
  EXPECT_GE(count, 55);
}

}  // namespace
}  // namespace demcrete
