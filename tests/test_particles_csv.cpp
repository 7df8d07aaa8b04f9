// Particle CSV import/export (SPEC 4 "Import", SPEC 7 final.csv): a written file
// reads back bit for bit, and every bad file is refused at the right line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/input_bounds.hpp"
#include "io/particles_csv.hpp"

namespace demcrete {
namespace {

namespace fs = std::filesystem;

const std::string kHeader = "x,y,z,radius,vx,vy,vz,material,fixed";

class ParticlesCsvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("demcrete_csv_" + std::string(info->name()) + "_" +
                                        std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }

  fs::path dir_;
};

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// A random double with random sign, exponent and mantissa, of magnitude in
// [lo, hi] (or 0 < |x| <= hi when lo = 0): the reader's bounds (io/input_bounds.hpp).
double random_double(std::mt19937_64& rng, double lo, double hi) {
  while (true) {
    const double x = std::bit_cast<double>(rng());
    if (std::fabs(x) >= lo && std::fabs(x) <= hi) return x;
  }
}

TEST_F(ParticlesCsvTest, WriteThenReadIsBitExact) {
  std::mt19937_64 rng(12345);
  const std::size_t n = 20000;  // about 3 MB: several blocks of the reader's buffer
  std::vector<Vec3> x(n), v(n);
  std::vector<double> r(n);
  std::vector<Material> m(n);
  std::vector<std::uint8_t> fixed(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      x[i][k] = random_double(rng, 0.0, bounds::kMaxCoordinate_m);
      v[i][k] = random_double(rng, 0.0, bounds::kMaxSpeed_m_s);
    }
    r[i] = std::fabs(random_double(rng, bounds::kMinRadius_m, bounds::kMaxRadius_m));
    m[i] = i % 3 == 0 ? Material::Steel : Material::Concrete;
    fixed[i] = i % 5 == 0 ? 1 : 0;
  }
  // Values at the edges of the format and of the bounds.
  x[0] = Vec3(-0.0, std::numeric_limits<double>::denorm_min(), bounds::kMaxCoordinate_m);
  v[0] = Vec3(-bounds::kMaxSpeed_m_s, std::numeric_limits<double>::min(), 0.1);
  r[0] = bounds::kMinRadius_m;
  x[1] = Vec3(1.0 / 3.0, 0.1 + 0.2, -1e-300);
  r[1] = 0.005;

  const std::string path = (dir_ / "roundtrip.csv").string();
  write_particles_csv(path, x, r, v, m, fixed);
  std::ifstream in(path);
  std::string first_line;
  std::getline(in, first_line);
  EXPECT_EQ(first_line, kHeader);

  const std::vector<ParticleRecord> back = read_particles_csv(path);
  ASSERT_EQ(back.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(bits(back[i].position[k]), bits(x[i][k])) << "row " << i << " x" << k;
      ASSERT_EQ(bits(back[i].velocity[k]), bits(v[i][k])) << "row " << i << " v" << k;
    }
    ASSERT_EQ(bits(back[i].radius), bits(r[i])) << "row " << i;
    ASSERT_EQ(back[i].material, m[i]);
    ASSERT_EQ(back[i].fixed, fixed[i] == 1);
  }

  // The record writer gives the same file.
  const std::string again = (dir_ / "again.csv").string();
  write_particles_csv(again, back);
  std::ifstream a(path), b(again);
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
}

TEST_F(ParticlesCsvTest, WritesFromAParticleStore) {
  ParticleStore store;
  store.add(Vec3(0.1, 0.2, 0.3), 0.01, 2400.0, Material::Concrete, false, Vec3(1, 2, 3));
  store.add(Vec3(-1, 0, 1), 0.005, 7850.0, Material::Steel, true);
  const std::string path = (dir_ / "store.csv").string();
  write_particles_csv(path, store);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), kHeader + "\n0.10000000000000001,0.20000000000000001,0.29999999999999999,0.01,1,2,3,concrete,0\n"
                                  "-1,0,1,0.0050000000000000001,0,0,0,steel,1\n");
}

TEST_F(ParticlesCsvTest, ReadsCommentsBlankLinesAnyColumnOrderAndNumericMaterials) {
  const std::string path = write("ok.csv",
                                 "\xEF\xBB\xBF# a block of two DEs, m and m/s\r\n"
                                 "\r\n"
                                 "material, fixed, radius, x, y, z, vx, vy, vz\r\n"
                                 "steel,1,0.01,1,2,3,4,5,6\r\n"
                                 "   \n"
                                 "# between rows\n"
                                 "0, 0, 2.5e-3, -1, +2, 3E-2, 0, 0, -0.5\n"
                                 "1,0,1,0,0,0,0,0,0");  // no final newline
  const auto p = read_particles_csv(path);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].material, Material::Steel);
  EXPECT_TRUE(p[0].fixed);
  EXPECT_EQ(p[0].radius, 0.01);
  EXPECT_EQ(p[0].position, Vec3(1, 2, 3));
  EXPECT_EQ(p[0].velocity, Vec3(4, 5, 6));
  EXPECT_EQ(p[1].material, Material::Concrete);
  EXPECT_FALSE(p[1].fixed);
  EXPECT_EQ(p[1].radius, 2.5e-3);
  EXPECT_EQ(p[1].position, Vec3(-1, 2, 3e-2));
  EXPECT_EQ(p[1].velocity, Vec3(0, 0, -0.5));
  EXPECT_EQ(p[2].material, Material::Steel);
}

