// calibration_handlers.cpp: gyro calibrations of a station: start one, list them, accept one.
#include "api/handlers.hpp"
#include "service/records/gyro_calibration.hpp"

#include <charconv>

namespace gyrorts::api::handlers {

using service::errc;
using service::failure;

reply start_gyro_calibration(request_context& ctx) {
  auto body = parse_body(ctx.body);
  if (!body) co_return body.error();
  if (!body->is_object()) co_return failure{errc::malformed, "the body must be a JSON object"};
  const auto runs = body->find("runs");
  if (runs == body->end()) co_return failure{errc::malformed, "'runs' (an integer) is required"};
  if (!runs->is_number_integer()) co_return failure{errc::malformed, "'runs' must be an integer"};
  const auto n = runs->get<std::int64_t>();
  if (n < service::records::min_calibration_runs || n > service::records::max_calibration_runs)
    co_return failure{errc::invalid_value,
                      "'runs' must be from " +
                          std::to_string(service::records::min_calibration_runs) + " to " +
                          std::to_string(service::records::max_calibration_runs)};
  for (const auto& [key, value] : body->items())
    if (key != "runs") co_return failure{errc::invalid_value, "unknown key '" + key + "'"};
  const auto station = ctx.params.at(0);
  auto state = co_await ctx.service.start_gyro_calibration(
      station, static_cast<int>(n), std::string(to_string(ctx.who.access_role)), ctx.who.name);
  if (!state) co_return state.error();
  co_return json_response({{"station", station}, {"runs", n}, {"state", *state}}, 202);
}

reply list_gyro_calibrations(request_context& ctx) {
  const auto station = ctx.params.at(0);
  auto list = co_await ctx.service.gyro_calibrations(station);
  if (!list) co_return list.error();
  co_return json_response({{"station", station}, {"gyro_calibrations", std::move(*list)}});
}

reply accept_gyro_calibration(request_context& ctx) {
  const auto& text = ctx.params.at(1);
  std::int64_t id = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc() || end != text.data() + text.size() || id < 1)
    co_return failure{errc::malformed, "the calibration id must be a positive integer"};
  auto accepted = co_await ctx.service.accept_gyro_calibration(ctx.params.at(0), id, ctx.who.name);
  if (!accepted) co_return accepted.error();
  co_return json_response(*accepted);
}

}  // namespace gyrorts::api::handlers
