// memory_backend.cpp: the test service: a transition table, lists, a vector as the database.
#include "tests/api/memory_backend.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace gyrorts::api::testing {

using service::errc;
using service::failure;

namespace {

struct transition {
  const char* from;  // "*": any state
  const char* command;
  const char* to;
};

constexpr std::array<transition, 12> table{{
    {"idle", "level", "levelling"},
    {"levelling", "orient", "orienting"},
    {"orienting", "search_control_point", "searching_control_point"},
    {"searching_control_point", "accept", "registering_control_point"},
    {"searching_control_point", "refuse", "ready_for_control_point"},
    {"ready_for_control_point", "search_control_point", "searching_control_point"},
    {"registering_control_point", "register", "set_up"},
    {"set_up", "search_target", "searching_target"},
    {"searching_target", "accept", "tracking"},
    {"tracking", "stop", "set_up"},
    {"*", "moved", "levelling"},
    {"*", "reset", "idle"},
}};

const service::clock::time_point epoch = service::clock::time_point{} + std::chrono::hours(474000);

}  // namespace

memory_backend::memory_backend(service::hub_options options) : hub_(options) {
  stations_["s1"];
  stations_["s2"];
  control_points_ = nlohmann::json::array(
      {{{"id", "cp1"}, {"northing", 4000100.0}, {"easting", 500050.0}, {"height", -420.0}}});
  targets_ = nlohmann::json::array({{{"id", "t1"}}, {{"id", "t2"}}});
  service::setup_record s;
  s.id = 7;
  s.station = "s1";
  s.t = epoch;
  s.northing = 4000000.0;
  s.easting = 500000.0;
  s.height = -421.5;
  s.covariance[0] = 4e-6;
  s.covariance[5] = 9e-6;
  s.covariance[10] = 1e-6;
  s.covariance[15] = 1e-8;
  s.method = "backsight";
  s.residuals_json = "[]";
  s.sigma0 = 1.0;
  s.quality = "ok";
  setups_.push_back(s);
}

void memory_backend::set_database_up(bool up) {
  const std::lock_guard lock(mutex_);
  database_up_ = up;
}

void memory_backend::set_state(const std::string& station, const std::string& state) {
  const std::lock_guard lock(mutex_);
  stations_[station].state = state;
}

std::string memory_backend::state_of(const std::string& station) {
  const std::lock_guard lock(mutex_);
  return stations_.at(station).state;
}

service::fix memory_backend::make_fix(const std::string& station, const std::string& target,
                                      std::int64_t seq) {
  service::fix f;
  f.station = station;
  f.target = target;
  f.setup_id = 7;
  f.seq = seq;
  f.measured_at = epoch + std::chrono::milliseconds(seq * 333);
  f.received_at = f.measured_at + std::chrono::milliseconds(40);
  const double k = static_cast<double>(seq);
  f.position = {4000000.0 + 0.001 * k, 500000.0 + 0.2 * k, -420.0 - 0.0005 * k};
  // Distinct values to pass through (the geodesy itself is tests/geo's and tests/e2e's).
  f.geodetic = {36.1302929 + 1e-8 * k, 120.0 + 2.2e-6 * k, -412.5 - 0.0005 * k};
  f.covariance = {1e-4, 0, 0, 0, 4e-4, 0, 0, 0, 9e-4};
  f.velocity = {0.003, 0.6, -0.0015};
  f.quality = seq % 5 == 0 ? service::quality_predicted : service::quality_ok;
  return f;
}

void memory_backend::record(const service::fix& value) {
  {
    const std::lock_guard lock(mutex_);
    database_.push_back(value);
  }
  hub_.publish(value);
}

void memory_backend::store_only(const service::fix& value) {
  const std::lock_guard lock(mutex_);
  database_.push_back(value);
}

std::vector<service::fix> memory_backend::stored() {
  const std::lock_guard lock(mutex_);
  return database_;
}

std::size_t memory_backend::fixes_since_calls() const {
  const std::lock_guard lock(mutex_);
  return fixes_since_calls_;
}

health_view memory_backend::health() {
  const std::lock_guard lock(mutex_);
  health_view h;
  h.database_up = database_up_;
  h.db_queue_depth = database_up_ ? 0 : 3;
  for (const auto& [id, s] : stations_) {
    station_view v;
    v.id = id;
    v.state = s.state;
    h.stations.push_back(std::move(v));
  }
  return h;
}

