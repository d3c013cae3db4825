// data_handlers.cpp: control points, targets, set-ups, tracks (JSON, GeoJSON, grid GeoJSON) and
// analysis.
#include "api/handlers.hpp"
#include "service/analysis/advances.hpp"
#include "service/fusion/fused_json.hpp"
#include "service/hub/fix_json.hpp"

#include <cmath>

namespace gyrorts::api::handlers {

using service::errc;
using service::failure;

namespace {

// A PUT body: the array itself, or {"<key>": array}.
service::result<nlohmann::json> list_body(std::string_view body, const char* key) {
  auto parsed = parse_body(body);
  if (!parsed) return parsed.error();
  if (parsed->is_object()) {
    const auto it = parsed->find(key);
    if (it == parsed->end() || parsed->size() != 1) {
      return failure{errc::malformed,
                     std::string("the body must be an array or {\"") + key + "\": [...]}"};
    }
    parsed = *it;
  }
  if (!parsed->is_array()) {
    return failure{errc::malformed, std::string("'") + key + "' must be an array"};
  }
  return std::move(*parsed);
}

// A required, non-empty string query parameter.
service::result<std::string> required(const query_params& query, std::string_view key) {
  const auto value = query.get(key);
  if (!value || value->empty()) {
    return failure{errc::malformed, "query parameter '" + std::string(key) + "' is required"};
  }
  return std::string(*value);
}

using time_range = std::pair<std::optional<time_point>, std::optional<time_point>>;

service::result<time_range> range_of(const query_params& query) {
  const auto from = query.get_time("from");
  if (!from) return from.error();
  const auto to = query.get_time("to");
  if (!to) return to.error();
  if (*from && *to && **from > **to) {
    return failure{errc::invalid_value, "'from' is after 'to'"};
  }
  return time_range{*from, *to};
}

// The from, to and limit of a track query (default limit 1000, at most max_track_limit).
service::result<void> read_bounds(const request_context& ctx, track_query& q) {
  const auto range = range_of(ctx.target.query);
  if (!range) return range.error();
  q.from = range->first;
  q.to = range->second;
  const auto limit =
      ctx.target.query.get_int("limit", 1, static_cast<std::int64_t>(ctx.config.max_track_limit));
  if (!limit) return limit.error();
  q.limit = static_cast<std::size_t>(limit->value_or(1000));
  return {};
}

// A fix's JSON form without its "type" (GeoJSON's own member of that name is the feature's).
nlohmann::json feature_properties(const service::fix& f) {
  nlohmann::json properties = service::fix_to_json(f);
  properties.erase("type");
  return properties;
}

// RFC 7946: WGS 84 longitude, latitude and ellipsoidal height, no "crs" member. The positions are
// in the geographic CRS of the site's grid (CGCS2000 for the Chinese zones), which RFC 7946
// readers take as WGS 84: the two agree to a few centimetres (docs/api.md). A fix with no
// geodetic position has a null geometry.
nlohmann::json geojson_of(const std::vector<service::fix>& fixes) {
  nlohmann::json features = nlohmann::json::array();
  for (const auto& f : fixes) {
    const auto& g = f.geodetic;
    const bool known = std::isfinite(g.latitude) && std::isfinite(g.longitude) &&
                       std::isfinite(g.ellipsoidal_height);
    nlohmann::json geometry = nullptr;
    if (known)
      geometry = {{"type", "Point"},
                  {"coordinates", {g.longitude, g.latitude, g.ellipsoidal_height}}};
    features.push_back({
        {"type", "Feature"},
        {"geometry", std::move(geometry)},
        {"properties", feature_properties(f)},
    });
  }
  return {{"type", "FeatureCollection"}, {"features", std::move(features)}};
}

// The grid form (GeoJSON 2008 with a named "crs"): x the easting, y the northing (as in PostGIS),
// z the grid height.
nlohmann::json geojson_grid_of(const std::vector<service::fix>& fixes, const std::string& crs) {
  nlohmann::json features = nlohmann::json::array();
  for (const auto& f : fixes) {
    features.push_back({
        {"type", "Feature"},
        {"geometry",
         {{"type", "Point"},
          {"coordinates", {f.position.easting, f.position.northing, f.position.height}}}},
        {"properties", feature_properties(f)},
    });
  }
  return {
      {"type", "FeatureCollection"},
      {"crs", {{"type", "name"}, {"properties", {{"name", crs}}}}},
      {"features", std::move(features)},
  };
}

}  // namespace

reply get_control_points(request_context& ctx) {
  co_return json_response({{"control_points", ctx.service.control_points()}});
}

reply put_control_points(request_context& ctx) {
  auto list = list_body(ctx.body, "control_points");
  if (!list) co_return list.error();
  auto stored = co_await ctx.service.put_control_points(*list, ctx.who.name);
  if (!stored) co_return stored.error();
  co_return json_response({{"control_points", std::move(*stored)}});
}

reply get_targets(request_context& ctx) {
  co_return json_response({{"targets", ctx.service.targets()}});
}

reply put_targets(request_context& ctx) {
  auto list = list_body(ctx.body, "targets");
  if (!list) co_return list.error();
  auto stored = co_await ctx.service.put_targets(*list, ctx.who.name);
  if (!stored) co_return stored.error();
  co_return json_response({{"targets", std::move(*stored)}});
}

reply advances(request_context& ctx) {
  std::optional<std::string> station;
  if (const auto s = ctx.target.query.get("station"); s && !s->empty()) station = std::string(*s);
  const auto range = range_of(ctx.target.query);
  if (!range) co_return range.error();
  auto list = co_await ctx.service.setups(station);
  if (!list) co_return list.error();
  const auto rows = service::advance_rows(*list, range->first, range->second);
  co_return json_response(service::advances_to_json(rows, service::advance_days(rows)));
}

reply control_point_history(request_context& ctx) {
  auto versions = co_await ctx.service.list_history("control_points");
  if (!versions) co_return versions.error();
  co_return json_response({{"versions", std::move(*versions)}});
}

reply target_history(request_context& ctx) {
  auto versions = co_await ctx.service.list_history("targets");
  if (!versions) co_return versions.error();
  co_return json_response({{"versions", std::move(*versions)}});
}

reply setups(request_context& ctx) {
  std::optional<std::string> station;
  if (const auto s = ctx.target.query.get("station"); s && !s->empty()) station = std::string(*s);
  auto list = co_await ctx.service.setups(station);
  if (!list) co_return list.error();
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : *list) out.push_back(service::setup_to_json(s));
  co_return json_response({{"setups", std::move(out)}});
}

