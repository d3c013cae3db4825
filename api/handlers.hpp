// handlers.hpp: the REST handlers behind the route table (station_handlers.cpp, data_handlers.cpp).
#pragma once

#include "api/routes.hpp"

namespace gyrorts::api::handlers {

using reply = boost::asio::awaitable<service::result<api_response>>;

reply health(request_context& ctx);
reply openapi(request_context& ctx);
reply metrics(request_context& ctx);
reply stations(request_context& ctx);
reply station(request_context& ctx);
reply station_events(request_context& ctx);
reply station_command(request_context& ctx);
reply get_control_points(request_context& ctx);
reply put_control_points(request_context& ctx);
reply get_targets(request_context& ctx);
reply put_targets(request_context& ctx);
reply control_point_history(request_context& ctx);
reply target_history(request_context& ctx);
reply setups(request_context& ctx);
reply advances(request_context& ctx);
reply tracks(request_context& ctx);
reply target_track(request_context& ctx);
reply analysis(request_context& ctx);

// The JSON form of a station as GET /stations/{id} answers it.
nlohmann::json station_to_json(const station_view& view);

// The body as JSON: errc::malformed when it is not JSON.
service::result<nlohmann::json> parse_body(std::string_view body);

}  // namespace gyrorts::api::handlers
