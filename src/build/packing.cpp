#include "build/packing.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/core.h>
#include <random>
#include <stdexcept>

#include "contact/neighbour_search.hpp"
#include "io/particles_csv.hpp"

namespace demcrete {

namespace {

constexpr int kAlgorithmVersion = 1;  // obstacles enter the key only when present

// Penalty stiffness of DE-obstacle overlaps relative to DE-DE overlaps. FIRE's
// explicit steps stay stable for step^2 * stiffness < 4 (step <= 0.25).
constexpr double kObstacleStiffness = 10.0;
// Relative overlap above which a DE among obstacles counts as caged (taken out).
constexpr double kCagedOverlap = 0.05;

double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// Radius by inverse transform of the number distribution.
double draw_radius(const PackingSpec& spec, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double u = u01(rng);
  if (spec.distribution.empty()) return spec.r_min_m + (spec.r_max_m - spec.r_min_m) * u;
  const auto& d = spec.distribution;
  if (u <= d.front().second) return d.front().first;
  for (std::size_t k = 1; k < d.size(); ++k)
    if (u <= d[k].second) {
      const double f = (u - d[k - 1].second) / std::max(d[k].second - d[k - 1].second, 1e-300);
      return d[k - 1].first + f * (d[k].first - d[k - 1].first);
    }
  return d.back().first;
}

// The obstacles in a uniform grid of cell edge >= r_obstacle + r_max: a DE of
// radius <= r_max can only overlap obstacles of the 27 cells around its centre.
class ObstacleGrid {
 public:
  // With `margin`, the cells are that much larger: the obstacles within r +
  // r_obstacle + margin of a DE are in its 27 cells too (candidates()).
  ObstacleGrid(const std::vector<Vec3>& centres, const std::vector<double>& radii, const Vec3& box, double r_max,
               double margin)
      : centres_(centres), radii_(radii), margin_(margin) {
    double r_obstacle = 0.0;
    for (double r : radii) r_obstacle = std::max(r_obstacle, r);
    cell_ = r_obstacle + r_max + margin;
    for (int a = 0; a < 3; ++a) n_[a] = std::max(1, static_cast<int>(box[a] / cell_));
    cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
    for (std::size_t k = 0; k < centres.size(); ++k) cells_[index(coords(centres[k]))].push_back(k);
  }
  bool overlaps(const Vec3& x, double r) const {
    if (centres_.empty()) return false;
    const std::array<int, 3> c = coords(x);
    for (int i = std::max(0, c[0] - 1); i <= std::min(n_[0] - 1, c[0] + 1); ++i)
      for (int j = std::max(0, c[1] - 1); j <= std::min(n_[1] - 1, c[1] + 1); ++j)
        for (int k = std::max(0, c[2] - 1); k <= std::min(n_[2] - 1, c[2] + 1); ++k)
          for (std::size_t o : cells_[index({i, j, k})])
            if ((centres_[o] - x).norm() < radii_[o] + r) return true;
    return false;
  }
  // Appends, in increasing order, the obstacles within r + r_obstacle + margin of x.
  void candidates(const Vec3& x, double r, std::vector<std::size_t>& out) const {
    const std::size_t first = out.size();
    const std::array<int, 3> c = coords(x);
    for (int i = std::max(0, c[0] - 1); i <= std::min(n_[0] - 1, c[0] + 1); ++i)
      for (int j = std::max(0, c[1] - 1); j <= std::min(n_[1] - 1, c[1] + 1); ++j)
        for (int k = std::max(0, c[2] - 1); k <= std::min(n_[2] - 1, c[2] + 1); ++k)
          for (std::size_t o : cells_[index({i, j, k})]) {
            const double reach = r + radii_[o] + margin_;
            if ((centres_[o] - x).squaredNorm() <= reach * reach) out.push_back(o);
          }
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  }

 private:
  std::array<int, 3> coords(const Vec3& x) const {
    std::array<int, 3> c;
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<int>(std::floor(x[a] / cell_)), 0, n_[a] - 1);
    return c;
  }
  std::size_t index(const std::array<int, 3>& c) const { return (static_cast<std::size_t>(c[0]) * n_[1] + c[1]) * n_[2] + c[2]; }
  const std::vector<Vec3>& centres_;
  const std::vector<double>& radii_;
  double margin_ = 0.0;
  double cell_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<std::vector<std::size_t>> cells_;
};

}  // namespace

