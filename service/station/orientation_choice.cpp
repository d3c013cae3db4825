// orientation_choice.cpp: the rule choosing the gyro or the control points for a set-up.
#include "service/station/orientation_choice.hpp"

#include <cstdio>

namespace gyrorts::service {

namespace {
std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}
}  // namespace

orientation_choice choose_orientation(const orientation_inputs& in) {
  using by = orientation_by;
  const auto& p = in.policy;
  const std::string n = std::to_string(in.control_points);
  if (!in.gyro)
    return {by::control_points, "no gyro: the orientation comes from the control points"};
  if (in.control_points < 2)
    return {by::gyro, "north seek: one control point gives the position, not the orientation"};
  if (p.north_seek == "always") return {by::gyro, "north seek: resetup.north_seek is \"always\""};
  if (!in.north_seek_since_start)
    return {by::gyro,
            "north seek: the first set-up since the start runs the gyro, a check on the " + n +
                " control points"};
  if (in.control_points_failed)
    return {by::gyro,
            "north seek: the control points did not suffice without the gyro (fewer "
            "than two registered)"};
  if (p.gyro_check_every_setups > 0 && in.setups_without_gyro + 1 >= p.gyro_check_every_setups)
    return {by::gyro, "north seek: the scheduled check every " +
                          std::to_string(p.gyro_check_every_setups) + " set-ups (" +
                          std::to_string(in.setups_without_gyro) + " without the gyro since)"};
  if (p.gyro_check_every_hours > 0 && in.hours_since_north_seek &&
      *in.hours_since_north_seek >= p.gyro_check_every_hours)
    return {by::gyro, "north seek: the scheduled check every " + number(p.gyro_check_every_hours) +
                          " h (the last was " + number(*in.hours_since_north_seek) + " h ago)"};
  return {by::control_points,
          "no north seek: free station on the " + n + " control points, the gyro is not needed"};
}

}  // namespace gyrorts::service
