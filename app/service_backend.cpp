// service_backend.cpp: the api's view of the running service (api::backend over the service).
#include "app/service_backend.hpp"

#include "geo/crs.hpp"
#include "service/analysis/track_analysis.hpp"
#include "service/config/config.hpp"
#include "service/hub/fix_json.hpp"
#include "service/records/list_diff.hpp"
#include "service/records/site_rows_of.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/use_awaitable.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace gyrorts::app {

namespace asio = boost::asio;
using namespace api;  // the types of the interface this file implements
using service::errc;
using service::failure;

service_backend::service_backend(asio::any_io_executor blocking_executor,
                                 service::node_manager& nodes, service::fix_hub& hub,
                                 store_queries store)
    : blocking_(std::move(blocking_executor)), nodes_(nodes), hub_(hub), store_(std::move(store)) {
  const auto& site = nodes_.config().site;
  const auto grid = geo::crs::of_site(site.crs, site.lat_deg, site.lon_deg);
  crs_ = grid.epsg() ? "EPSG:" + std::to_string(grid.epsg()) : grid.definition();
  site_ = service::site_model{grid, {}, 0.0, site.geoid_separation};
}

namespace {

// GCC 12 relocates a class temporary of a co_await expression into the coroutine frame bytewise,
// so a capturing lambda written inside `co_await blocking(...)` kept a std::string pointing at its
// old place, and freeing it was a bad-free under ASan (every stream replay; found by
// tests/badinput). So the callers name their lambda first, blocking() keeps it as a local, and
// the coroutine here reaches it through a pointer (no class parameter to relocate either).
template <class T, class F>
asio::awaitable<result<T>> call_catching(F* call) {
  try {
    co_return (*call)();
  } catch (const std::exception& e) {
    co_return failure(errc::db_unavailable, e.what());
  }
}

}  // namespace

template <class T, class F>
asio::awaitable<result<T>> service_backend::blocking(F&& call) {
  std::decay_t<F> callable(std::forward<F>(call));
  co_return co_await asio::co_spawn(blocking_, call_catching<T>(&callable), asio::use_awaitable);
}

station_view service_backend::view_of(const service::station& s) const {
  const auto data = s.view();
  station_view v;
  v.id = s.id();
  v.state = std::string(service::to_string(data.state));
  v.automatic = data.automatic;
  v.target = data.target;
  v.setup = data.setup;
  v.last_fix = data.last_fix;
  v.instrument = data.instrument;
  v.capabilities = data.capabilities;
  v.attention = data.attention;
  if (data.calibration)
    v.calibration = {{"runs", data.calibration->runs},
                     {"done", data.calibration->done},
                     {"by", data.calibration->by},
                     {"started", service::format_utc(data.calibration->started)}};
  return v;
}

health_view service_backend::health() {
  health_view h;
  h.database_up = store_.database_up ? store_.database_up() : false;
  h.db_queue_depth = store_.queue_depth ? store_.queue_depth() : 0;
  h.stations = stations();
  return h;
}

std::vector<station_view> service_backend::stations() {
  std::vector<station_view> out;
  for (const auto& s : nodes_.stations()) out.push_back(view_of(*s));
  return out;
}

result<station_view> service_backend::station(std::string_view id) {
  const auto s = nodes_.find(id);
  if (!s) return failure(errc::unknown_station, "unknown station \"" + std::string(id) + "\"");
  return view_of(*s);
}

asio::awaitable<result<std::vector<service::station_event>>> service_backend::station_events(
    std::string_view id, std::size_t limit) {
  if (!nodes_.find(id))
    co_return failure(errc::unknown_station, "unknown station \"" + std::string(id) + "\"");
  if (!store_.events) co_return failure(errc::db_unavailable, "no database configured");
  auto call = [this, station = std::string(id), limit] {
    return store_.events(station, limit);
  };
  co_return co_await blocking<std::vector<service::station_event>>(std::move(call));
}

asio::awaitable<result<std::string>> service_backend::command(const command_request& request) {
  const auto s = nodes_.find(request.station);
  if (!s) co_return failure(errc::unknown_station, "unknown station \"" + request.station + "\"");
  co_return co_await s->command(request.command, request.target, request.role, request.actor);
}

nlohmann::json service_backend::control_points() {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& cp : nodes_.items()->control_points) out.push_back(service::to_json(cp));
  return out;
}