double packing_volume(const PackingSpec& spec) {
  if (spec.shape == PackingShape::Cylinder) return kPi * 0.25 * spec.size_m.x() * spec.size_m.x() * spec.size_m.z();
  return spec.size_m.x() * spec.size_m.y() * spec.size_m.z();
}

// Solid fraction, touching neighbours per DE (gap <= 1e-3 R_min) and largest
// relative overlap of out.centres / out.radii.
void measure_packing(const PackingSpec& spec, Packing& out) {
  double volume = 0.0, obstacles = 0.0;
  for (double r : out.radii) volume += sphere_volume(r);
  for (double r : spec.obstacle_radii) obstacles += sphere_volume(r);
  out.solid_fraction = volume / (packing_volume(spec) - obstacles);
  std::vector<CandidatePair> pairs;
  find_pairs(out.centres, out.radii, 1.0, 1e-3 * spec.r_min_m, pairs);
  out.mean_contacts = out.centres.empty() ? 0.0 : 2.0 * static_cast<double>(pairs.size()) / out.centres.size();
  out.max_overlap_ratio = 0.0;
  for (const CandidatePair& c : pairs) {
    const double ri = out.radii[c.first], rj = out.radii[c.second];
    const double overlap = ri + rj - (out.centres[c.second] - out.centres[c.first]).norm();
    out.max_overlap_ratio = std::max(out.max_overlap_ratio, overlap / std::min(ri, rj));
  }
}