reply tracks(request_context& ctx) {
  const auto& query = ctx.target.query;
  track_query q;
  auto target = required(query, "target");
  if (!target) co_return target.error();
  q.target = std::move(*target);
  if (const auto s = query.get("station"); s && !s->empty()) q.station = std::string(*s);
  if (auto bounds = read_bounds(ctx, q); !bounds) co_return bounds.error();
  const std::string_view format = query.get("format").value_or("json");
  if (format != "json" && format != "geojson" && format != "geojson-grid") {
    co_return failure{errc::malformed, "query parameter 'format' is '" + std::string(format) +
                                           "': it must be json, geojson or geojson-grid"};
  }
  auto fixes = co_await ctx.service.tracks(q);
  if (!fixes) co_return fixes.error();
  if (format != "json") {
    api_response r = json_response(
        format == "geojson" ? geojson_of(*fixes) : geojson_grid_of(*fixes, ctx.service.crs()));
    r.content_type = "application/geo+json";
    co_return r;
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : *fixes) list.push_back(service::fix_to_json(f));
  co_return json_response({{"target", q.target}, {"fixes", std::move(list)}});
}

reply target_track(request_context& ctx) {
  track_query q;
  q.target = ctx.params.at(0);
  if (auto bounds = read_bounds(ctx, q); !bounds) co_return bounds.error();
  auto fixes = co_await ctx.service.target_track(q);
  if (!fixes) co_return fixes.error();
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : *fixes) list.push_back(service::fusion::target_fix_to_json(f));
  co_return json_response({{"target", q.target}, {"fixes", std::move(list)}});
}

reply analysis(request_context& ctx) {
  const auto& query = ctx.target.query;
  analysis_query q;
  auto target = required(query, "target");
  if (!target) co_return target.error();
  q.target = std::move(*target);
  const auto n = query.get_double("truth_northing");
  if (!n) co_return n.error();
  const auto e = query.get_double("truth_easting");
  if (!e) co_return e.error();
  const auto h = query.get_double("truth_height");
  if (!h) co_return h.error();
  const int given = (*n ? 1 : 0) + (*e ? 1 : 0) + (*h ? 1 : 0);
  if (given == 3) {
    q.truth = geo::grid_point{**n, **e, **h};
  } else if (given != 0) {
    co_return failure{errc::invalid_value,
                      "give all of truth_northing, truth_easting, truth_height, or none"};
  }
  const auto range = range_of(query);
  if (!range) co_return range.error();
  q.from = range->first;
  q.to = range->second;
  auto result = co_await ctx.service.analysis(q);
  if (!result) co_return result.error();
  co_return json_response(*result);
}

}  // namespace gyrorts::api::handlers
