// abt-sar-micro (footprint): the cost of the footprint map's overlap(), which the SAR model's
// reward calls once per simulated step. A 16 m RGB footprint (7.0 x 5.2 m) on
// the paper's survey rectangle at 0.5 m cells, a quarter of the area seen;
// the footprints are drawn beforehand so that the loop times overlap() alone.
// Yaw0 takes the axis-aligned path (the planner's case: no heading actions),
// Yaw30 the general per-row edge intersection.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <vector>

#include "abt/sar/camera.hpp"
#include "abt/sar/footprint_map.hpp"

namespace {

using abt::sar::Camera;
using abt::sar::Footprint;
using abt::sar::FootprintMap;

FootprintMap survey_map() {
  FootprintMap map({{0.0, 0.0}, {24.1, 0.2}, {24.1, 62.6}, {0.0, 62.6}}, 0.5);
  // The southern quarter, as after the first minutes of a search.
  for (double y = 2.6; y < 16.0; y += 3.6) {
    for (double x = 3.5; x < 24.1; x += 4.9) {
      map.mark_seen(abt::sar::project_footprint(Camera::rgb(), {x, y, 16.0}));
    }
  }
  return map;
}

std::vector<Footprint> footprints(double yaw_rad) {
  std::mt19937_64 rng(2022);
  std::uniform_real_distribution<double> x(0.0, 24.1);
  std::uniform_real_distribution<double> y(0.0, 62.6);
  std::vector<Footprint> out;
  for (int i = 0; i < 1024; ++i) {
    out.push_back(abt::sar::project_footprint(Camera::rgb(), {x(rng), y(rng), 16.0}, yaw_rad));
  }
  return out;
}

void overlap_benchmark(benchmark::State& state, double yaw_rad) {
  const FootprintMap map = survey_map();
  const std::vector<Footprint> shots = footprints(yaw_rad);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.overlap(shots[i]));
    i = (i + 1) % shots.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void Overlap_Yaw0(benchmark::State& state) { overlap_benchmark(state, 0.0); }
void Overlap_Yaw30(benchmark::State& state) { overlap_benchmark(state, 0.5235987755982988); }

/// What the reward pays in all: projecting the footprint, then overlap().
void ProjectAndOverlap_Yaw0(benchmark::State& state) {
  const FootprintMap map = survey_map();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(0.0, 24.1);
  std::uniform_real_distribution<double> y(0.0, 62.6);
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < 1024; ++i) positions.emplace_back(x(rng), y(rng), 16.0);
  const Camera camera = Camera::rgb();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.overlap(abt::sar::project_footprint(camera, positions[i])));
    i = (i + 1) % positions.size();
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(Overlap_Yaw0);
BENCHMARK(Overlap_Yaw30);
BENCHMARK(ProjectAndOverlap_Yaw0);
