// Dense polydisperse packings (SPEC 4): density, radii, overlaps,
// isotropy, no layering away from the walls, determinism, cache.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <filesystem>

#include "build/packing.hpp"
#include "contact/neighbour_search.hpp"

namespace demcrete {
namespace {

PackingSpec slab_like_box() {
  PackingSpec s;
  s.size_m = Vec3(0.36, 0.36, 0.36);
  s.r_min_m = 0.005;
  s.r_max_m = 0.02;
  s.seed = 7;
  return s;
}

const Packing& shared_packing() {
  static const Packing p = build_packing(slab_like_box());
  return p;
}

TEST(Packing, DenseWithRadiiInRangeAndNoOverlap) {
  const PackingSpec spec = slab_like_box();
  const Packing& p = shared_packing();
  ASSERT_GT(p.centres.size(), 1000u);
  EXPECT_GE(p.solid_fraction, 0.60);
  for (std::size_t k = 0; k < p.radii.size(); ++k) {
    EXPECT_GE(p.radii[k], spec.r_min_m);
    EXPECT_LE(p.radii[k], spec.r_max_m);
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(p.centres[k][d] - p.radii[k], -1e-3 * p.radii[k]);
      EXPECT_LE(p.centres[k][d] + p.radii[k], spec.size_m[d] + 1e-3 * p.radii[k]);
    }
  }
  EXPECT_LT(p.max_overlap_ratio, 1.01e-3);
  // Uniform by number: the mean radius is (r_min + r_max)/2 within sampling error.
  double mean = 0;
  for (double r : p.radii) mean += r;
  mean /= p.radii.size();
  EXPECT_NEAR(mean, 0.0125, 0.0006);
}

// Isotropy: the fabric tensor of near-contact normals among interior DEs has
// three eigenvalues close to 1/3.
TEST(Packing, IsotropicContactFabric) {
  const Packing& p = shared_packing();
  std::vector<CandidatePair> pairs;
  find_pairs(p.centres, p.radii, 1.0, 0.05 * 0.005, pairs);
  Mat3 fabric = Mat3::Zero();
  int count = 0;
  for (const CandidatePair& c : pairs) {
    const Vec3 mid = 0.5 * (p.centres[c.first] + p.centres[c.second]);
    if ((mid.array() < 0.06).any() || (mid.array() > 0.30).any()) continue;  // away from the walls
    const Vec3 n = (p.centres[c.second] - p.centres[c.first]).normalized();
    fabric += n * n.transpose();
    ++count;
  }
  ASSERT_GT(count, 1000);
  fabric /= count;
  Eigen::SelfAdjointEigenSolver<Mat3> eig(fabric);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(eig.eigenvalues()[k], 1.0 / 3.0, 0.03);
}

// No layering beyond a few radii from the walls: the solid fraction of slices
// parallel to a wall is flat in the interior.
TEST(Packing, NoLayeringAwayFromWalls) {
  const Packing& p = shared_packing();
  const double L = 0.36, margin = 0.06, slice = 0.02;
  // Volume of each sphere inside each slice [z0, z0 + slice], summed; slices span the interior.
  std::vector<double> solid;
  for (double z0 = margin; z0 + slice <= L - margin + 1e-12; z0 += slice) {
    double v = 0;
    for (std::size_t k = 0; k < p.centres.size(); ++k) {
      const double r = p.radii[k], zc = p.centres[k].z();
      const double a = std::max(z0, zc - r) - zc, b = std::min(z0 + slice, zc + r) - zc;
      if (b > a) v += kPi * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0);  // spherical segment
    }
    solid.push_back(v / (L * L * slice));
  }
  ASSERT_GE(solid.size(), 8u);
  double mean = 0;
  for (double s : solid) mean += s;
  mean /= solid.size();
  for (double s : solid) EXPECT_NEAR(s, mean, 0.06 * mean);
  EXPECT_GE(mean, 0.60);  // the interior is at least as dense as the whole
}