Packing build_packing(const PackingSpec& spec) {
  const double start = omp_get_wtime();
  if (!(spec.r_min_m > 0.0 && spec.r_max_m >= spec.r_min_m)) throw std::invalid_argument("packing: need 0 < r_min <= r_max");
  std::mt19937_64 rng(spec.seed);
  // A cylinder is cut from a box packing of its bounding box: no wall layering on
  // its lateral surface.
  // With cylinder_wall, it is packed inside a smooth cylindrical wall instead.
  const Vec3 box = spec.shape == PackingShape::Cylinder ? Vec3(spec.size_m.x(), spec.size_m.x(), spec.size_m.z()) : spec.size_m;
  const bool round_wall = spec.shape == PackingShape::Cylinder && spec.cylinder_wall;
  const double wall_radius = 0.5 * spec.size_m.x();
  double obstacle_volume = 0.0;
  for (double r : spec.obstacle_radii) obstacle_volume += sphere_volume(r);
  const double box_volume =
      (round_wall ? kPi * wall_radius * wall_radius * box.z() : box.x() * box.y() * box.z()) - obstacle_volume;
  if (spec.obstacle_centres.size() != spec.obstacle_radii.size()) throw std::invalid_argument("packing: obstacle sizes");

  // Radii until the target solid volume is reached, sorted largest first.
  std::vector<double> radii;
  double solid = 0.0;
  while (solid < spec.target_fraction * box_volume) {
    radii.push_back(draw_radius(spec, rng));
    solid += sphere_volume(radii.back());
  }
  std::sort(radii.begin(), radii.end(), std::greater<>());

  // Random centres at the final radii (heavily overlapping), then the overlap
  // energy E = sum (1/2) overlap^2 over DE pairs and walls is minimised with FIRE
  // (Bitzek et al. 2006: damped dynamics whose velocity is turned along the force
  // and whose step adapts): a jammed, isotropic, nearly overlap-free packing when
  // the target fraction is below jamming. docs/model.md compares the methods.
  std::size_t n = radii.size();
  std::vector<Vec3> x(n), v(n, Vec3::Zero()), f(n);
  std::vector<double> overlap_sum(n, 0.0);
  // With obstacles: each DE's largest relative overlap (DEs, obstacles, walls).
  const bool caged = !spec.obstacle_centres.empty();
  std::vector<double> largest(caged ? n : 0, 0.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // With obstacles, a DE starts where it does not overlap one (up to 200 tries):
  // a DE too large to pass between obstacles (a rebar mesh) must not start on
  // the wrong side of them, where it would stay stuck.
  // The obstacles never move: one grid for the placement and for the pair
  // search, whose cells hold every obstacle within the skin of a DE (the DE-DE
  // search leaves them out).
  const double skin = 1.0 * radii.back();
  const ObstacleGrid obstacles(spec.obstacle_centres, spec.obstacle_radii, box, spec.r_max_m, skin);
  for (std::size_t p = 0; p < n; ++p)
    for (int attempt = 0; attempt < 200; ++attempt) {
      x[p] = Vec3(radii[p] + (box.x() - 2 * radii[p]) * u01(rng), radii[p] + (box.y() - 2 * radii[p]) * u01(rng),
                  radii[p] + (box.z() - 2 * radii[p]) * u01(rng));
      if (round_wall && std::hypot(x[p].x() - wall_radius, x[p].y() - wall_radius) > wall_radius - radii[p]) continue;
      if (!obstacles.overlaps(x[p], radii[p])) break;
    }
  // Candidate pairs (first, second), sorted: DE pairs, and a DE with obstacle o
  // as (DE, n + o), so that a DE's obstacles follow its DE partners.
  std::vector<CandidatePair> pairs, de_pairs, obstacle_pairs;
  std::vector<Vec3> x_at_search;
  auto search = [&]() {
    find_pairs(x, radii, 1.0, skin, de_pairs);
    obstacle_pairs.clear();
    if (caged) {
      std::vector<std::vector<CandidatePair>> per_thread;
#pragma omp parallel
      {
#pragma omp single
        per_thread.resize(static_cast<std::size_t>(omp_get_num_threads()));
        const std::size_t nt = per_thread.size(), tid = static_cast<std::size_t>(omp_get_thread_num());
        std::vector<std::size_t> near;
        for (std::size_t p = n * tid / nt; p < n * (tid + 1) / nt; ++p) {
          near.clear();
          obstacles.candidates(x[p], radii[p], near);
          for (std::size_t o : near) per_thread[tid].push_back({static_cast<Index>(p), static_cast<Index>(n + o)});
        }
      }
      for (const auto& part : per_thread) obstacle_pairs.insert(obstacle_pairs.end(), part.begin(), part.end());
    }
    pairs.resize(de_pairs.size() + obstacle_pairs.size());
    std::merge(de_pairs.begin(), de_pairs.end(), obstacle_pairs.begin(), obstacle_pairs.end(), pairs.begin(),
               [](const CandidatePair& a, const CandidatePair& b) {
                 return a.first != b.first ? a.first < b.first : a.second < b.second;
               });
  };
  double worst = 1e300;
  auto compute_forces = [&]() {
    double max_move2 = 0.0;
    for (std::size_t p = 0; p < x_at_search.size(); ++p) max_move2 = std::max(max_move2, (x[p] - x_at_search[p]).squaredNorm());
    if (x_at_search.empty() || 4.0 * max_move2 > skin * skin) {
      search();
      x_at_search = x;
    }
    std::fill(f.begin(), f.end(), Vec3::Zero());
    std::fill(overlap_sum.begin(), overlap_sum.end(), 0.0);
    std::fill(largest.begin(), largest.end(), 0.0);
    worst = 0.0;
    for (const CandidatePair& c : pairs) {
      const bool obstacle = c.second >= n;
      const Vec3& xs = obstacle ? spec.obstacle_centres[c.second - n] : x[c.second];
      const double rs = obstacle ? spec.obstacle_radii[c.second - n] : radii[c.second];
      Vec3 d = xs - x[c.first];
      // Clearly apart (by more than round-off): no force, and no square root.
      const double reach = radii[c.first] + rs;
      if (d.squaredNorm() > reach * reach * (1.0 + 1e-9)) continue;
      double distance = d.norm();
      if (distance < 1e-12 * radii.back()) {  // coincident centres: separate along a fixed axis
        d = Vec3::UnitX();
        distance = 1.0;
      }
      const double overlap = reach - distance;
      if (overlap <= 0.0) continue;
      worst = std::max(worst, overlap / std::min(radii[c.first], rs));
      if (caged) {
        largest[c.first] = std::max(largest[c.first], overlap / radii[c.first]);
        if (!obstacle) largest[c.second] = std::max(largest[c.second], overlap / radii[c.second]);
      }
      if (obstacle) {
        // Stiffer than DE-DE overlaps, so the crowd of DEs cannot push one through a bar.
        f[c.first] -= d * (kObstacleStiffness * overlap / distance);
        overlap_sum[c.first] += overlap / radii[c.first];
        continue;
      }
      const Vec3 push = d * (overlap / distance);
      f[c.first] -= push;
      overlap_sum[c.first] += overlap / radii[c.first];
      f[c.second] += push;
      overlap_sum[c.second] += overlap / radii[c.second];
    }
    for (std::size_t p = 0; p < n; ++p)
      for (int d = 0; d < 3; ++d) {
        const double low = radii[p] - x[p][d], high = x[p][d] + radii[p] - box[d];
        if (low > 0.0) f[p][d] += low, worst = std::max(worst, low / radii[p]);
        if (high > 0.0) f[p][d] -= high, worst = std::max(worst, high / radii[p]);
        if (caged) largest[p] = std::max({largest[p], low / radii[p], high / radii[p]});
      }
    if (round_wall)
      for (std::size_t p = 0; p < n; ++p) {
        const double ax = x[p].x() - wall_radius, ay = x[p].y() - wall_radius, rho = std::hypot(ax, ay);
        const double out = rho + radii[p] - wall_radius;
        if (out <= 0.0 || rho <= 0.0) continue;
        f[p].x() -= out * ax / rho;
        f[p].y() -= out * ay / rho;
        worst = std::max(worst, out / radii[p]);
      }
  };
  // FIRE with unit masses and unit stiffness (lengths in m, "time" in steps).
  double step = 0.05, alpha = 0.1;
  const double step_max = 0.25;
  int since_negative = 0, iteration = 0;
  compute_forces();
  const double tolerance = 1e-3;
  // Above the jamming fraction (small boxes, where the walls loosen the packing)
  // no overlap-free state exists: every 3000 iterations without one, the 0.3 % of
  // DEs with the largest relative overlap are taken out, so the fraction settles
  // just below jamming with every radius still in [r_min, r_max].
  int removed = 0;
  for (; iteration < 60000 && worst > tolerance; ++iteration) {
    if (iteration > 0 && iteration % (caged ? 1000 : 3000) == 0) {
      std::vector<std::size_t> order(n);
      for (std::size_t p = 0; p < n; ++p) order[p] = p;
      const std::size_t drop = std::max<std::size_t>(1, n * 3 / 1000);
      std::partial_sort(order.begin(), order.begin() + drop, order.end(), [&](std::size_t a, std::size_t b) {
        return overlap_sum[a] != overlap_sum[b] ? overlap_sum[a] > overlap_sum[b] : a < b;
      });
      std::vector<char> keep(n, 1);
      for (std::size_t k = 0; k < drop; ++k) keep[order[k]] = 0;
      // Among obstacles a DE can be caged (between a bar and a wall, say) with
      // an overlap no rearrangement removes, and the jamming fraction is lower:
      // every 1000 iterations, up to 1 % of the DEs still overlapping by more
      // than 5 % of their radius go too, the worst first.
      if (caged) {
        std::vector<std::size_t> stuck;
        for (std::size_t p = 0; p < n; ++p)
          if (keep[p] && largest[p] > kCagedOverlap) stuck.push_back(p);
        const std::size_t most = std::min(stuck.size(), std::max<std::size_t>(1, n / 100));
        std::partial_sort(stuck.begin(), stuck.begin() + most, stuck.end(), [&](std::size_t a, std::size_t b) {
          return largest[a] != largest[b] ? largest[a] > largest[b] : a < b;
        });
        for (std::size_t k = 0; k < most; ++k) keep[stuck[k]] = 0;
      }
      std::size_t dropped = 0;
      for (std::size_t p = 0; p < n; ++p) dropped += !keep[p];
      std::size_t m = 0;
      for (std::size_t p = 0; p < n; ++p)
        if (keep[p]) {
          x[m] = x[p];
          v[m] = v[p];
          radii[m] = radii[p];
          if (caged) largest[m] = largest[p];
          ++m;
        }
      n = m;
      x.resize(n);
      v.resize(n);
      f.resize(n);
      radii.resize(n);
      overlap_sum.resize(n);
      if (caged) largest.resize(n);
      removed += static_cast<int>(dropped);
      x_at_search.clear();
      compute_forces();
    }
    for (std::size_t p = 0; p < n; ++p) {  // semi-implicit Euler
      v[p] += f[p] * step;
      x[p] += v[p] * step;
    }
    compute_forces();
    double power = 0.0, v2 = 0.0, f2 = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
      power += f[p].dot(v[p]);
      v2 += v[p].squaredNorm();
      f2 += f[p].squaredNorm();
    }
    const double mix = f2 > 0.0 ? alpha * std::sqrt(v2 / f2) : 0.0;
    for (std::size_t p = 0; p < n; ++p) v[p] = (1.0 - alpha) * v[p] + mix * f[p];
    if (power > 0.0) {
      if (++since_negative > 5) {
        step = std::min(step * 1.1, step_max);
        alpha *= 0.99;
      }
    } else {
      since_negative = 0;
      step *= 0.5;
      alpha = 0.1;
      std::fill(v.begin(), v.end(), Vec3::Zero());
    }
  }

  Packing out;
  out.removed_at_jamming = removed;
  const double cylinder_radius = 0.5 * spec.size_m.x();
  const Vec3 axis_centre(cylinder_radius, cylinder_radius, 0.0);
  for (std::size_t p = 0; p < radii.size(); ++p) {
    Vec3 xp = x[p];
    if (spec.shape == PackingShape::Cylinder) {
      const Vec3 from_axis(xp.x() - axis_centre.x(), xp.y() - axis_centre.y(), 0.0);
      if (from_axis.norm() > cylinder_radius - 0.5 * radii[p]) continue;
      xp = Vec3(from_axis.x(), from_axis.y(), xp.z());  // cylinder axis through the origin
    }
    out.centres.push_back(xp);
    out.radii.push_back(radii[p]);
  }
  measure_packing(spec, out);
  out.build_s = omp_get_wtime() - start;
  return out;
}

