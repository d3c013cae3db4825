// routes.cpp: the one route table and the segment-wise matcher.
#include "api/routes.hpp"

#include "api/analysis_handlers.hpp"
#include "api/handlers.hpp"

#include <array>

namespace gyrorts::api {

namespace http = boost::beast::http;

std::span<const route> routes() {
  static const std::array table{
      route{http::verb::get, "/health", access::open, "getHealth", handlers::health},
      route{http::verb::get, "/openapi.json", access::open, "getOpenApi", handlers::openapi},
      route{http::verb::get, "/metrics", access::read, "getMetrics", handlers::metrics},
      route{http::verb::get, "/stations", access::read, "listStations", handlers::stations},
      route{http::verb::get, "/stations/{id}", access::read, "getStation", handlers::station},
      route{http::verb::get, "/stations/{id}/events", access::read, "listStationEvents",
            handlers::station_events},
      route{http::verb::post, "/stations/{id}/commands", access::write, "postStationCommand",
            handlers::station_command},
      route{http::verb::post, "/stations/{id}/gyro_calibrations", access::write,
            "startGyroCalibration", handlers::start_gyro_calibration},
      route{http::verb::get, "/stations/{id}/gyro_calibrations", access::read,
            "listGyroCalibrations", handlers::list_gyro_calibrations},
      route{http::verb::post, "/stations/{id}/gyro_calibrations/{n}/accept", access::write,
            "acceptGyroCalibration", handlers::accept_gyro_calibration},
      route{http::verb::get, "/control_points", access::read, "getControlPoints",
            handlers::get_control_points},
      route{http::verb::put, "/control_points", access::write, "putControlPoints",
            handlers::put_control_points},
      route{http::verb::get, "/control_points/history", access::read, "listControlPointVersions",
            handlers::control_point_history},
      route{http::verb::get, "/targets", access::read, "getTargets", handlers::get_targets},
      route{http::verb::put, "/targets", access::write, "putTargets", handlers::put_targets},
      route{http::verb::get, "/targets/history", access::read, "listTargetVersions",
            handlers::target_history},
      route{http::verb::get, "/targets/{id}/track", access::read, "getTargetTrack",
            handlers::target_track},
      route{http::verb::get, "/setups", access::read, "listSetups", handlers::setups},
      route{http::verb::get, "/advances", access::read, "listAdvances", handlers::advances},
      route{http::verb::get, "/tracks", access::read, "getTracks", handlers::tracks},
      route{http::verb::get, "/analysis", access::read, "getAnalysis", handlers::analysis},
      route{http::verb::get, "/targets/{id}/availability", access::read, "getTargetAvailability",
            handlers::availability},
      route{http::verb::get, "/passes", access::read, "getPasses", handlers::passes},
      route{http::verb::get, "/plots/errors.svg", access::read, "getErrorPlot",
            handlers::plot_errors},
      route{http::verb::get, "/plots/scatter.svg", access::read, "getScatterPlot",
            handlers::plot_scatter},
      route{http::verb::get, "/plots/plan.svg", access::read, "getPlanPlot", handlers::plot_plan},
      route{http::verb::get, "/stream", access::read, "stream", nullptr},
  };
  return table;
}

namespace {

// Matches the pattern's segments against the request's; fills the {…} captures.
bool match_pattern(std::string_view pattern, std::span<const std::string> segments,
                   std::vector<std::string>& params) {
  params.clear();
  std::size_t index = 0;
  std::string_view rest = pattern.substr(1);
  for (;;) {
    const auto slash = rest.find('/');
    const std::string_view want = rest.substr(0, slash);
    if (index >= segments.size()) return false;
    const std::string& got = segments[index++];
    if (want.size() >= 2 && want.front() == '{' && want.back() == '}') {
      if (got.empty()) return false;
      params.push_back(got);
    } else if (want != got) {
      return false;
    }
    if (slash == std::string_view::npos) break;
    rest.remove_prefix(slash + 1);
  }
  return index == segments.size();
}

}  // namespace

route_match match_route(http::verb method, std::span<const std::string> segments) {
  route_match out;
  std::vector<std::string> params;
  for (const auto& r : routes()) {
    if (!match_pattern(r.pattern, segments, params)) continue;
    // HEAD is answered like GET (without the body).
    if (r.method == method || (method == http::verb::head && r.method == http::verb::get)) {
      out.found = &r;
      out.params = std::move(params);
      out.allowed.clear();
      return out;
    }
    out.allowed.push_back(r.method);
  }
  return out;
}

api_response json_response(const nlohmann::json& body, unsigned status) {
  return {status, "application/json",
          body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)};
}

}  // namespace gyrorts::api
