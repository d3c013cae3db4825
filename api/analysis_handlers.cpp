// analysis_handlers.cpp: passes and SVG plots of stored tracks, computed by service/analysis.
#include "api/analysis_handlers.hpp"

#include "service/analysis/availability_report.hpp"
#include "service/analysis/passes.hpp"
#include "service/analysis/report_plots.hpp"
#include "service/hub/fix_json.hpp"

#include <algorithm>
#include <cmath>

namespace gyrorts::api::handlers {

using service::errc;
using service::failure;

namespace {

// Every fix of a plot or a pass split: no page limit (the backend's own cap applies).
constexpr std::size_t all_fixes = 10'000'000;

struct selection {
  std::vector<std::string> targets;
  std::optional<std::string> station;
  std::optional<time_point> from, to;
  std::optional<geo::grid_point> truth;
  service::pass_options passes;
};

std::optional<service::line_2d> face_of(const nlohmann::json& target) {
  const auto it = target.find("region");
  if (it == target.end() || !it->is_object()) return std::nullopt;
  const auto n0 = it->value("from_northing", 0.0), e0 = it->value("from_easting", 0.0);
  const auto dn = it->value("to_northing", 0.0) - n0, de = it->value("to_easting", 0.0) - e0;
  if (!(std::hypot(dn, de) > 0.0)) return std::nullopt;
  return service::line_2d{n0, e0, std::atan2(de, dn)};
}

service::result<selection> select(request_context& ctx) {
  const auto& q = ctx.target.query;
  selection s;
  if (const auto given = q.get("target"); given && !given->empty()) {
    std::string_view rest = *given;
    for (;;) {
      const auto comma = rest.find(',');
      const auto id = rest.substr(0, comma);
      if (id.empty()) return failure{errc::malformed, "'target' has an empty id"};
      s.targets.emplace_back(id);
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  } else {
    for (const auto& configured : ctx.service.targets())
      if (configured.contains("id") && configured["id"].is_string())
        s.targets.push_back(configured["id"]);
  }
  if (const auto st = q.get("station"); st && !st->empty()) s.station = std::string(*st);
  const auto from = q.get_time("from");
  if (!from) return from.error();
  const auto to = q.get_time("to");
  if (!to) return to.error();
  if (*from && *to && **from > **to) return failure{errc::invalid_value, "'from' is after 'to'"};
  s.from = *from;
  s.to = *to;
  const auto n = q.get_double("truth_northing");
  if (!n) return n.error();
  const auto e = q.get_double("truth_easting");
  if (!e) return e.error();
  const auto h = q.get_double("truth_height");
  if (!h) return h.error();
  const int given = (*n ? 1 : 0) + (*e ? 1 : 0) + (*h ? 1 : 0);
  if (given == 3) {
    if (s.targets.size() != 1)
      return failure{errc::invalid_value, "a truth needs exactly one 'target'"};
    s.truth = geo::grid_point{**n, **e, **h};
  } else if (given != 0) {
    return failure{errc::invalid_value,
                   "give all of truth_northing, truth_easting, truth_height, or none"};
  }
  const auto min_length = q.get_double("min_length");
  if (!min_length) return min_length.error();
  if (*min_length) {
    if (!(**min_length > 0.0)) return failure{errc::invalid_value, "'min_length' must be > 0"};
    s.passes.min_length = **min_length;
  }
  return s;
}

boost::asio::awaitable<service::result<std::vector<service::target_track>>> load(
    request_context& ctx, const selection& s) {
  const auto configured = ctx.service.targets();
  std::vector<service::target_track> out;
  for (const auto& id : s.targets) {
    track_query tq;
    tq.target = id;
    tq.station = s.station;
    tq.from = s.from;
    tq.to = s.to;
    tq.limit = all_fixes;
    auto fixes = co_await ctx.service.tracks(tq);
    if (!fixes) co_return fixes.error();
    std::stable_sort(fixes->begin(), fixes->end(),
                     [](const auto& a, const auto& b) { return a.measured_at < b.measured_at; });
    service::target_track t{id, std::move(*fixes), s.truth, std::nullopt};
    for (const auto& c : configured)
      if (c.is_object() && c.value("id", std::string()) == id) t.face = face_of(c);
    out.push_back(std::move(t));
  }
  co_return out;
}

boost::asio::awaitable<service::result<api_response>> plot(request_context& ctx,
                                                           service::plot_kind kind) {
  auto s = select(ctx);
  if (!s) co_return s.error();
  auto tracks = co_await load(ctx, *s);
  if (!tracks) co_return tracks.error();
  std::vector<service::plan_marker> markers;
  for (const auto& c : ctx.service.control_points())
    if (c.is_object() && c.contains("northing") && c.contains("easting"))
      markers.push_back(
          {c.value("id", std::string()),
           {c.value("northing", 0.0), c.value("easting", 0.0), c.value("height", 0.0)}});
  co_return api_response{200, "image/svg+xml",
                         service::render_plot(kind, *tracks, markers, &s->passes)};
}

}  // namespace

boost::asio::awaitable<service::result<api_response>> passes(request_context& ctx) {
  auto s = select(ctx);
  if (!s) co_return s.error();
  const std::string_view profile = ctx.target.query.get("profile").value_or("true");
  if (profile != "true" && profile != "false")
    co_return failure{errc::invalid_value, "'profile' must be true or false"};
  auto tracks = co_await load(ctx, *s);
  if (!tracks) co_return tracks.error();
  nlohmann::json list = nlohmann::json::array();
  for (const auto& t : *tracks) {
    service::pass_options o = s->passes;
    if (t.face) o.face = t.face;
    for (const auto& p : service::split_passes(t.fixes, o)) {
      auto j = service::to_json(p, profile == "true");
      j["target"] = t.target;
      list.push_back(std::move(j));
    }
  }
  co_return json_response({{"passes", std::move(list)}});
}

boost::asio::awaitable<service::result<api_response>> availability(request_context& ctx) {
  const auto& q = ctx.target.query;
  availability_query aq;
  aq.target = ctx.params.at(0);
  const auto from = q.get_time("from");
  if (!from) co_return from.error();
  const auto to = q.get_time("to");
  if (!to) co_return to.error();
  if (*from && *to && **from > **to) co_return failure{errc::malformed, "'from' is after 'to'"};
  aq.from = *from;
  aq.to = *to;
  service::availability_options o;
  const auto sigma_h = q.get_double("sigma_h");
  if (!sigma_h) co_return sigma_h.error();
  if (*sigma_h) {
    if (!(**sigma_h > 0.0)) co_return failure{errc::malformed, "'sigma_h' must be > 0 (m)"};
    o.sigma_h_max = **sigma_h;
  }
  const auto max_interval = q.get_double("max_interval");
  if (!max_interval) co_return max_interval.error();
  if (*max_interval) {
    if (!(**max_interval > 0.0) || **max_interval > 86400.0)
      co_return failure{errc::malformed, "'max_interval' must be > 0 and at most 86400 (s)"};
    o.max_interval =
        std::chrono::microseconds(static_cast<std::int64_t>(std::llround(**max_interval * 1e6)));
  }
  const auto in = co_await ctx.service.availability_inputs(aq);
  if (!in) co_return in.error();
  auto report = service::availability_report(aq.target, *in, aq.from, aq.to, o);
  if (!report) {
    // No fix of the target in the range: nothing to measure over.
    report = nlohmann::json{
        {"target", aq.target},
        {"from", aq.from ? nlohmann::json(service::format_utc(*aq.from)) : nlohmann::json()},
        {"to", aq.to ? nlohmann::json(service::format_utc(*aq.to)) : nlohmann::json()},
        {"window_s", 0.0},
        {"sigma_h_max", o.sigma_h_max},
        {"max_interval_s", std::chrono::duration<double>(o.max_interval).count()},
        {"stations", nlohmann::json::array()},
        {"fused", nullptr}};
  }
  co_return json_response(*report);
}

boost::asio::awaitable<service::result<api_response>> plot_errors(request_context& ctx) {
  co_return co_await plot(ctx, service::plot_kind::errors);
}

boost::asio::awaitable<service::result<api_response>> plot_scatter(request_context& ctx) {
  co_return co_await plot(ctx, service::plot_kind::scatter);
}

boost::asio::awaitable<service::result<api_response>> plot_plan(request_context& ctx) {
  co_return co_await plot(ctx, service::plot_kind::plan);
}

}  // namespace gyrorts::api::handlers
