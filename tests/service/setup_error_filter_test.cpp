// setup_error_filter_test.cpp: the fused filter with the stations' set-up errors as states, on
// fixes made by geo::compute_fix from set-ups whose errors are drawn from their own covariance: its
// first covariance is the fix's, one station's set-up error is never averaged away, and two
// stations seeing one moving prism estimate each other's orientation error.
#include "service/fusion/setup_error_filter.hpp"

#include "geo/angles.hpp"
#include "geo/polar.hpp"
#include "geo/reductions.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <cstdio>
#include <random>

namespace gyrorts::service::fusion {
namespace {

const Eigen::Vector3d tailgate{4374016.4725, 482805.4689, -467.96};
const Eigen::Vector3d headgate{4374250.2993, 482940.4689, -462.56};
// The shearer's path: 3.5 m in front of the stations' line, along grid azimuth 30 deg.
const double face_azimuth = geo::deg_to_rad(30.0);
const Eigen::Vector3d path_start{4374001.7321 + 0.0, 482801.0, -470.0};

Eigen::Vector3d on_path(double u) {
  return path_start + u * Eigen::Vector3d(std::cos(face_azimuth), std::sin(face_azimuth), 0.01);
}

// A set-up's covariance over (N, E, H, omega): marks to sigma_mark, omega to sigma_omega.
Eigen::Matrix4d setup_covariance(double sigma_mark, double sigma_omega) {
  Eigen::Vector4d d(sigma_mark * sigma_mark, sigma_mark * sigma_mark, sigma_mark * sigma_mark,
                    sigma_omega * sigma_omega);
  return d.asDiagonal();
}

// One station: its true mark and orientation, and the set-up it believes in (its error drawn from
// the set-up's covariance).
struct simulated_station {
  std::string id;
  geo::station_setup truth;
  geo::station_setup believed;
  std::int64_t setup_id = 1;
};

simulated_station make_station(const std::string& id, const Eigen::Vector3d& mark, double omega,
                               const Eigen::Matrix4d& cov, std::mt19937& rng) {
  simulated_station s;
  s.id = id;
  s.truth.station = {mark.x(), mark.y(), mark.z()};
  s.truth.omega = omega;
  s.truth.instrument_height = 0.25;
  s.believed = s.truth;
  s.believed.covariance = cov;
  const Eigen::Matrix4d l = cov.llt().matrixL();
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector4d e = l * Eigen::Vector4d(n(rng), n(rng), n(rng), n(rng));
  s.believed.station.northing += e(0);
  s.believed.station.easting += e(1);
  s.believed.station.height += e(2);
  s.believed.omega += e(3);
  return s;
}

const geo::reduction_params reduction{};
geo::sigma_model sight_sigma() {
  geo::sigma_model s;
  s.angle = geo::arcsec_to_rad(1.0);
  s.distance_a = 0.001;
  s.distance_b_ppm = 1.5;
  return s;
}

// What the instrument reads sighting `target` from its true set-up, with the sight's noise; the
// fix it makes of it with the set-up it believes in.
filter_measurement sight(const simulated_station& s, const Eigen::Vector3d& target, double t,
                         std::mt19937& rng, geo::polar_fix* fix_out = nullptr) {
  const double dn = target.x() - s.truth.station.northing;
  const double de = target.y() - s.truth.station.easting;
  const auto sz =
      geo::slope_and_zenith_from_grid(std::hypot(dn, de), target.z() - s.truth.station.height,
                                      s.truth.instrument_height, 0.0, reduction);
  const auto sigma = sight_sigma();
  std::normal_distribution<double> n(0.0, 1.0);
  geo::polar_observation obs{geo::normalize_2pi(std::atan2(de, dn) - s.truth.omega), sz.zenith,
                             sz.slope};
  obs.hz += sigma.angle * n(rng);
  obs.v += sigma.angle * n(rng);
  obs.slope += sigma.sigma_distance(obs.slope) * n(rng);
  const auto pf = geo::compute_fix(s.believed, obs, 0.0, reduction, sigma);
  if (fix_out) *fix_out = pf;
  filter_measurement m;
  m.station = s.id;
  m.t = t;
  m.position = {pf.position.northing, pf.position.easting, pf.position.height};
  m.covariance = pf.covariance;
  m.observation_covariance = pf.observation_covariance;
  setup_prior p;
  p.id = s.setup_id;
  p.station = {s.believed.station.northing, s.believed.station.easting, s.believed.station.height};
  p.covariance = s.believed.covariance;
  m.setup = p;
  return m;
}

double horizontal_sigma(const Eigen::Matrix3d& c) {
  return std::sqrt(c(0, 0) + c(1, 1));
}

TEST(SetupErrorFilter, TheFirstFixsCovarianceIsTheFixsOwn) {
  std::mt19937 rng(1);
  auto a = make_station("a", tailgate, geo::deg_to_rad(217.3),
                        setup_covariance(0.002, geo::arcsec_to_rad(20.0)), rng);
  geo::polar_fix pf;
  const auto m = sight(a, on_path(150.0), 0.0, rng, &pf);
  setup_error_filter f;
  ASSERT_TRUE(f.update(m).accepted);
  // The marginal covariance of the target: the set-up's error turned by J plus the sight's, which
  // geo::compute_fix gave the fix.
  EXPECT_LT((f.position_covariance() - pf.covariance).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((f.position() - m.position).norm(), 1e-9);
  const auto e = f.setup_error_of("a");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->setup, 1);
  EXPECT_LT((e->covariance - a.believed.covariance).cwiseAbs().maxCoeff(), 1e-18);
}

TEST(SetupErrorFilter, OneStationsSetUpErrorIsNotAveragedAway) {
  std::mt19937 rng(2);
  const double sigma_omega = geo::arcsec_to_rad(20.0);
  auto a = make_station("a", tailgate, geo::deg_to_rad(217.3), setup_covariance(0.002, sigma_omega),
                        rng);
  setup_error_filter_params params;
  params.process_noise = 1e-6;  // a target at rest
  setup_error_filter f(params);
  setup_error_filter independent(params);
  const Eigen::Vector3d target = on_path(150.0);
  geo::polar_fix first;
  for (int i = 0; i < 400; ++i) {
    auto m = sight(a, target, 0.05 * i, rng, i == 0 ? &first : nullptr);
    ASSERT_TRUE(f.update(m).accepted) << i;
    m.setup.reset();
    independent.update(m);
  }
  // The set-up's share of the first fix's covariance (J C J^T): 400 fixes of one set-up leave it.
  const double setup_part =
      std::sqrt(horizontal_sigma(first.covariance) * horizontal_sigma(first.covariance) -
                horizontal_sigma(first.observation_covariance) *
                    horizontal_sigma(first.observation_covariance));
  EXPECT_GT(horizontal_sigma(f.position_covariance()), 0.99 * setup_part);
  // Taking each fix's whole covariance as its own noise shrinks it, wrongly, as the end of a
  // straight line fitted to 400 points: by 2 / sqrt(400) = 0.1.
  EXPECT_LT(horizontal_sigma(independent.position_covariance()), 0.15 * setup_part);
  // Nothing of a single station's set-up error is learnt.
  EXPECT_NEAR(std::sqrt(f.setup_error_of("a")->covariance(3, 3)), sigma_omega, 0.01 * sigma_omega);
}

// Two stations at the ends of a 270 m face see the shearer over 180 m of its path; the errors of
// their orientations (20" each) and marks (2 mm) are drawn from their covariance. Over many seeds:
// the orientation errors come out within their estimated sigma (normalised error of mean square
// about 1), that sigma far under the set-ups' own, and the fused position within its covariance.
TEST(SetupErrorFilter, TwoStationsOnOnePrismEstimateEachOthersOrientation) {
  const double sigma_omega = geo::arcsec_to_rad(20.0);
  const Eigen::Matrix4d cov = setup_covariance(0.002, sigma_omega);
  double omega_nees = 0.0, position_nees = 0.0, sigma_after = 0.0;
  int n_omega = 0, n_position = 0;
  constexpr int seeds = 16;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937 rng(static_cast<std::mt19937::result_type>(100 + seed));
    auto a = make_station("a", tailgate, geo::deg_to_rad(217.3), cov, rng);
    auto b = make_station("b", headgate, geo::deg_to_rad(63.8), cov, rng);
    setup_error_filter f;
    // 0.25 m/s from u = 60 m to u = 240 m, each station at 2 Hz.
    for (int i = 0; i < 1440; ++i) {
      const double t = 0.5 * i;
      const Eigen::Vector3d target = on_path(60.0 + 0.25 * t);
      for (auto* s : {&a, &b}) f.update(sight(*s, target, t, rng));
      if (i % 72 == 71) {
        const Eigen::Vector3d e = f.position() - target;
        position_nees += e.dot(f.position_covariance().ldlt().solve(e));
        ++n_position;
      }
    }
    for (const auto* s : {&a, &b}) {
      const auto est = f.setup_error_of(s->id);
      ASSERT_TRUE(est);
      const double truth = s->believed.omega - s->truth.omega;
      const double e = est->error(3) - truth;
      omega_nees += e * e / est->covariance(3, 3);
      ++n_omega;
      sigma_after += std::sqrt(est->covariance(3, 3));
    }
  }
  omega_nees /= n_omega;
  position_nees /= n_position;
  sigma_after /= n_omega;
  std::printf("orientation: NEES %.2f, sigma %.1f\" (set-ups' 20\"); position: NEES %.2f\n",
              omega_nees, geo::rad_to_arcsec(sigma_after), position_nees);
  // chi-square: a mean of 32 normalised squares lies in 0.43..1.95 with 99.9 % confidence; the
  // position's (3 degrees of freedom, 320 samples, correlated within a seed) near 3.
  EXPECT_GT(omega_nees, 0.4);
  EXPECT_LT(omega_nees, 2.0);
  EXPECT_GT(position_nees, 1.5);
  EXPECT_LT(position_nees, 4.5);
  EXPECT_LT(sigma_after, sigma_omega / 3.0) << geo::rad_to_arcsec(sigma_after) << "\"";
}

TEST(SetupErrorFilter, ANewSetUpStartsItsErrorAgain) {
  std::mt19937 rng(3);
  const Eigen::Matrix4d cov = setup_covariance(0.002, geo::arcsec_to_rad(20.0));
  auto a = make_station("a", tailgate, geo::deg_to_rad(217.3), cov, rng);
  auto b = make_station("b", headgate, geo::deg_to_rad(63.8), cov, rng);
  setup_error_filter f;
  for (int i = 0; i < 2000; ++i) {
    const double t = 0.1 * i;
    for (auto* s : {&a, &b}) f.update(sight(*s, on_path(60.0 + 0.25 * t), t, rng));
  }
  ASSERT_LT(f.setup_error_of("b")->covariance(3, 3), 0.25 * cov(3, 3));
  // Station b sets up again (a support advance), its orientation's error now 40" (2 sigma) from the
  // old one's: the filter must start b's error again, not go on from what it learnt.
  const double old_error = b.believed.omega - b.truth.omega;
  b = make_station("b", headgate + Eigen::Vector3d(-0.4, 0.7, 0.0), geo::deg_to_rad(64.1), cov,
                   rng);
  b.believed.omega = b.truth.omega + old_error + geo::arcsec_to_rad(40.0);
  b.setup_id = 2;
  f.update(sight(b, on_path(60.0 + 0.25 * 200.1), 200.1, rng));
  ASSERT_EQ(f.setup_error_of("b")->setup, 2);
  // a's estimate is kept.
  EXPECT_LT(f.setup_error_of("a")->covariance(3, 3), 0.25 * cov(3, 3));
  for (int i = 2002; i < 2600; ++i) {
    const double t = 0.1 * i;
    for (auto* s : {&a, &b}) f.update(sight(*s, on_path(60.0 + 0.25 * t), t, rng));
  }
  // The estimate follows the new set-up's own error, not the old one's.
  const auto e = f.setup_error_of("b");
  const double truth = b.believed.omega - b.truth.omega;
  EXPECT_LT(std::abs(e->error(3) - truth), 3.5 * std::sqrt(e->covariance(3, 3)))
      << geo::rad_to_arcsec(e->error(3)) << "\" against " << geo::rad_to_arcsec(truth) << "\"";
}

TEST(SetupErrorFilter, WithoutASetUpTheFixsCovarianceIsItsNoise) {
  setup_error_filter_params params;
  params.process_noise = 1e-6;
  setup_error_filter f(params);
  filter_measurement m;
  m.station = "a";
  m.position = {4374000.0, 482800.0, -470.0};
  m.covariance = Eigen::Matrix3d::Identity() * 1e-4;
  for (int i = 0; i < 4; ++i) {
    m.t = 0.1 * i;
    ASSERT_TRUE(f.update(m).accepted);
  }
  // Four independent fixes of 1 cm: the end of a straight line fitted to them, of variance
  // 2 (2n - 1) / (n (n + 1)) sigma^2 = 0.7 sigma^2 for n = 4 (the velocity's prior, 0.5 m/s
  // against the 0.045 m/s the fixes give, and the process noise change it by under 2 %).
  EXPECT_NEAR(f.position_covariance()(0, 0), 0.7e-4, 0.014e-4);
  EXPECT_FALSE(f.setup_error_of("a"));
}

TEST(SetupErrorFilter, AFixFarOutsideTheGateIsRejected) {
  std::mt19937 rng(4);
  auto a = make_station("a", tailgate, geo::deg_to_rad(217.3),
                        setup_covariance(0.002, geo::arcsec_to_rad(20.0)), rng);
  setup_error_filter f;
  for (int i = 0; i < 20; ++i)
    ASSERT_TRUE(f.update(sight(a, on_path(100.0), 0.1 * i, rng)).accepted);
  auto m = sight(a, on_path(100.0), 2.0, rng);
  m.position.x() += 0.5;
  const auto r = f.update(m);
  EXPECT_FALSE(r.accepted);
  EXPECT_GT(r.nis, geo::chi2_3dof_999);
}

}  // namespace
}  // namespace gyrorts::service::fusion
