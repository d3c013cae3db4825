// site_rows_of.hpp: the configuration's site, instruments, stations, control points and targets
// as the site tables' rows, and the two lists as the API serves them.
#pragma once

#include "service/config/config.hpp"
#include "service/store/site.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace gyrorts::service::records {

// Each station's instrument is a row of its own, with the station's id.
store::site_rows site_rows_of(const service_config& config);
std::vector<store::control_point_row> control_point_rows(
    const std::vector<control_point_config>& list);
std::vector<store::target_row> target_rows(const std::vector<target_config>& list);

nlohmann::json list_json(const std::vector<control_point_config>& list);
nlohmann::json list_json(const std::vector<target_config>& list);

// The ids the stations refer to, as (station, id).
std::vector<std::pair<std::string, std::string>> used_control_points(const service_config& config);
std::vector<std::pair<std::string, std::string>> used_targets(const service_config& config);

}  // namespace gyrorts::service::records
