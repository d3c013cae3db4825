// geo_bench.cpp: one polar fix with full covariance, one Kalman update, one free station (3 CPs);
// a counting operator new reports the heap allocations per iteration.
#include "geo/free_station.hpp"
#include "geo/kalman.hpp"
#include "geo/polar.hpp"
#include "tests/geo/allocation_counter.hpp"
#include "tests/geo/paper_geometry.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace {

using namespace gyrorts::geo;

void report_allocations(benchmark::State& state, long before) {
  const long allocations = test::heap_allocations.load() - before;
  state.counters["allocs_per_iter"] = benchmark::Counter(static_cast<double>(allocations) /
                                                         static_cast<double>(state.iterations()));
}

void polar_fix_with_covariance(benchmark::State& state) {
  const test::paper_layout g;
  const sigma_model sigma;
  const polar_observation to_a = test::observe(g.station, g.omega, 0.0, g.bs1, 0.0, g.params);
  const station_setup setup =
      backsight_setup(g.bs1, to_a, 0.0, 0.0, g.omega, g.params, sigma, Eigen::Matrix3d::Zero());
  polar_observation obs = test::observe(g.station, g.omega, 0.0, g.targets[3], 0.0, g.params);
  const long before = test::heap_allocations.load();
  for (auto _ : state) {
    benchmark::DoNotOptimize(obs);
    const polar_fix f = compute_fix(setup, obs, 0.0, g.params, sigma);
    benchmark::DoNotOptimize(f);
  }
  report_allocations(state, before);
}
BENCHMARK(polar_fix_with_covariance);

void kalman_update(benchmark::State& state) {
  cv_kalman filter;
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * 4e-6;
  grid_point p{3850200.0, 520700.0, -309.0};
  double t = 0.0;
  filter.update(t, p, r);
  const long before = test::heap_allocations.load();
  for (auto _ : state) {
    t += 1.0 / 3.0;
    p.easting += 0.2 / 3.0;
    const update_result u = filter.update(t, p, r);
    benchmark::DoNotOptimize(u);
  }
  report_allocations(state, before);
}
BENCHMARK(kalman_update);

void free_station_3_control_points(benchmark::State& state) {
  const test::paper_layout g;
  const sigma_model sigma;
  std::vector<control_sight> sights;
  const double bearings[] = {12.0, 131.0, 247.0};
  for (int i = 0; i < 3; ++i) {
    control_sight s;
    s.id = "CP" + std::to_string(i + 1);
    s.control_point = test::offset(g.station, bearings[i], 35.0 + 12.0 * i, 0.5 * i);
    s.observation = test::observe(g.station, g.omega, 0.0, s.control_point, 0.0, g.params);
    sights.push_back(s);
  }
  free_station_options options;
  options.gyro_omega = g.omega;
  const long before = test::heap_allocations.load();
  for (auto _ : state) {
    const free_station_result r = solve_free_station(sights, 0.0, g.params, sigma, options).value();
    benchmark::DoNotOptimize(r.setup);
  }
  report_allocations(state, before);
}
BENCHMARK(free_station_3_control_points);

}  // namespace

BENCHMARK_MAIN();