nlohmann::json service_backend::targets() {
  // Each target's corridor as the first station that tracks it sees it: `region` where the face
  // is now, `corridor` the reference, its anchor and the offset (docs/configuration.md).
  std::map<std::string, std::pair<std::string, service::corridor_view>> seen;
  for (const auto& st : nodes_.stations()) {
    const auto& listed = st->config_targets();
    for (auto& v : st->corridors())
      if (std::find(listed.begin(), listed.end(), v.target) != listed.end() &&
          !seen.contains(v.target)) {
        auto key = v.target;  // a copy: the pair below moves `v` (and its target) away
        seen.emplace(std::move(key), std::pair{st->id(), std::move(v)});
      }
  }
  nlohmann::json out = nlohmann::json::array();
  for (const auto& t : nodes_.items()->targets) {
    auto j = service::to_json(t);
    if (const auto it = seen.find(t.id); it != seen.end()) {
      const auto& [station, v] = it->second;
      j["region"] = service::region_to_json(v.current);
      if (j.contains("expected")) {  // the first search's point moves with the corridor
        j["expected"]["northing"] = j["expected"]["northing"].get<double>() +
                                    v.current.from_northing - v.anchor.reference.from_northing;
        j["expected"]["easting"] = j["expected"]["easting"].get<double>() + v.current.from_easting -
                                   v.anchor.reference.from_easting;
      }
      nlohmann::json corridor = {
          {"station", station},
          {"follows", t.region.follows},
          {"anchored", v.anchored},
          {"reference", service::region_to_json(v.anchor.reference)},
          {"offset", {{"northing", v.offset_northing}, {"easting", v.offset_easting}}}};
      if (v.anchored)
        corridor["anchor"] = {{"northing", v.anchor.northing}, {"easting", v.anchor.easting}};
      j["corridor"] = std::move(corridor);
    }
    out.push_back(std::move(j));
  }
  return out;
}

namespace {

template <class T, class Parse>
result<std::vector<T>> parse_list(const nlohmann::json& list, Parse parse) {
  if (!list.is_array()) return failure(errc::malformed, "the body must be a JSON array");
  try {
    return parse(list, "");
  } catch (const service::config_error& e) {
    return failure(errc::invalid_value, e.what());
  }
}

}  // namespace

namespace {

// The version a PUT stores: who, what changed from the served list, the whole new list.
service::store::list_version put_version(const std::string& site, const std::string& kind,
                                         const std::string& actor, const nlohmann::json& before,
                                         const nlohmann::json& after) {
  service::store::list_version v;
  v.site = site;
  v.kind = kind;
  v.by = actor.empty() ? "unnamed token" : actor;
  v.source = "api";
  v.changes_json = service::records::to_json(service::records::diff_lists(before, after)).dump();
  v.list_json = after.dump();
  return v;
}

}  // namespace

asio::awaitable<result<nlohmann::json>> service_backend::put_control_points(
    const nlohmann::json& list, const std::string& actor) {
  auto parsed = parse_list<service::control_point_config>(list, service::parse_control_points);
  if (!parsed) co_return parsed.error();
  if (auto used = nodes_.check_control_points(*parsed); !used) co_return used.error();
  if (!store_.store_control_points)
    co_return failure(errc::db_unavailable,
                      "no database configured: an edit of the control points would not last");
  // Stored first (one transaction), then served; a failure leaves both as they were.
  auto call = [this, items = std::move(*parsed), actor]() {
    const std::lock_guard lock(put_mutex_);
    const auto after = service::records::list_json(items);
    const auto stored = store_.store_control_points(
        put_version(nodes_.config().site.id, "control_points", actor,
                    service::records::list_json(nodes_.items()->control_points), after),
        service::records::control_point_rows(items));
    if (auto replaced = nodes_.replace_control_points(items, stored.version); !replaced)
      throw std::logic_error(replaced.error().message);
    return after;
  };
  co_return co_await blocking<nlohmann::json>(std::move(call));
}

