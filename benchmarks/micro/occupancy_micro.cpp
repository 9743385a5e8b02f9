// abt-sar-micro (occupancy): the cost of one OccupancyMap query, the planner's inner
// loop (the aim is well under a microsecond). The map is the paper's scene: a
// 5 m tree and a car in the 24 x 62 m field at 0.25 m. "OpenAir" queries fly
// at survey altitudes (8-16 m), above every obstacle, the common case;
// "NearTree" queries start within a few metres of the canopy, half of them
// hitting it. Each iteration is one query; a fixed set of 4096 is cycled.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <vector>

#include "abt/sar/occupancy.hpp"

namespace {

using abt::sar::OccupancyMap;
using Eigen::Vector3d;

constexpr double kUavRadius = 0.2;
constexpr std::size_t kQueries = 4096;

const OccupancyMap& scene_map() {
  static const OccupancyMap map = [] {
    abt::sar::Scene scene;
    scene.resolution = 0.25;
    scene.cylinders.push_back({"tree", Eigen::Vector2d(6.0, 20.0), 2.0, 0.0, 5.0});
    scene.boxes.push_back({"car", Vector3d(15.0, 40.0, 0.0), Vector3d(19.5, 41.8, 1.5)});
    return OccupancyMap::from_scene(scene);
  }();
  return map;
}

struct Move {
  Vector3d from;
  Vector3d to;
};

/// Starts uniform in [low, high]; moves are the planner's: 2.8 m (a 40 %
/// overlap step at 10 m) along x or y, or 2 m along z.
std::vector<Move> moves(const Vector3d& low, const Vector3d& high, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Move> out;
  for (std::size_t i = 0; i < kQueries; ++i) {
    const Vector3d from =
        low + (high - low).cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
    Vector3d to = from;
    const auto axis = static_cast<int>(unit(rng) * 3.0) % 3;
    const double sign = unit(rng) < 0.5 ? -1.0 : 1.0;
    to[axis] += sign * (axis == 2 ? 2.0 : 2.8);
    out.push_back({from, to});
  }
  return out;
}

const std::vector<Move>& open_air() {
  static const std::vector<Move> m = moves(Vector3d(0, 0, 8), Vector3d(24, 62, 16), 1);
  return m;
}

const std::vector<Move>& near_tree() {
  static const std::vector<Move> m = moves(Vector3d(3, 17, 3), Vector3d(9, 23, 7), 2);
  return m;
}

/// The benchmark loop: one `query` of the map per iteration, cycling through
/// `queries`, with the share of queries that hit as the `hit_rate` counter.
/// `query` is a template parameter, not a std::function, so the call inlines
/// and the loop times the map alone.
template <class Query>
void run_queries(benchmark::State& state, const std::vector<Move>& queries, Query query) {
  const OccupancyMap& map = scene_map();
  std::size_t i = 0;
  std::size_t hits = 0;
  for (auto _ : state) {
    const bool hit = query(map, queries[i]);
    benchmark::DoNotOptimize(hit);
    hits += hit ? 1 : 0;
    i = (i + 1) % queries.size();
  }
  state.counters["hit_rate"] =
      benchmark::Counter(static_cast<double>(hits) / static_cast<double>(state.iterations()));
  state.SetItemsProcessed(state.iterations());
}

void collides(benchmark::State& state, const std::vector<Move>& queries) {
  run_queries(state, queries, [](const OccupancyMap& map, const Move& move) {
    return map.collides(move.from, kUavRadius);
  });
}

void path_blocked(benchmark::State& state, const std::vector<Move>& queries) {
  run_queries(state, queries, [](const OccupancyMap& map, const Move& move) {
    return map.path_blocked(move.from, move.to, kUavRadius);
  });
}

void CollidesOpenAir(benchmark::State& state) { collides(state, open_air()); }
void CollidesNearTree(benchmark::State& state) { collides(state, near_tree()); }
void PathBlockedOpenAir(benchmark::State& state) { path_blocked(state, open_air()); }
void PathBlockedNearTree(benchmark::State& state) { path_blocked(state, near_tree()); }

BENCHMARK(CollidesOpenAir);
BENCHMARK(CollidesNearTree);
BENCHMARK(PathBlockedOpenAir);
BENCHMARK(PathBlockedNearTree);

}  // namespace
