// A run whose state becomes non-finite stops at the next sample with a
// DivergedError naming the step, the time and the DE, keeping what it wrote
// (docs/reliability.md, "Input bounds and divergence").
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "scenario/run_loop.hpp"
#include "test_helpers.hpp"

namespace demcrete {
namespace {

namespace fs = std::filesystem;

struct Folder {
  fs::path path = fs::temp_directory_path() / ("demcrete_divergence_" + std::to_string(::getpid()));
  Folder() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() { fs::remove_all(path); }
};

Simulation two_spheres() {
  Simulation sim = test::empty_simulation();
  sim.particles.add(Vec3(-0.0105, 0, 0), 0.01, 2400, Material::Concrete, false, Vec3(1, 0, 0));
  sim.particles.add(Vec3(0.0105, 0, 0), 0.01, 2400, Material::Concrete, false, Vec3(-1, 0, 0));
  sim.initialise();
  return sim;
}

long count_lines(const fs::path& file) {
  std::ifstream in(file);
  long n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(Divergence, StopsAtTheNextSampleNamingStepTimeAndDe) {
  Folder folder;
  Simulation sim = two_spheres();
  LoopControl control;
  control.steps = 100;
  control.series_every = 10;
  add_standard_outputs(control, false);
  control.stop = [](Simulation& s, std::string&) {
    if (s.step_count == 15) s.particles.velocity[1].y() = std::numeric_limits<double>::quiet_NaN();
    return false;
  };
  RunSettings settings;
  settings.out_dir = folder.path.string();
  settings.quiet = true;
  try {
    run_loop(sim, control, settings);
    ADD_FAILURE() << "no DivergedError";
  } catch (const DivergedError& e) {
    const std::string line = e.formatted();
    EXPECT_EQ(line.rfind("error: diverged at step 20, t = ", 0), 0u) << line;
    EXPECT_NE(line.find(": DE 1 "), std::string::npos) << line;
    EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  }
  EXPECT_EQ(sim.step_count, 20);
  // The header, the rows of steps 0, 10 and 20: what was written is kept.
  EXPECT_EQ(count_lines(folder.path / "series.csv"), 4);
}

TEST(Divergence, AFiniteRunIsNotStopped) {
  Folder folder;
  Simulation sim = two_spheres();
  LoopControl control;
  control.steps = 50;
  control.series_every = 10;
  add_standard_outputs(control, false);
  RunSettings settings;
  settings.out_dir = folder.path.string();
  settings.quiet = true;
  EXPECT_EQ(run_loop(sim, control, settings).steps, 50);
}

}  // namespace
}  // namespace demcrete