asio::awaitable<result<nlohmann::json>> service_backend::put_targets(const nlohmann::json& list,
                                                                     const std::string& actor) {
  auto parsed = parse_list<service::target_config>(list, service::parse_targets);
  if (!parsed) co_return parsed.error();
  if (auto used = nodes_.check_targets(*parsed); !used) co_return used.error();
  if (!store_.store_targets)
    co_return failure(errc::db_unavailable,
                      "no database configured: an edit of the targets would not last");
  auto call = [this, items = std::move(*parsed), actor]() {
    const std::lock_guard lock(put_mutex_);
    const auto after = service::records::list_json(items);
    const auto stored = store_.store_targets(
        put_version(nodes_.config().site.id, "targets", actor,
                    service::records::list_json(nodes_.items()->targets), after),
        service::records::target_rows(items));
    if (auto replaced = nodes_.replace_targets(items, stored.version); !replaced)
      throw std::logic_error(replaced.error().message);
    return after;
  };
  co_return co_await blocking<nlohmann::json>(std::move(call));
}

asio::awaitable<result<nlohmann::json>> service_backend::list_history(std::string kind) {
  if (!store_.list_versions) co_return failure(errc::db_unavailable, "no database configured");
  auto call = [this, kind] {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : store_.list_versions(kind)) {
      auto list = nlohmann::json::parse(v.list_json, nullptr, false);
      auto changes = nlohmann::json::parse(v.changes_json, nullptr, false);
      out.push_back({{"version", v.version},
                     {"at", service::format_utc(v.at)},
                     {"by", v.by},
                     {"source", v.source},
                     {"changes", changes.is_discarded() ? nlohmann::json::object() : changes},
                     {kind, list.is_discarded() ? nlohmann::json::array() : list}});
    }
    return out;
  };
  co_return co_await blocking<nlohmann::json>(std::move(call));
}

asio::awaitable<result<std::vector<service::setup_record>>> service_backend::setups(
    std::optional<std::string> station) {
  if (station && !nodes_.find(*station))
    co_return failure(errc::unknown_station, "unknown station \"" + *station + "\"");
  if (!store_.setups) co_return failure(errc::db_unavailable, "no database configured");
  auto call = [this, station] {
    return store_.setups(station);
  };
  co_return co_await blocking<std::vector<service::setup_record>>(std::move(call));
}

asio::awaitable<result<std::vector<service::fix>>> service_backend::tracks(
    const track_query& query) {
  if (!nodes_.items()->target(query.target))
    co_return failure(errc::unknown_target, "unknown target \"" + query.target + "\"");
  if (!store_.tracks) co_return failure(errc::db_unavailable, "no database configured");
  auto call = [this, query] {
    auto fixes = store_.tracks(query);
    // Fixes stored before the geodetic columns existed, until the writer has filled them in.
    for (auto& f : fixes)
      if (std::isnan(f.geodetic.latitude)) f.geodetic = site_->geodetic_of(f.position);
    return fixes;
  };
  co_return co_await blocking<std::vector<service::fix>>(std::move(call));
}

asio::awaitable<result<std::vector<service::target_fix>>> service_backend::target_track(
    const track_query& query) {
  if (!nodes_.items()->target(query.target))
    co_return failure(errc::unknown_target, "unknown target \"" + query.target + "\"");
  if (!store_.target_track) co_return failure(errc::db_unavailable, "no database configured");
  auto call = [this, query] {
    return store_.target_track(query);
  };
  co_return co_await blocking<std::vector<service::target_fix>>(std::move(call));
}

asio::awaitable<result<nlohmann::json>> service_backend::analysis(const analysis_query& query) {
  if (!nodes_.items()->target(query.target))
    co_return failure(errc::unknown_target, "unknown target \"" + query.target + "\"");
  if (!query.truth)
    co_return failure(errc::invalid_value, "give truth_northing, truth_easting and truth_height");
  track_query tq;
  tq.target = query.target;
  tq.from = query.from;
  tq.to = query.to;
  tq.limit = 10'000'000;
  auto fixes = co_await tracks(tq);
  if (!fixes) co_return fixes.error();
  if (fixes->empty())
    co_return failure(errc::invalid_value, "no fixes of target \"" + query.target + "\" in range");
  // The control point the distances refer to: the first one of the station that measured it.
  // Without one there is no relative error to give (as `gyrorts report` refuses it too).
  const auto cat = nodes_.items();
  const std::string& station = fixes->front().station;
  std::optional<geo::grid_point> cp;
  for (const auto& s : nodes_.config().stations)
    if (s.id == station && !s.control_points.empty())
      if (const auto* c = cat->control_point(s.control_points.front()))
        cp = geo::grid_point{c->northing, c->easting, c->height};
  if (!cp)
    co_return failure(errc::invalid_value,
                      "no control point is known for station \"" + station +
                          "\", which measured \"" + query.target +
                          "\": the relative error refers to the station's first control point, and "
                          "the configuration has none for it");
  std::vector<geo::grid_point> positions;
  positions.reserve(fixes->size());
  for (const auto& f : *fixes) positions.push_back(f.position);
  co_return service::to_json(service::analyse_track(query.target, positions, *query.truth, *cp));
}

