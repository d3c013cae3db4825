// track_analysis.cpp: RMSE, relative RMSE, covariance about the truth, ellipse and gyro error.
#include "service/analysis/track_analysis.hpp"

#include "geo/angles.hpp"
#include "geo/statistics.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace gyrorts::service {

track_analysis analyse_track(std::string target, std::span<const geo::grid_point> positions,
                             const geo::grid_point& truth, const geo::grid_point& control_point) {
  if (positions.empty()) throw std::invalid_argument("no fixes of target " + target);
  track_analysis a;
  a.target = std::move(target);
  a.n = positions.size();
  const auto axes = geo::rmse_per_axis(positions, truth);
  a.rmse_east = axes.east;
  a.rmse_north = axes.north;
  a.rmse_height = axes.height;
  a.rmse_3d = axes.total;
  // The paper's "distance from BS1" is the distance of the target from the control point.
  a.distance_from_control_point = std::sqrt(std::pow(truth.northing - control_point.northing, 2) +
                                            std::pow(truth.easting - control_point.easting, 2) +
                                            std::pow(truth.height - control_point.height, 2));
  a.relative_rmse = geo::relative_rmse(a.rmse_3d, a.distance_from_control_point);
  const Eigen::Matrix2d q = geo::covariance_about_truth(positions, truth);
  a.covariance = {q(0, 0), q(1, 1), q(0, 1)};
  const auto ellipse = geo::error_ellipse_of(q);
  a.ellipse_major = ellipse.major;
  a.ellipse_minor = ellipse.minor;
  a.ellipse_phi = ellipse.phi;
  a.gyro_error_arcsec =
      geo::rad_to_arcsec(geo::gyro_error_estimate(ellipse.major, a.distance_from_control_point));
  return a;
}

nlohmann::json to_json(const track_analysis& a) {
  return {{"target", a.target},
          {"n", a.n},
          {"rmse_east", a.rmse_east},
          {"rmse_north", a.rmse_north},
          {"rmse_height", a.rmse_height},
          {"rmse_3d", a.rmse_3d},
          {"relative_rmse", a.relative_rmse},
          {"distance_from_control_point", a.distance_from_control_point},
          {"covariance",
           {{"northing", a.covariance[0]},
            {"easting", a.covariance[1]},
            {"northing_easting", a.covariance[2]}}},
          {"ellipse",
           {{"major", a.ellipse_major}, {"minor", a.ellipse_minor}, {"phi_rad", a.ellipse_phi}}},
          {"gyro_error_arcsec", a.gyro_error_arcsec}};
}

}  // namespace gyrorts::service
