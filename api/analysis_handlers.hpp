// analysis_handlers.hpp: GET /passes, GET /plots/{errors,scatter,plan}.svg (service/analysis over
// the fixes that backend::tracks() returns) and GET /analysis/availability.
#pragma once

#include "api/routes.hpp"

namespace gyrorts::api::handlers {

// {"passes": [{"target", ...service::to_json(shearer_pass)}]}: of `target` (one id or a comma
// separated list), else of every configured target.
boost::asio::awaitable<service::result<api_response>> passes(request_context& ctx);

// GET /targets/{id}/availability: the availability of the target per station and fused
// (service::availability_report): 400 naming a bad parameter (from, to, sigma_h, max_interval), 404
// an unknown target.
boost::asio::awaitable<service::result<api_response>> availability(request_context& ctx);

// image/svg+xml: Fig. 14, Fig. 16 and the plan view of the same targets.
boost::asio::awaitable<service::result<api_response>> plot_errors(request_context& ctx);
boost::asio::awaitable<service::result<api_response>> plot_scatter(request_context& ctx);
boost::asio::awaitable<service::result<api_response>> plot_plan(request_context& ctx);

}  // namespace gyrorts::api::handlers