TEST(Packing, DeterministicForASeedAndCached) {
  PackingSpec spec;
  spec.size_m = Vec3(0.12, 0.12, 0.12);
  spec.r_min_m = 0.004;
  spec.r_max_m = 0.012;
  spec.seed = 3;
  const Packing a = build_packing(spec), b = build_packing(spec);
  ASSERT_EQ(a.centres.size(), b.centres.size());
  for (std::size_t k = 0; k < a.centres.size(); ++k) {
    EXPECT_EQ(a.centres[k], b.centres[k]);
    EXPECT_EQ(a.radii[k], b.radii[k]);
  }
  spec.seed = 4;
  const Packing c = build_packing(spec);
  EXPECT_TRUE(c.centres.size() != a.centres.size() || c.centres[0] != a.centres[0]);

  spec.seed = 3;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("demcrete-cache-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Packing first = cached_packing(spec, dir.string());
  EXPECT_FALSE(first.from_cache);
  ASSERT_TRUE(std::filesystem::exists(first.cache_file));
  const Packing second = cached_packing(spec, dir.string());
  EXPECT_TRUE(second.from_cache);
  ASSERT_EQ(second.centres.size(), a.centres.size());
  for (std::size_t k = 0; k < a.centres.size(); ++k) EXPECT_EQ(second.centres[k], a.centres[k]);  // bit-exact CSV
  spec.r_max_m = 0.011;  // any parameter changes the key
  EXPECT_NE(packing_key(spec), std::filesystem::path(first.cache_file).stem().string());
  std::filesystem::remove_all(dir);
}

TEST(Packing, CylinderCutFromABox) {
  PackingSpec spec;
  spec.shape = PackingShape::Cylinder;
  spec.size_m = Vec3(0.16, 0.16, 0.32);
  spec.r_min_m = 0.0053;
  spec.r_max_m = 0.0106;
  const Packing p = build_packing(spec);
  for (std::size_t k = 0; k < p.centres.size(); ++k) {
    EXPECT_LE(std::hypot(p.centres[k].x(), p.centres[k].y()), 0.08);
    EXPECT_GE(p.centres[k].z(), 0.0);
    EXPECT_LE(p.centres[k].z(), 0.32);
  }
  EXPECT_GT(p.solid_fraction, 0.55);
}

// Inside a smooth cylindrical wall: every DE within the wall (to the FIRE
// tolerance, 1e-3 of its radius), a denser cylinder than the cut one, the DEs
// against the wall forming a shell, and a key of its own.
TEST(Packing, CylinderInsideAWall) {
  PackingSpec spec;
  spec.shape = PackingShape::Cylinder;
  spec.size_m = Vec3(0.16, 0.16, 0.32);  // the calibration cylinder
  spec.r_min_m = 0.00265;
  spec.r_max_m = 0.0106;
  const std::string cut_key = packing_key(spec);
  const Packing cut = build_packing(spec);
  spec.cylinder_wall = true;
  EXPECT_NE(packing_key(spec), cut_key);
  const Packing p = build_packing(spec);
  int touching = 0;
  for (std::size_t k = 0; k < p.centres.size(); ++k) {
    const double out = std::hypot(p.centres[k].x(), p.centres[k].y()) + p.radii[k] - 0.08;
    EXPECT_LE(out, 1e-3 * p.radii[k]) << "DE " << k << " crosses the wall";
    touching += out > -1e-3 * p.radii[k];
    EXPECT_GE(p.centres[k].z() - p.radii[k], -1e-3 * p.radii[k]);
    EXPECT_LE(p.centres[k].z() + p.radii[k], 0.32 + 1e-3 * p.radii[k]);
  }
  EXPECT_GT(p.solid_fraction, 0.60);
  EXPECT_GT(p.solid_fraction, cut.solid_fraction + 0.01);
  // The wall is 0.16 pi x 0.32 m = 0.161 m^2 and a DE touching it covers at most
  // pi r_max^2 = 3.5e-4 m^2 of it: a shell covering even a fifth of it is 92 DEs.
  EXPECT_GT(touching, 92);
}

}  // namespace
}  // namespace demcrete
