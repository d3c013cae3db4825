// site_rows_of.cpp: configuration to site rows.
#include "service/records/site_rows_of.hpp"

namespace gyrorts::service::records {

std::vector<store::control_point_row> control_point_rows(
    const std::vector<control_point_config>& list) {
  std::vector<store::control_point_row> out;
  for (const auto& cp : list) {
    store::control_point_row r;
    r.id = cp.id;
    r.northing = cp.northing;
    r.easting = cp.easting;
    r.height = cp.height;
    r.sigma_northing = cp.sigma.northing;
    r.sigma_easting = cp.sigma.easting;
    r.sigma_height = cp.sigma.height;
    r.prism_constant = cp.prism_constant;
    r.reflector_height = cp.reflector_height;
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<store::target_row> target_rows(const std::vector<target_config>& list) {
  std::vector<store::target_row> out;
  for (const auto& t : list) {
    const auto j = to_json(t);
    store::target_row r;
    r.id = t.id;
    r.prism_constant = t.prism_constant;
    r.reflector_height = t.reflector_height;
    // Where the first search points (the expected position), when configured.
    r.search_window_json =
        j.contains("expected") ? nlohmann::json{{"expected", j["expected"]}}.dump() : "{}";
    r.region_json = j["region"].dump();
    out.push_back(std::move(r));
  }
  return out;
}

store::site_rows site_rows_of(const service_config& config) {
  store::site_rows s;
  s.site.id = config.site.id;
  s.site.crs = config.site.crs;
  s.site.lat_deg = config.site.lat_deg;
  s.site.lon_deg = config.site.lon_deg;
  s.site.mean_height = config.site.mean_height;
  s.site.geoid_separation = config.site.geoid_separation;
  for (const auto& st : config.stations) {
    const auto& in = st.instrument;
    store::instrument_row i;
    i.id = st.id;
    i.transport = in.transport;
    i.address = in.transport == "serial" ? in.device : in.host + ":" + std::to_string(in.port);
    i.angle_sigma_arcsec = in.angle_sigma_arcsec;
    i.distance_sigma_mm = in.distance_sigma_mm;
    i.distance_sigma_ppm = in.distance_sigma_ppm;
    i.latency_ms = static_cast<double>(in.latency.count());
    s.instruments.push_back(std::move(i));
    store::station_row r;
    r.id = st.id;
    r.instrument = st.id;
    r.approx_northing = st.approx_northing;
    r.approx_easting = st.approx_easting;
    r.approx_height = st.approx_height;
    r.instrument_height = st.instrument_height;
    s.stations.push_back(std::move(r));
  }
  s.control_points = control_point_rows(config.control_points);
  s.targets = target_rows(config.targets);
  return s;
}

nlohmann::json list_json(const std::vector<control_point_config>& list) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& cp : list) out.push_back(to_json(cp));
  return out;
}

nlohmann::json list_json(const std::vector<target_config>& list) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& t : list) out.push_back(to_json(t));
  return out;
}

std::vector<std::pair<std::string, std::string>> used_control_points(const service_config& config) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : config.stations)
    for (const auto& id : s.control_points) out.emplace_back(s.id, id);
  return out;
}

std::vector<std::pair<std::string, std::string>> used_targets(const service_config& config) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : config.stations)
    for (const auto& id : s.targets) out.emplace_back(s.id, id);
  return out;
}

}  // namespace gyrorts::service::records