std::vector<station_view> memory_backend::stations() {
  std::vector<station_view> out;
  for (const auto& h : health().stations) out.push_back(*station(h.id));
  return out;
}

result<station_view> memory_backend::station(std::string_view id) {
  const std::lock_guard lock(mutex_);
  const auto it = stations_.find(id);
  if (it == stations_.end()) {
    return failure{errc::unknown_station, "unknown station '" + std::string(id) + "'"};
  }
  station_view v;
  v.id = it->first;
  v.state = it->second.state;
  v.automatic = it->second.automatic;
  v.target = it->second.target;
  for (const auto& s : setups_) {
    if (s.station == v.id) v.setup = s;
  }
  for (const auto& f : database_) {
    if (f.station == v.id) v.last_fix = f;
  }
  if (v.id == "s1") {
    drivers::identity who;
    who.name = "TS60-GYRO";
    who.serial = "880123";
    who.sw_version = "3.1.0";
    who.firmware = "1.51.1";
    who.device_class = 600;
    who.device_options = 0x80C;
    v.instrument = who;
  }
  if (v.id == "s2") v.attention = "no target to search";
  return v;
}

boost::asio::awaitable<result<std::vector<service::station_event>>> memory_backend::station_events(
    std::string_view id, std::size_t limit) {
  const std::lock_guard lock(mutex_);
  if (!database_up_) co_return failure{errc::db_unavailable, "the database is down"};
  const auto it = stations_.find(id);
  if (it == stations_.end()) co_return failure{errc::unknown_station, "unknown station"};
  const auto& all = it->second.events;
  const std::size_t first = all.size() > limit ? all.size() - limit : 0;
  co_return std::vector<service::station_event>(all.begin() + static_cast<std::ptrdiff_t>(first),
                                                all.end());
}

bool memory_backend::has_target_locked(const std::string& id) const {
  for (const auto& t : targets_) {
    if (t.at("id") == id) return true;
  }
  return false;
}

boost::asio::awaitable<result<std::string>> memory_backend::command(
    const command_request& request) {
  service::station_event event;
  {
    const std::lock_guard lock(mutex_);
    last_command_ = request;
    const auto it = stations_.find(request.station);
    if (it == stations_.end()) {
      co_return failure{errc::unknown_station, "unknown station '" + request.station + "'"};
    }
    station_data& s = it->second;
    if (request.command == "auto" || request.command == "manual") {
      s.automatic = request.command == "auto";
      co_return s.state;
    }
    if (request.command == "search_target" && !has_target_locked(*request.target)) {
      co_return failure{errc::unknown_target, "unknown target '" + *request.target + "'"};
    }
    const transition* found = nullptr;
    for (const auto& t : table) {
      if ((std::string_view(t.from) == "*" || t.from == s.state) && t.command == request.command)
        found = &t;
    }
    if (found == nullptr) {
      co_return failure{errc::invalid_in_state, "'" + request.command + "' is not valid in state " +
                                                    s.state + " of station " + request.station};
    }
    event.station = request.station;
    event.t = service::clock::now();
    event.from_state = s.state;
    event.state = found->to;
    event.reason = request.command;
    event.role = request.role;
    s.state = found->to;
    if (request.target) s.target = *request.target;
    s.events.push_back(event);
  }
  hub_.publish(event);
  co_return event.state;
}

nlohmann::json memory_backend::control_points() {
  const std::lock_guard lock(mutex_);
  return control_points_;
}

nlohmann::json memory_backend::targets() {
  const std::lock_guard lock(mutex_);
  return targets_;
}

result<nlohmann::json> memory_backend::validate_points(const nlohmann::json& list,
                                                       bool need_coordinates) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& p = list[i];
    const std::string at = "/" + std::to_string(i);
    if (!p.is_object()) return failure{errc::malformed, at + ": must be an object"};
    const auto id = p.find("id");
    if (id == p.end() || !id->is_string()) return failure{errc::malformed, at + "/id: a string"};
    if (id->get<std::string>().empty()) return failure{errc::invalid_value, at + "/id: empty"};
    if (!need_coordinates) continue;
    for (const char* key : {"northing", "easting", "height"}) {
      const auto v = p.find(key);
      if (v == p.end() || !v->is_number()) {
        return failure{errc::malformed, at + "/" + key + ": a number"};
      }
      if (!std::isfinite(v->get<double>()) || std::abs(v->get<double>()) > 1e8) {
        return failure{errc::invalid_value, at + "/" + key + ": out of range"};
      }
    }
  }
  return list;
}

