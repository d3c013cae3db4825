// free_station.cpp: Gauss-Markov free station over reduced sights (hz, grid distance, height).
#include "geo/free_station.hpp"

#include "geo/angles.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace gyrorts::geo {

namespace {

// A sight reduced to (hz, grid distance, height difference of the marks) with its covariance
// (observations and control point, the latter mapped through the model at the current estimate).
struct reduced {
  Eigen::Vector3d l;
  Eigen::Matrix3d obs_cov;
};

reduced reduce_sight(const control_sight& sight, double instrument_height,
                     const reduction_params& params, const sigma_model& sigma) {
  const polar_observation& o = sight.observation;
  const double g = grid_reduction_factor(params);
  const double c = (1.0 - params.refraction_k) / params.earth_radius;
  const double sin_v = std::sin(o.v);
  const double cos_v = std::cos(o.v);
  const double d = o.slope * sin_v;
  reduced out;
  out.l << o.hz, g * d,
      height_difference(o.slope, o.v, instrument_height, sight.reflector_height, params);
  Eigen::Matrix3d j;
  j << 1.0, 0.0, 0.0,                       //
      0.0, g * o.slope * cos_v, g * sin_v,  //
      0.0, -o.slope * sin_v + c * d * o.slope * cos_v, cos_v + c * d * sin_v;
  const double sa2 = sigma.angle * sigma.angle;
  const double sd = sigma.sigma_distance(o.slope);
  out.obs_cov = j * Eigen::Vector3d(sa2, sa2, sd * sd).asDiagonal() * j.transpose();
  return out;
}

// Model values and their Jacobians with respect to x = (N, E, H, omega) and the control point.
struct model_row {
  Eigen::Vector3d f;
  Eigen::Matrix<double, 3, 4> a;
  Eigen::Matrix3d b;
};

std::optional<model_row> model(const Eigen::Vector4d& x, const grid_point& cp) {
  const double dn = cp.northing - x(0);
  const double de = cp.easting - x(1);
  const double d2 = dn * dn + de * de;
  const double d = std::sqrt(d2);
  if (!(d > 1e-6)) return std::nullopt;  // a control point at the station
  model_row m;
  m.f << std::atan2(de, dn) - x(3), d, cp.height - x(2);
  m.a << de / d2, -dn / d2, 0.0, -1.0,  //
      -dn / d, -de / d, 0.0, 0.0,       //
      0.0, 0.0, -1.0, 0.0;
  m.b = -m.a.leftCols<3>();
  return m;
}

// Start values: a rotation-only fit of the instrument-frame points onto the grid points.
result<Eigen::Vector4d> approximate(std::span<const control_sight> sights,
                                    const std::vector<reduced>& r) {
  Eigen::Vector2d local_mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d grid_mean = Eigen::Vector2d::Zero();
  double height = 0.0;
  const double n = static_cast<double>(sights.size());
  std::vector<Eigen::Vector2d> local(sights.size());
  for (std::size_t i = 0; i < sights.size(); ++i) {
    local[i] = r[i].l(1) * Eigen::Vector2d(std::cos(r[i].l(0)), std::sin(r[i].l(0)));
    local_mean += local[i] / n;
    grid_mean +=
        Eigen::Vector2d(sights[i].control_point.northing, sights[i].control_point.easting) / n;
    height += (sights[i].control_point.height - r[i].l(2)) / n;
  }
  double dot = 0.0;
  double cross = 0.0;
  for (std::size_t i = 0; i < sights.size(); ++i) {
    const Eigen::Vector2d p = local[i] - local_mean;
    const Eigen::Vector2d q =
        Eigen::Vector2d(sights[i].control_point.northing, sights[i].control_point.easting) -
        grid_mean;
    dot += p.dot(q);
    cross += p.x() * q.y() - p.y() * q.x();
  }
  // (Eigen's vectors convert from anything, so the result's alternative is named.)
  if (!(std::hypot(dot, cross) >= 1e-6)) {
    return result<Eigen::Vector4d>(boost::system::in_place_error,
                                   make_error_code(errc::points_too_close));
  }
  const double omega = std::atan2(cross, dot);
  const Eigen::Vector2d rotated(
      std::cos(omega) * local_mean.x() - std::sin(omega) * local_mean.y(),
      std::sin(omega) * local_mean.x() + std::cos(omega) * local_mean.y());
  const Eigen::Vector2d station = grid_mean - rotated;
  return result<Eigen::Vector4d>(boost::system::in_place_value,
                                 Eigen::Vector4d(station.x(), station.y(), height, omega));
}

struct group_test {
  double value = 0.0;
  int dof = 0;
};

// u^T M^+ u with M symmetric positive semi-definite (its null space is not testable).
group_test test_group(const Eigen::Vector3d& u, const Eigen::Matrix3d& m) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  const double largest = eig.eigenvalues().maxCoeff();
  group_test out;
  if (!(largest > 0.0)) return out;
  for (int j = 0; j < 3; ++j) {
    const double lambda = eig.eigenvalues()(j);
    if (lambda <= 1e-9 * largest) continue;
    const double c = eig.eigenvectors().col(j).dot(u);
    out.value += c * c / lambda;
    ++out.dof;
  }
  return out;
}