std::string packing_key(const PackingSpec& spec) {
  // FNV-1a over a canonical text of every parameter.
  std::string text = fmt::format("v{};{};{:.17g},{:.17g},{:.17g};{:.17g},{:.17g};{};{:.17g}", kAlgorithmVersion,
                                 static_cast<int>(spec.shape), spec.size_m.x(), spec.size_m.y(), spec.size_m.z(),
                                 spec.r_min_m, spec.r_max_m, spec.seed, spec.target_fraction);
  for (const auto& [r, f] : spec.distribution) text += fmt::format(";{:.17g}:{:.17g}", r, f);
  if (spec.shape == PackingShape::Cylinder && spec.cylinder_wall) text += ";cylinder-wall";
  for (std::size_t k = 0; k < spec.obstacle_centres.size(); ++k) {
    const Vec3& c = spec.obstacle_centres[k];
    text += fmt::format(";o{:.17g},{:.17g},{:.17g},{:.17g}", c.x(), c.y(), c.z(), spec.obstacle_radii[k]);
  }
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{}-{:016x}", spec.shape == PackingShape::Cylinder ? "cylinder" : "box", h);
}

std::string default_packing_cache() {
  const char* env = std::getenv("DEMCRETE_CACHE");
  return env && *env ? std::string(env) : std::string("cache/packings");
}