boost::asio::awaitable<result<nlohmann::json>> memory_backend::put_control_points(
    const nlohmann::json& list, const std::string& actor) {
  auto valid = validate_points(list, true);
  if (!valid) co_return valid.error();
  const std::lock_guard lock(mutex_);
  if (!database_up_) co_return failure{errc::db_unavailable, "the database is down"};
  control_points_ = list;
  auto& v = versions_["control_points"];
  if (v.is_null()) v = nlohmann::json::array();
  v.push_back({{"version", v.size() + 1}, {"by", actor}, {"control_points", list}});
  co_return control_points_;
}

boost::asio::awaitable<result<nlohmann::json>> memory_backend::put_targets(
    const nlohmann::json& list, const std::string& actor) {
  auto valid = validate_points(list, false);
  if (!valid) co_return valid.error();
  const std::lock_guard lock(mutex_);
  if (!database_up_) co_return failure{errc::db_unavailable, "the database is down"};
  targets_ = list;
  auto& v = versions_["targets"];
  if (v.is_null()) v = nlohmann::json::array();
  v.push_back({{"version", v.size() + 1}, {"by", actor}, {"targets", list}});
  co_return targets_;
}

boost::asio::awaitable<result<nlohmann::json>> memory_backend::list_history(std::string kind) {
  const std::lock_guard lock(mutex_);
  if (!database_up_) co_return failure{errc::db_unavailable, "the database is down"};
  const auto it = versions_.find(kind);
  co_return it == versions_.end() ? nlohmann::json::array() : it->second;
}

boost::asio::awaitable<result<std::vector<service::setup_record>>> memory_backend::setups(
    std::optional<std::string> station) {
  const std::lock_guard lock(mutex_);
  if (station && stations_.find(*station) == stations_.end()) {
    co_return failure{errc::unknown_station, "unknown station '" + *station + "'"};
  }
  std::vector<service::setup_record> out;
  for (const auto& s : setups_) {
    if (!station || s.station == *station) out.push_back(s);
  }
  co_return out;
}

void memory_backend::record_target_fix(const service::target_fix& value) {
  const std::lock_guard lock(mutex_);
  target_track_.push_back(value);
}

boost::asio::awaitable<result<std::vector<service::target_fix>>> memory_backend::target_track(
    const track_query& query) {
  const std::lock_guard lock(mutex_);
  if (!database_up_) co_return failure{errc::db_unavailable, "the database is down"};
  if (!has_target_locked(query.target)) {
    co_return failure{errc::unknown_target, "unknown target '" + query.target + "'"};
  }
  std::vector<service::target_fix> out;
  for (const auto& f : target_track_)
    if (f.target == query.target && (!query.from || f.t >= *query.from) &&
        (!query.to || f.t <= *query.to) && out.size() < query.limit)
      out.push_back(f);
  co_return out;
}

boost::asio::awaitable<result<std::vector<service::fix>>> memory_backend::tracks(
    const track_query& query) {
  const std::lock_guard lock(mutex_);
  if (!database_up_) co_return failure{errc::db_unavailable, "the database is down"};
  if (!has_target_locked(query.target)) {
    co_return failure{errc::unknown_target, "unknown target '" + query.target + "'"};
  }
  std::vector<service::fix> out;
  for (const auto& f : database_) {
    if (f.target != query.target) continue;
    if (query.station && f.station != *query.station) continue;
    if (query.from && f.measured_at < *query.from) continue;
    if (query.to && f.measured_at > *query.to) continue;
    if (out.size() == query.limit) break;
    out.push_back(f);
  }
  co_return out;
}

