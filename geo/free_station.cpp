// free_station.cpp: Gauss-Markov free station over reduced sights (hz, grid distance, height).
#include "geo/free_station.hpp"

#include "geo/angles.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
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

model_row model(const Eigen::Vector4d& x, const grid_point& cp) {
  const double dn = cp.northing - x(0);
  const double de = cp.easting - x(1);
  const double d2 = dn * dn + de * de;
  const double d = std::sqrt(d2);
  if (!(d > 1e-6)) throw std::invalid_argument("free station: a control point at the station");
  model_row m;
  m.f << std::atan2(de, dn) - x(3), d, cp.height - x(2);
  m.a << de / d2, -dn / d2, 0.0, -1.0,  //
      -dn / d, -de / d, 0.0, 0.0,       //
      0.0, 0.0, -1.0, 0.0;
  m.b = -m.a.leftCols<3>();
  return m;
}

// Start values: a rotation-only fit of the instrument-frame points onto the grid points.
Eigen::Vector4d approximate(std::span<const control_sight> sights, const std::vector<reduced>& r) {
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
  if (std::hypot(dot, cross) < 1e-6) {
    throw std::invalid_argument("free station: control points too close together to orient");
  }
  const double omega = std::atan2(cross, dot);
  const Eigen::Vector2d rotated(
      std::cos(omega) * local_mean.x() - std::sin(omega) * local_mean.y(),
      std::sin(omega) * local_mean.x() + std::cos(omega) * local_mean.y());
  const Eigen::Vector2d station = grid_mean - rotated;
  return {station.x(), station.y(), height, omega};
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

free_station_result solve_free_station(std::span<const control_sight> sights,
                                       double instrument_height, const reduction_params& params,
                                       const sigma_model& sigma,
                                       const free_station_options& options) {
  if (sights.empty()) throw std::invalid_argument("free station: no control sights");
  free_station_result result;
  if (sights.size() == 1) {
    if (!options.gyro_omega) {
      throw std::invalid_argument("free station: one control point needs a gyro omega");
    }
    const control_sight& s = sights.front();
    result.setup =
        backsight_setup(s.control_point, s.observation, instrument_height, s.reflector_height,
                        *options.gyro_omega, params, sigma, s.control_point_cov);
    result.residuals.push_back({s.id});
    result.backsight_only = true;
    return result;
  }

  const std::size_t k = sights.size();
  const bool gyro = options.gyro_omega.has_value();
  const auto rows = static_cast<Eigen::Index>(3 * k + (gyro ? 1 : 0));
  std::vector<reduced> red;
  red.reserve(k);
  for (const control_sight& s : sights)
    red.push_back(reduce_sight(s, instrument_height, params, sigma));

  Eigen::Vector4d x = approximate(sights, red);
  if (gyro) x(3) = *options.gyro_omega;  // the gyro is the better start for omega
  Eigen::MatrixXd a(rows, 4);
  Eigen::VectorXd w(rows);
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(rows, rows);
  const auto linearise = [&] {
    for (std::size_t i = 0; i < k; ++i) {
      const model_row m = model(x, sights[i].control_point);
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
  };

  Eigen::MatrixXd p;
  Eigen::Matrix4d n_inv;
  for (int iter = 0; iter < std::max(1, options.max_iterations); ++iter) {
    linearise();
    p = q.llt().solve(Eigen::MatrixXd::Identity(rows, rows));
    const Eigen::Matrix4d n = a.transpose() * p * a;
    const Eigen::LLT<Eigen::Matrix4d> llt(n);
    if (llt.info() != Eigen::Success)
      throw std::invalid_argument("free station: singular geometry");
    const Eigen::Vector4d dx = llt.solve(a.transpose() * p * w);
    x += dx;
    n_inv = llt.solve(Eigen::Matrix4d::Identity());
    if (dx.head<3>().norm() < 1e-9 && std::abs(dx(3)) < 1e-12) break;
  }
  linearise();  // residuals at the solution: e = l - f(x)
  p = q.llt().solve(Eigen::MatrixXd::Identity(rows, rows));
  n_inv = (a.transpose() * p * a).llt().solve(Eigen::Matrix4d::Identity());

  result.setup.station = {x(0), x(1), x(2)};
  result.setup.omega = normalize_2pi(x(3));
  result.setup.covariance = n_inv;
  result.setup.instrument_height = instrument_height;
  result.degrees_of_freedom = static_cast<int>(rows) - 4;
  const double vtpv = w.dot(p * w);
  result.sigma0 = result.degrees_of_freedom > 0 ? std::sqrt(vtpv / result.degrees_of_freedom) : 1.0;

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
        result.suspect = s.id;
      }
    }
    result.residuals.push_back(std::move(s));
  }
  if (gyro) {
    result.gyro_residual = w(rows - 1);
    result.gyro_w = w_test(rows - 1);
    if (pqp(rows - 1, rows - 1) > 1e-30) {
      const double margin =
          result.gyro_w * result.gyro_w / chi_square_quantile(options.test_probability, 1);
      if (margin > worst) result.suspect = "gyro";
    }
  }
  return result;
}

}  // namespace gyrorts::geo
