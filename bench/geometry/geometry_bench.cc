// Geometry benchmarks: distance queries per second by shape pair, a collision world of two arms
// (24 capsules) and 5 objects with and without the broadphase cut-off, and top-down renders.
// Run: build/bench/geometry/dvr_geometry_bench  (figures in docs/benchmarks.md)
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/rng.h"
#include "geometry/collision_world.h"
#include "geometry/raster.h"

namespace dvr::geometry {
namespace {

Eigen::Isometry3d pose(double x, double y, double z, double roll = 0, double pitch = 0, double yaw = 0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

// Random poses around a centre so that about half of the pairs are within a few centimetres.
std::vector<Eigen::Isometry3d> poses(int n, double spread, std::uint64_t seed) {
  core::Rng rng(seed);
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < n; ++i) {
    out.push_back(pose(rng.uniform(-spread, spread), rng.uniform(-spread, spread), rng.uniform(-spread, spread),
                       rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)));
  }
  return out;
}

void run_pair(benchmark::State& state, const ShapePtr& a, const ShapePtr& b) {
  const DistanceShape da(a), db(b);
  const auto pa = poses(256, 0.15, 1), pb = poses(256, 0.15, 2);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(signed_distance(da, pa[i & 255], db, pb[i & 255]).distance);
    ++i;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_Distance_BoxBox(benchmark::State& s) { run_pair(s, make_box({0.1, 0.08, 0.06}), make_box({0.12, 0.05, 0.1})); }
void BM_Distance_PrismPrism(benchmark::State& s) {
  run_pair(s, make_regular_prism(5, 0.06, 0.08), make_prism({{0, 0}, {0.1, 0}, {0.08, 0.07}, {-0.02, 0.05}}, 0.05));
}
void BM_Distance_CapsuleBox(benchmark::State& s) { run_pair(s, make_capsule(0.03, 0.15), make_box({0.1, 0.08, 0.06})); }
void BM_Distance_CapsuleCapsule(benchmark::State& s) { run_pair(s, make_capsule(0.03, 0.15), make_capsule(0.04, 0.1)); }
BENCHMARK(BM_Distance_BoxBox);
BENCHMARK(BM_Distance_PrismPrism);
BENCHMARK(BM_Distance_CapsuleBox);
BENCHMARK(BM_Distance_CapsuleCapsule);

// Two 12-link arms (capsules) over a table with 5 objects; neighbouring links are excluded.
// Each iteration moves the arms a little (as an optimizer would) and asks for all pairs within
// the cut-off.
struct ArmScene {
  CollisionWorld world;
  std::vector<int> links;
  std::vector<Eigen::Isometry3d> base;
  ArmScene() {
    for (int arm = 0; arm < 2; ++arm) {
      const double x0 = arm == 0 ? -0.6 : 0.6;
      int prev = -1;
      for (int k = 0; k < 12; ++k) {
        // A chain folding towards the table centre.
        const double angle = (arm == 0 ? 1 : -1) * (0.25 + 0.06 * k);
        const Eigen::Isometry3d p = pose(x0 + (arm == 0 ? 1 : -1) * 0.09 * k, 0.05 * std::sin(k), 0.45 - 0.02 * k, 0, 1.3, angle);
        const int id = world.add("arm" + std::to_string(arm) + "_" + std::to_string(k), make_capsule(0.035, 0.08), p);
        if (prev >= 0) world.exclude_pair(prev, id);
        prev = id;
        links.push_back(id);
        base.push_back(p);
      }
    }
    world.add("table", make_box({1.6, 1.0, 0.04}), pose(0, 0, -0.02));
    const double xs[5] = {-0.3, -0.1, 0.05, 0.2, 0.35};
    for (int i = 0; i < 5; ++i) {
      world.add("obj" + std::to_string(i), i % 2 ? make_regular_prism(3 + i, 0.04, 0.06) : make_box({0.06, 0.05, 0.08}),
                pose(xs[i], 0.15 * std::cos(3.0 * i), 0.04, 0, 0, 0.7 * i));
    }
  }
  void move(int step) {
    for (std::size_t i = 0; i < links.size(); ++i) {
      Eigen::Isometry3d p = base[i];
      p.translation().z() += 0.01 * std::sin(0.1 * step + static_cast<double>(i));
      world.set_pose(links[i], p);
    }
  }
};

constexpr double kCutoff = 0.05;

void BM_World_Cutoff(benchmark::State& state) {
  ArmScene scene;
  std::vector<CollisionWorld::PairDistance> out;
  out.reserve(1024);
  int step = 0;
  for (auto _ : state) {
    scene.move(step++);
    scene.world.query(kCutoff, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["objects"] = scene.world.size();
  state.counters["narrow_calls"] = scene.world.last_narrow_phase_calls();
  state.counters["pairs_reported"] = static_cast<double>(out.size());
}

void BM_World_BruteForce(benchmark::State& state) {
  ArmScene scene;
  std::vector<CollisionWorld::PairDistance> out;
  out.reserve(1024);
  int step = 0;
  for (auto _ : state) {
    scene.move(step++);
    scene.world.query_brute_force(kCutoff, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["objects"] = scene.world.size();
  state.counters["pairs_reported"] = static_cast<double>(out.size());
}
BENCHMARK(BM_World_Cutoff)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_World_BruteForce)->Unit(benchmark::kMicrosecond);

void BM_Render(benchmark::State& state) {
  RasterConfig config;
  config.width = config.height = static_cast<int>(state.range(0));
  config.samples = static_cast<int>(state.range(1));
  const Rasterizer raster(config);
  std::vector<RasterItem> items = {
      {"box", make_box({0.12, 0.08, 0.1}), pose(-0.2, 0.1, 0.05, 0, 0, 0.4)},
      {"tri", make_regular_prism(3, 0.07, 0.05), pose(0.15, 0.2, 0.025, 0, 0, 1.0)},
      {"pent", make_regular_prism(5, 0.06, 0.06), pose(0.1, -0.2, 0.03)},
      {"cyl", make_cylinder(0.04, 0.12), pose(-0.25, -0.25, 0.06)},
      {"hook", make_compound({{"shaft", pose(0, 0, 0), make_box({0.3, 0.02, 0.02})},
                              {"tip", pose(0.14, 0.04, 0), make_box({0.02, 0.1, 0.02})}}),
       pose(0.0, 0.0, 0.01, 0, 0, 0.3)}};
  RasterImage image;
  raster.render(items, &image);
  for (auto _ : state) {
    raster.render(items, &image);
    benchmark::DoNotOptimize(image.depth.data());
  }
}
BENCHMARK(BM_Render)->Args({64, 1})->Args({64, 4})->Args({256, 1})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dvr::geometry

BENCHMARK_MAIN();