asio::awaitable<result<service::availability_inputs>> service_backend::availability_inputs(
    const availability_query& query) {
  if (!nodes_.items()->target(query.target))
    co_return failure(errc::unknown_target, "unknown target \"" + query.target + "\"");
  if (!store_.availability_inputs)
    co_return failure(errc::db_unavailable, "no database configured");
  auto call = [this, query] {
    return store_.availability_inputs(query);
  };
  co_return co_await blocking<service::availability_inputs>(std::move(call));
}

asio::awaitable<result<std::vector<service::fix>>> service_backend::fixes_since(
    std::string_view station, std::int64_t since_seq, std::size_t limit) {
  if (!nodes_.find(station))
    co_return failure(errc::unknown_station, "unknown station \"" + std::string(station) + "\"");
  if (!store_.fixes_since) co_return std::vector<service::fix>{};
  auto call = [this, s = std::string(station), since_seq, limit] {
    return store_.fixes_since(s, since_seq, limit);
  };
  co_return co_await blocking<std::vector<service::fix>>(std::move(call));
}

std::string service_backend::crs() {
  return crs_;
}

std::string service_backend::extra_metrics() {
  return store_.metrics ? store_.metrics() : "";
}

std::optional<service::mqtt::mqtt_stats> service_backend::mqtt_stats() {
  if (!store_.mqtt) return std::nullopt;
  return store_.mqtt();
}

asio::awaitable<result<std::string>> service_backend::start_gyro_calibration(
    const std::string& station, int runs, const std::string& role, const std::string& actor) {
  const auto s = nodes_.find(station);
  if (!s) co_return failure(errc::unknown_station, "unknown station \"" + station + "\"");
  if (!store_.accept_gyro_calibration)
    co_return failure(errc::db_unavailable,
                      "no database configured: a gyro calibration would not be stored");
  if (store_.database_up && !store_.database_up())
    co_return failure(errc::db_unavailable,
                      "the database is not reachable: a gyro calibration would not be stored");
  co_return co_await s->start_gyro_calibration(runs, role, actor);
}

asio::awaitable<result<nlohmann::json>> service_backend::gyro_calibrations(
    const std::string& station) {
  if (!nodes_.find(station))
    co_return failure(errc::unknown_station, "unknown station \"" + station + "\"");
  if (!store_.gyro_calibrations) co_return failure(errc::db_unavailable, "no database configured");
  auto call = [this, station] {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& c : store_.gyro_calibrations(station))
      out.push_back(service::records::to_json(c));
    return out;
  };
  co_return co_await blocking<nlohmann::json>(std::move(call));
}

asio::awaitable<result<nlohmann::json>> service_backend::accept_gyro_calibration(
    const std::string& station, std::int64_t id, const std::string& actor) {
  if (!nodes_.find(station))
    co_return failure(errc::unknown_station, "unknown station \"" + station + "\"");
  if (!store_.accept_gyro_calibration)
    co_return failure(errc::db_unavailable, "no database configured");
  using record = service::records::gyro_calibration_record;
  auto find = [this, id] {
    return store_.gyro_calibration(id);
  };
  const auto found = co_await blocking<std::optional<record>>(std::move(find));
  if (!found) co_return found.error();
  if (!*found || (*found)->station != station)
    co_return failure(errc::unknown_id,
                      "station " + station + " has no gyro calibration " + std::to_string(id));
  if (const auto refusal = service::records::acceptance_refusal(**found))
    co_return failure(errc::invalid_in_state, *refusal);
  auto accept = [this, id, by = actor.empty() ? std::string("unnamed token") : actor] {
    return store_.accept_gyro_calibration(id, by);
  };
  const auto accepted = co_await blocking<std::optional<record>>(std::move(accept));
  if (!accepted) co_return accepted.error();
  // Accepted by another request meanwhile.
  if (!*accepted)
    co_return failure(errc::invalid_in_state,
                      "gyro calibration " + std::to_string(id) + " is already accepted");
  co_return service::records::to_json(**accepted);
}

}  // namespace gyrorts::app