Packing cached_packing(const PackingSpec& spec, const std::string& cache_dir) {
  namespace fs = std::filesystem;
  const fs::path file = fs::path(cache_dir) / (packing_key(spec) + ".csv");
  std::error_code ec;
  if (fs::is_regular_file(file, ec)) {
    const double start = omp_get_wtime();
    Packing out;
    for (const ParticleRecord& r : read_particles_csv(file.string())) {
      out.centres.push_back(r.position);
      out.radii.push_back(r.radius);
    }
    measure_packing(spec, out);
    out.from_cache = true;
    out.cache_file = file.string();
    out.build_s = omp_get_wtime() - start;
    return out;
  }
  Packing out = build_packing(spec);
  fs::create_directories(cache_dir, ec);
  std::vector<ParticleRecord> records;
  for (std::size_t p = 0; p < out.centres.size(); ++p)
    records.push_back({out.centres[p], out.radii[p], Vec3::Zero(), Material::Concrete, false});
  // Written under a temporary name, then renamed: a cache file is always whole.
  const fs::path tmp = file.string() + "." + std::to_string(::getpid()) + ".tmp";  // several runs may build at once
  write_particles_csv(tmp.string(), records);
  fs::rename(tmp, file, ec);
  out.cache_file = file.string();
  return out;
}

}  // namespace demcrete
