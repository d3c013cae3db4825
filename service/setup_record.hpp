// setup_record.hpp: one station set-up (backsight or free station), as stored and served.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

namespace gyrorts::service {

struct setup_record {
  std::int64_t id = 0;  // assigned by the station (unique per station, increasing)
  std::string station;
  std::chrono::system_clock::time_point t;
  double northing = 0.0;
  double easting = 0.0;
  double height = 0.0;
  double omega = 0.0;                   // grid azimuth of the circle's zero, rad
  double convergence = 0.0;             // meridian convergence at the station, rad
  double gyro_constant = 0.0;           // rad
  std::array<double, 16> covariance{};  // 4x4 row-major over (northing, easting, height, omega)
  std::string method;          // "backsight", "free_station" (no gyro) or "free_station_gyro"
  std::string residuals_json;  // per control point residuals, JSON array text
  double sigma0 = 0.0;         // a-posteriori sigma of unit weight (1 for a backsight)
  std::string quality;         // "ok", or the name of the suspect control point test failed
  // The face at this set-up, JSON object text (service/station/face.hpp): the displacement from
  // the previous set-up (advance and creep) and the corridors' anchors; "{}" when none.
  std::string face_json = "{}";
  // What the set-up used: the stored version of the control point list (0: not known, no
  // database) and the gyro calibration whose constant it took (0: the configured
  // gyro_constant_arcsec).
  std::int64_t control_points_version = 0;
  std::int64_t gyro_calibration = 0;
};

}  // namespace gyrorts::service
