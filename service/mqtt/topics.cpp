// topics.cpp: topic names and the checks of their levels.
#include "service/mqtt/topics.hpp"

namespace gyrorts::service::mqtt {

topic_names::topic_names(std::string prefix, std::string site)
    : base_(std::move(prefix) + "/" + std::move(site) + "/") {}

std::string topic_names::fix(std::string_view station) const {
  return base_ + std::string(station) + "/fix";
}
std::string topic_names::target(std::string_view target) const {
  return base_ + std::string(target_level) + "/" + std::string(target);
}
std::string topic_names::state(std::string_view station) const {
  return base_ + std::string(station) + "/state";
}
std::string topic_names::status(std::string_view station) const {
  return base_ + std::string(station) + "/status";
}
std::string topic_names::service_status() const {
  return base_ + std::string(service_level) + "/status";
}
std::string topic_names::site_filter() const {
  return base_ + "#";
}

std::string topic_level_problem(std::string_view level) {
  if (level.empty()) return "must not be empty";
  if (level.size() > 256) return "must be at most 256 bytes";
  for (const char c : level) {
    if (c == '/') return "must not contain '/' (it is one level of an MQTT topic)";
    if (c == '+' || c == '#') return "must not contain the MQTT wildcards '+' and '#'";
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return "must not contain control characters";
  }
  return {};
}

std::string topic_prefix_problem(std::string_view prefix) {
  if (prefix.empty()) return "must not be empty";
  std::size_t start = 0;
  for (;;) {
    const auto slash = prefix.find('/', start);
    const auto level =
        prefix.substr(start, slash == std::string_view::npos ? slash : slash - start);
    if (auto p = topic_level_problem(level); !p.empty())
      return level.empty() ? "must not have an empty level (a leading, trailing or double '/')"
                           : "has a level that " + p;
    if (slash == std::string_view::npos) return {};
    start = slash + 1;
  }
}

std::string_view status_of_state(std::string_view state) {
  return state == "disconnected" ? "offline" : "online";
}

}  // namespace gyrorts::service::mqtt
