// topics.hpp: the MQTT topic names of a site ({prefix}/{site}/{station}/fix ...) and their rules.
#pragma once

#include <string>
#include <string_view>

namespace gyrorts::service::mqtt {

// The level of the service's own status topic; no station may take it.
inline constexpr std::string_view service_level = "service";
// The level of the fused tracks' topics ({prefix}/{site}/target/{id}); no station may take it.
inline constexpr std::string_view target_level = "target";

class topic_names {
 public:
  topic_names(std::string prefix, std::string site);
  std::string fix(std::string_view station) const;     // each fix
  std::string state(std::string_view station) const;   // each state change, retained
  std::string status(std::string_view station) const;  // online/offline, retained
  std::string service_status() const;                  // online/offline, retained, the will
  std::string target(std::string_view target) const;   // each fix of a target's fused track
  // What a consumer subscribes to for the whole site: {prefix}/{site}/#.
  std::string site_filter() const;

 private:
  std::string base_;  // {prefix}/{site}/
};

// Why `level` cannot be one level of a topic name (empty, holds '/', '+', '#' or a control
// character, or longer than 256 bytes), or "" when it can.
std::string topic_level_problem(std::string_view level);
// Why `prefix` cannot start the topics (levels separated by '/', each one as above), or "".
std::string topic_prefix_problem(std::string_view prefix);

// The status a station's state gives it: "offline" while it has no instrument link
// ("disconnected"), "online" otherwise.
std::string_view status_of_state(std::string_view state);

}  // namespace gyrorts::service::mqtt