TEST_F(ParticlesCsvTest, LinesLongerThanTheReadBuffer) {
  const std::string long_comment = "#" + std::string(3 << 20, 'c') + "\n";  // 3 MiB
  const std::string path = write("long.csv", long_comment + kHeader + "\n" + long_comment +
                                                 "1,2,3,0.5,4,5,6,steel,1\n" + long_comment + "7,8,9,0.25,0,0,0,concrete,0");
  const auto p = read_particles_csv(path);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].position, Vec3(1, 2, 3));
  EXPECT_EQ(p[1].position, Vec3(7, 8, 9));
  EXPECT_EQ(p[1].radius, 0.25);
  // Line numbers still count every line.
  const std::string bad = write("longbad.csv", long_comment + kHeader + "\n" + long_comment + "1,2,3,-1,4,5,6,steel,1\n");
  try {
    read_particles_csv(bad);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4) << e.formatted();
  }
}

struct BadCase {
  std::string name, text;
  long line;
  std::string expected;
};

TEST_F(ParticlesCsvTest, RejectsEachBadFileAtItsLine) {
  const std::string good = "0,0,0,0.01,0,0,0,concrete,0\n";
  const std::string head = "# comment\n" + kHeader + "\n" + good;  // rows start at line 3
  const std::vector<BadCase> cases = {
      {"unknown column", "x,y,z,r,vx,vy,vz,material,fixed\n" + good, 1, "unknown column 'r'"},
      {"missing column", "x,y,z,radius,vx,vy,vz,material\n" + good, 1, "column 'fixed' is missing"},
      {"duplicate column", "x,y,z,radius,vx,vy,vz,material,fixed,x\n" + good, 1, "column 'x' appears twice"},
      {"data instead of header", good + good, 1, "unknown column '0'"},
      {"too few fields", head + "0,0,0,0.01,0,0,concrete,0\n", 4, "expected 9 comma-separated fields"},
      {"too many fields", head + good + "0,0,0,0.01,0,0,0,concrete,0,1\n", 5, "got 10"},
      {"nan", head + "nan,0,0,0.01,0,0,0,concrete,0\n", 4, "column 'x': expected a finite number, got 'nan'"},
      {"inf", head + "0,0,0,0.01,0,-inf,0,concrete,0\n", 4, "column 'vy': expected a finite number"},
      {"trailing garbage", head + "0,1.0abc,0,0.01,0,0,0,concrete,0\n", 4, "column 'y': expected a number, got '1.0abc'"},
      {"empty field", head + "0,0,,0.01,0,0,0,concrete,0\n", 4, "column 'z': expected a number, got ''"},
      {"two signs", head + "0,0,0,0.01,+-1,0,0,concrete,0\n", 4, "column 'vx': expected a number"},
      {"hex", head + "0,0,0,0.01,0,0,0x1p3,concrete,0\n", 4, "column 'vz': expected a number"},
      {"too large", head + "1e400,0,0,0.01,0,0,0,concrete,0\n", 4, "within double range"},
      {"zero radius", head + "0,0,0,0,0,0,0,concrete,0\n", 4, "column 'radius': '0' is out of range; expected a number in [1e-06, 1] m"},
      {"negative radius", head + "0,0,0,-0.01,0,0,0,concrete,0\n", 4, "column 'radius': '-0.01' is out of range"},
      {"tiny radius", head + "0,0,0,1e-300,0,0,0,concrete,0\n", 4, "column 'radius': '1e-300' is out of range"},
      {"huge radius", head + "0,0,0,1e300,0,0,0,concrete,0\n", 4, "column 'radius': '1e300' is out of range"},
      {"far away", head + "0,-1e308,0,0.01,0,0,0,concrete,0\n", 4, "column 'y': '-1e308' is out of range; expected a number in [-1000, 1000] m"},
      {"too fast", head + "0,0,0,0.01,0,0,1e300,concrete,0\n", 4, "column 'vz': '1e300' is out of range; expected a number in [-10000, 10000] m/s"},
      {"same position", head + "1,0,0,0.01,0,0,0,concrete,0\n0,0,0,0.02,1,0,0,steel,0\n", 5,
       "same position as the DE of line 3"},
      {"material", head + "0,0,0,0.01,0,0,0,wood,0\n", 4, "column 'material': expected concrete or steel"},
      {"material 2", head + "0,0,0,0.01,0,0,0,2,0\n", 4, "column 'material'"},
      {"fixed 2", head + "0,0,0,0.01,0,0,0,steel,2\n", 4, "column 'fixed': expected 0 or 1, got '2'"},
      {"fixed word", head + "0,0,0,0.01,0,0,0,steel,yes\n", 4, "column 'fixed': expected 0 or 1"},
      {"empty file", "", 1, "the file is empty"},
      {"only comments", "# nothing\n\n# here\n", 3, "the file is empty"},
      {"header only", "# c\n\n" + kHeader + "\n\n", 3, "no rows after the header"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write("bad.csv", c.text);
    try {
      read_particles_csv(path);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), c.line) << e.formatted();
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.formatted();
      EXPECT_EQ(e.formatted().find('\n'), std::string::npos);
    }
  }
}

TEST_F(ParticlesCsvTest, MissingOrUnreadableFile) {
  const std::string missing = (dir_ / "none.csv").string();
  try {
    read_particles_csv(missing);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("missing file"), std::string::npos) << e.formatted();
  }
  EXPECT_THROW(read_particles_csv(dir_.string()), InputError);
  EXPECT_THROW(write_particles_csv((dir_ / "no/such/dir/out.csv").string(), std::vector<ParticleRecord>{}),
               InputError);
}

}  // namespace
}  // namespace demcrete