boost::asio::awaitable<result<service::availability_inputs>> memory_backend::availability_inputs(
    const availability_query& query) {
  const std::lock_guard lock(mutex_);
  if (!database_up_) co_return failure{errc::db_unavailable, "the database is down"};
  if (!has_target_locked(query.target)) co_return failure{errc::unknown_target, "unknown target"};
  std::map<std::string, std::vector<service::avail_epoch>> by_station;
  for (const auto& f : database_) {
    if (f.target != query.target) continue;
    if (query.from && f.measured_at < *query.from) continue;
    if (query.to && f.measured_at > *query.to) continue;
    const double a = f.covariance[0], b = f.covariance[1], c = f.covariance[4];
    const double major = (a + c) / 2 + std::sqrt((a - c) * (a - c) / 4 + b * b);
    by_station[f.station].push_back({f.measured_at, std::sqrt(std::max(major, 0.0)), true});
  }
  service::availability_inputs in;
  for (auto& [station, epochs] : by_station) {
    std::sort(epochs.begin(), epochs.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
    in.stations.push_back({station, std::move(epochs), {}});
  }
  co_return in;
}

boost::asio::awaitable<result<nlohmann::json>> memory_backend::analysis(
    const analysis_query& query) {
  const std::lock_guard lock(mutex_);
  if (!has_target_locked(query.target)) co_return failure{errc::unknown_target, "unknown target"};
  if (!query.truth) co_return failure{errc::invalid_value, "no ground truth given or configured"};
  double sn = 0.0, se = 0.0, sh = 0.0;
  std::size_t n = 0;
  for (const auto& f : database_) {
    if (f.target != query.target) continue;
    if (query.from && f.measured_at < *query.from) continue;
    if (query.to && f.measured_at > *query.to) continue;
    sn += std::pow(f.position.northing - query.truth->northing, 2);
    se += std::pow(f.position.easting - query.truth->easting, 2);
    sh += std::pow(f.position.height - query.truth->height, 2);
    ++n;
  }
  const double dn = n == 0 ? 1.0 : static_cast<double>(n);
  co_return nlohmann::json{{"target", query.target},
                           {"n", n},
                           {"rmse",
                            {{"northing", std::sqrt(sn / dn)},
                             {"easting", std::sqrt(se / dn)},
                             {"height", std::sqrt(sh / dn)},
                             {"3d", std::sqrt((sn + se + sh) / dn)}}}};
}

boost::asio::awaitable<result<std::vector<service::fix>>> memory_backend::fixes_since(
    std::string_view station, std::int64_t since_seq, std::size_t limit) {
  const std::lock_guard lock(mutex_);
  ++fixes_since_calls_;
  if (!database_up_) co_return failure{errc::db_unavailable, "the database is down"};
  if (stations_.find(station) == stations_.end()) {
    co_return failure{errc::unknown_station, "unknown station"};
  }
  std::vector<service::fix> out;
  for (const auto& f : database_) {
    if (f.station == station && f.seq > since_seq && out.size() < limit) out.push_back(f);
  }
  co_return out;
}

std::string memory_backend::extra_metrics() {
  return "# TYPE gyrorts_test_backend gauge\ngyrorts_test_backend 1\n";
}

boost::asio::awaitable<result<std::string>> memory_backend::start_gyro_calibration(
    const std::string& station, int runs, const std::string& role, const std::string& actor) {
  (void)role;
  const std::lock_guard lock(mutex_);
  const auto it = stations_.find(station);
  if (it == stations_.end())
    co_return failure{errc::unknown_station, "unknown station '" + station + "'"};
  if (!database_up_) co_return failure{errc::db_unavailable, "database down"};
  calibrations_.push_back({{"id", calibrations_.size() + 1},
                           {"station", station},
                           {"runs", runs},
                           {"by", actor},
                           {"accepted", false},
                           {"accepted_by", nullptr}});
  co_return std::string("calibrating_gyro");
}

boost::asio::awaitable<result<nlohmann::json>> memory_backend::gyro_calibrations(
    const std::string& station) {
  const std::lock_guard lock(mutex_);
  if (!stations_.contains(station))
    co_return failure{errc::unknown_station, "unknown station '" + station + "'"};
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : calibrations_)
    if (c["station"] == station) out.push_back(c);
  co_return out;
}

boost::asio::awaitable<result<nlohmann::json>> memory_backend::accept_gyro_calibration(
    const std::string& station, std::int64_t id, const std::string& actor) {
  const std::lock_guard lock(mutex_);
  if (!stations_.contains(station))
    co_return failure{errc::unknown_station, "unknown station '" + station + "'"};
  for (auto& c : calibrations_) {
    if (c["station"] != station || c["id"] != id) continue;
    if (c["accepted"] == true) co_return failure{errc::invalid_in_state, "already accepted"};
    c["accepted"] = true;
    c["accepted_by"] = actor;
    co_return c;
  }
  co_return failure{errc::unknown_id, "no gyro calibration " + std::to_string(id)};
}

command_request memory_backend::last_command() {
  const std::lock_guard lock(mutex_);
  return last_command_;
}

}  // namespace gyrorts::api::testing
