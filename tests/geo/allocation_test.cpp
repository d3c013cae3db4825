// allocation_test.cpp: the per-fix path (compute_fix, the Kalman filter) never touches the heap:
// neither operator new (counted) nor Eigen's own allocator (forbidden, EIGEN_RUNTIME_NO_MALLOC).
#include "geo/kalman.hpp"
#include "geo/polar.hpp"
#include "tests/geo/allocation_counter.hpp"
#include "tests/geo/paper_geometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

namespace gyrorts::geo {
namespace {

double* volatile kept = nullptr;  // volatile: the new below may not be elided

TEST(Allocation, CounterSeesAnAllocation) {
  const long before = test::heap_allocations.load();
  kept = new double(1.0);
  EXPECT_EQ(test::heap_allocations.load(), before + 1);
  delete kept;
}

// Forbids Eigen heap allocation for its lifetime: one would trap (see tests/geo/CMakeLists.txt).
struct no_eigen_malloc {
  no_eigen_malloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~no_eigen_malloc() { Eigen::internal::set_is_malloc_allowed(true); }
  no_eigen_malloc(const no_eigen_malloc&) = delete;
  no_eigen_malloc& operator=(const no_eigen_malloc&) = delete;
};

TEST(AllocationDeathTest, EigenHeapAllocationTrapsWhenForbidden) {
  EXPECT_DEATH(
      {
        const no_eigen_malloc guard;
        Eigen::MatrixXd big(40, 40);
        big.setZero();
        kept = big.data();
      },
      "");
}

TEST(Allocation, PolarFixWithCovarianceAllocatesNothing) {
  const test::paper_layout g;
  const sigma_model sigma;
  const polar_observation to_a = test::observe(g.station, g.omega, 0.0, g.bs1, 0.0, g.params);
  const station_setup setup =
      backsight_setup(g.bs1, to_a, 0.0, 0.0, g.omega, g.params, sigma, Eigen::Matrix3d::Zero());
  const polar_observation to_t =
      test::observe(g.station, g.omega, 0.0, g.targets[2], 0.0, g.params);
  double sink = 0.0;
  const long before = test::heap_allocations.load();
  const no_eigen_malloc guard;
  for (int i = 0; i < 1000; ++i) {
    polar_observation o = to_t;
    o.hz += 1e-9 * i;
    const polar_fix f = compute_fix(setup, o, 0.0, g.params, sigma);
    sink += f.position.northing + f.covariance(0, 0);
  }
  EXPECT_EQ(test::heap_allocations.load(), before);
  EXPECT_GT(sink, 0.0);
}

TEST(Allocation, KalmanUpdateAndPredictionAllocateNothing) {
  const test::paper_layout g;
  station_setup setup;
  setup.station = g.station;
  setup.omega = g.omega;
  cv_kalman filter;
  filter.update(0.0, g.targets[0], Eigen::Matrix3d::Identity() * 1e-6);
  double sink = 0.0;
  const long before = test::heap_allocations.load();
  const no_eigen_malloc guard;
  for (int i = 1; i < 1000; ++i) {
    grid_point p = g.targets[0];
    p.easting += 0.2 * i / 3.0;
    const update_result u = filter.update(i / 3.0, p, Eigen::Matrix3d::Identity() * 1e-6);
    const pointing aim = filter.predicted_direction(setup, i / 3.0 + 1.0, 0.0, g.params);
    sink += u.nis + aim.hz;
  }
  EXPECT_EQ(test::heap_allocations.load(), before);
  EXPECT_GT(sink, 0.0);
}

}  // namespace
}  // namespace gyrorts::geo