double chi_square_cdf(double x, int dof) {
  if (x <= 0.0) return 0.0;
  switch (dof) {
    case 1:
      return std::erf(std::sqrt(x / 2.0));
    case 2:
      return 1.0 - std::exp(-x / 2.0);
    case 3:
      return std::erf(std::sqrt(x / 2.0)) - std::sqrt(2.0 * x / pi) * std::exp(-x / 2.0);
    default:
      throw std::invalid_argument("chi-square quantile: 1, 2 or 3 degrees of freedom");
  }
}

}  // namespace

double chi_square_quantile(double probability, int dof) {
  if (!(probability > 0.0 && probability < 1.0)) {
    throw std::invalid_argument("chi-square quantile: probability must be in (0, 1)");
  }
  double lo = 0.0;
  double hi = 1.0;
  while (chi_square_cdf(hi, dof) < probability) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_cdf(mid, dof) < probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double sight_residual::max_abs_w() const {
  return std::max({std::abs(w_hz), std::abs(w_distance), std::abs(w_height)});
}

result<free_station_result> solve_free_station(std::span<const control_sight> sights,
                                               double instrument_height,
                                               const reduction_params& params,
                                               const sigma_model& sigma,
                                               const free_station_options& options) {
  if (sights.empty()) return make_error_code(errc::no_sights);
  free_station_result solution;
  if (sights.size() == 1) {
    if (!options.gyro_omega) return make_error_code(errc::needs_gyro_omega);
    const control_sight& s = sights.front();
    solution.setup =
        backsight_setup(s.control_point, s.observation, instrument_height, s.reflector_height,
                        *options.gyro_omega, params, sigma, s.control_point_cov);
    solution.residuals.push_back({s.id});
    solution.backsight_only = true;
    return solution;
  }

  const std::size_t k = sights.size();
  const bool gyro = options.gyro_omega.has_value();
  const auto rows = static_cast<Eigen::Index>(3 * k + (gyro ? 1 : 0));
  std::vector<reduced> red;
  red.reserve(k);
  for (const control_sight& s : sights)
    red.push_back(reduce_sight(s, instrument_height, params, sigma));

  const auto start = approximate(sights, red);
  if (!start) return start.error();
  Eigen::Vector4d x = *start;
  if (gyro) x(3) = *options.gyro_omega;  // the gyro is the better start for omega
  Eigen::MatrixXd a(rows, 4);
  Eigen::VectorXd w(rows);
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(rows, rows);
  // False when a control point lies at the current estimate of the station.
  const auto linearise = [&] {
    for (std::size_t i = 0; i < k; ++i) {
      const auto found = model(x, sights[i].control_point);
      if (!found) return false;
      const model_row& m = *found;
      const auto r0 = static_cast<Eigen::Index>(3 * i);
      a.block<3, 4>(r0, 0) = m.a;
      w.segment<3>(r0) = red[i].l - m.f;
      w(r0) = angle_difference(red[i].l(0), m.f(0));
      q.block<3, 3>(r0, r0) = red[i].obs_cov + m.b * sights[i].control_point_cov * m.b.transpose();
    }
    if (gyro) {
      a.row(rows - 1) << 0.0, 0.0, 0.0, 1.0;
      w(rows - 1) = angle_difference(*options.gyro_omega, x(3));
      q(rows - 1, rows - 1) = sigma.gyro * sigma.gyro;
    }
    return true;
  };

  Eigen::MatrixXd p;
  Eigen::Matrix4d n_inv;
  for (int iter = 0; iter < std::max(1, options.max_iterations); ++iter) {
    if (!linearise()) return make_error_code(errc::control_point_at_station);
    p = q.llt().solve(Eigen::MatrixXd::Identity(rows, rows));
    const Eigen::Matrix4d n = a.transpose() * p * a;
    const Eigen::LLT<Eigen::Matrix4d> llt(n);
    if (llt.info() != Eigen::Success) return make_error_code(errc::singular_geometry);
    const Eigen::Vector4d dx = llt.solve(a.transpose() * p * w);
    if (!dx.allFinite()) return make_error_code(errc::singular_geometry);
    x += dx;
    n_inv = llt.solve(Eigen::Matrix4d::Identity());
    if (dx.head<3>().norm() < 1e-9 && std::abs(dx(3)) < 1e-12) break;
  }
  // Residuals at the solution: e = l - f(x).
  if (!linearise()) return make_error_code(errc::control_point_at_station);
  p = q.llt().solve(Eigen::MatrixXd::Identity(rows, rows));
  n_inv = (a.transpose() * p * a).llt().solve(Eigen::Matrix4d::Identity());

  solution.setup.station = {x(0), x(1), x(2)};
  solution.setup.omega = normalize_2pi(x(3));
  solution.setup.covariance = n_inv;
  solution.setup.instrument_height = instrument_height;
  solution.degrees_of_freedom = static_cast<int>(rows) - 4;
  const double vtpv = w.dot(p * w);
  solution.sigma0 =
      solution.degrees_of_freedom > 0 ? std::sqrt(vtpv / solution.degrees_of_freedom) : 1.0;

  // Baarda's w for correlated observations, w_j = (P e)_j / sqrt((P Q_ee P)_jj), and the group
  // test of each sight over its three observations.
  const Eigen::MatrixXd q_ee = q - a * n_inv * a.transpose();
  const Eigen::VectorXd pe = p * w;
  const Eigen::MatrixXd pqp = p * q_ee * p;
  const auto w_test = [&](Eigen::Index j) {
    return pqp(j, j) > 1e-30 ? pe(j) / std::sqrt(pqp(j, j)) : 0.0;
  };
  double worst = 1.0;  // margin T / critical of the worst failing test
  for (std::size_t i = 0; i < k; ++i) {
    const auto r0 = static_cast<Eigen::Index>(3 * i);
    sight_residual s{sights[i].id, w(r0),          w(r0 + 1),     w(r0 + 2),
                     w_test(r0),   w_test(r0 + 1), w_test(r0 + 2)};
    const group_test g = test_group(pe.segment<3>(r0), pqp.block<3, 3>(r0, r0));
    s.test = g.value;
    s.test_dof = g.dof;
    if (g.dof > 0) {
      const double margin = g.value / chi_square_quantile(options.test_probability, g.dof);
      s.failed = margin > 1.0;
      if (margin > worst) {
        worst = margin;
        solution.suspect = s.id;
      }
    }
    solution.residuals.push_back(std::move(s));
  }
  if (gyro) {
    solution.gyro_residual = w(rows - 1);
    solution.gyro_w = w_test(rows - 1);
    if (pqp(rows - 1, rows - 1) > 1e-30) {
      const double margin =
          solution.gyro_w * solution.gyro_w / chi_square_quantile(options.test_probability, 1);
      if (margin > worst) solution.suspect = "gyro";
    }
  }
  return solution;
}

}  // namespace gyrorts::geo
