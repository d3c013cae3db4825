// station_rig.cpp: building, running and instructing a station over the scripted instrument.
#include "tests/service/station_rig.hpp"

#include "geo/angles.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/strand.hpp>

#include <optional>

namespace gyrorts::test {
namespace asio = boost::asio;

station_rig::station_rig() {
  auto& s = *script;
  s.station = {5000.0, 3000.0, -300.0};
  s.instrument_height = 0.0;  // hung from the support: the mark is the instrument
  s.omega = geo::deg_to_rad(30.0);
  s.prisms = {{"CP1", {4960.0, 2980.0, -301.0}, 0.1},
              {"CP2", {4970.0, 3035.0, -299.5}, 0.1},
              {"face-1", {5040.0, 3000.0, -300.5}, 0.3}};

  service::control_point_config cp1{"CP1", 4960.0, 2980.0, -301.0, {0.001, 0.001, 0.001}, 0.0, 0.1};
  service::control_point_config cp2{"CP2", 4970.0, 3035.0, -299.5, {0.001, 0.001, 0.001}, 0.0, 0.1};
  service::target_config face;
  face.id = "face-1";
  face.reflector_height = 0.3;
  face.region = {5040.0, 2950.0, 5040.0, 3050.0, 3.0, -305.0, -295.0};
  items->control_points = {cp1, cp2};
  items->targets = {face};

  config.id = "rts-1";
  // The approximate position is 0.28 m off the true one.
  config.approx_northing = 5000.2;
  config.approx_easting = 3000.2;
  config.approx_height = -300.0;
  config.approx_tolerance = 2.0;
  config.control_points = {"CP1"};
  config.targets = {"face-1"};
  config.setup_method = "backsight";
  config.search_window_deg = 6.0;
  config.rate_hz = 20.0;  // tracking polls every 50 ms, the most the configuration allows
  config.link_check = std::chrono::milliseconds(20);
  config.automatic = false;
  config.gyro_sigma_arcsec = 20.0;
}

namespace {

asio::awaitable<service::result<service::records::gyro_calibration_record>> fake_store(
    station_rig* rig, service::records::gyro_calibration_record c) {
  if (rig->store_fails) co_return service::failure(service::errc::db_unavailable, "store down");
  c.id = static_cast<std::int64_t>(rig->calibrations.size()) + 1;
  rig->calibrations.push_back(c);
  co_return c;
}

}  // namespace

void station_rig::start() {
  service::site_config site;  // grid scale and convergence are set below: the world is plain
  site.lat_deg = 35.0;
  site.lon_deg = 117.0;
  service::site_model model{geo::crs::of_site("", site.lat_deg, site.lon_deg), {}, 0.0};
  model.reduction.refraction_k = 0.13;
  model.reduction.earth_radius = 6371000.0;
  model.reduction.mean_height = 0.0;
  model.reduction.grid_scale = 1.0;
  service::station_sinks sinks;
  sinks.on_event = [this](const service::station_event& e) {
    events.push_back(e);
  };
  sinks.on_fix = [this](const service::fix& f) {
    fixes.push_back(f);
  };
  sinks.on_setup = [this](const service::setup_record& r) {
    setups.push_back(r);
  };
  sinks.store_calibration = [this](service::records::gyro_calibration_record c) {
    return fake_store(this, std::move(c));
  };
  sinks.accepted_constant = [this](const std::string&) {
    return accepted;
  };
  station = std::make_shared<service::station>(
      asio::make_strand(asio::any_io_executor(io.get_executor())), config, std::move(model), items,
      std::make_unique<scripted_instrument>(script), std::move(sinks), 1, 1);
  station->start();
}

station_rig::~station_rig() {
  shutdown();
}

bool station_rig::shutdown() {
  if (!station || stopped_) return true;
  stopped_ = true;
  bool done = false;
  asio::co_spawn(io, station->shutdown(), [&](std::exception_ptr) { done = true; });
  return run_until([&] { return done; });
}

service::station_state station_rig::state() const {
  return station->view().state;
}

bool station_rig::run_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    io.restart();
    io.run_for(std::chrono::milliseconds(1));
  }
  return done();
}

bool station_rig::reach(service::station_state s, std::chrono::milliseconds limit) {
  return run_until([&] { return state() == s; }, limit);
}

service::result<std::string> station_rig::command(const std::string& name,
                                                  std::optional<std::string> target) {
  std::optional<service::result<std::string>> answer;
  asio::co_spawn(
      io, station->command(name, std::move(target), "operator", "test"),
      [&](std::exception_ptr, service::result<std::string> r) { answer = std::move(r); });
  run_until([&] { return answer.has_value(); });
  if (!answer) return service::failure(service::errc::busy, "no answer");
  return *answer;
}

service::result<std::string> station_rig::calibrate(int runs) {
  std::optional<service::result<std::string>> answer;
  asio::co_spawn(
      io, station->start_gyro_calibration(runs, "operator", "test"),
      [&](std::exception_ptr, service::result<std::string> r) { answer = std::move(r); });
  run_until([&] { return answer.has_value(); });
  if (!answer) return service::failure(service::errc::busy, "no answer");
  return *answer;
}

std::vector<std::string> station_rig::transitions() const {
  std::vector<std::string> out;
  for (const auto& e : events) {
    if (e.type != service::station_event::kind::state_change) continue;
    const auto word = e.reason.substr(0, e.reason.find_first_of(" :"));
    out.push_back(e.from_state + " -" + word + "-> " + e.state);
  }
  return out;
}

bool station_rig::saw_transition(const std::string& from, const std::string& to) const {
  for (const auto& e : events)
    if (e.type == service::station_event::kind::state_change && e.from_state == from &&
        e.state == to)
      return true;
  return false;
}

bool station_rig::saw_transition(const std::string& from, const std::string& event,
                                 const std::string& to) const {
  for (const auto& e : events)
    if (e.type == service::station_event::kind::state_change && e.from_state == from &&
        e.state == to && e.reason.rfind(event, 0) == 0)
      return true;
  return false;
}

std::size_t station_rig::entries(const std::string& state) const {
  std::size_t n = 0;
  for (const auto& e : events)
    if (e.type == service::station_event::kind::state_change && e.state == state) ++n;
  return n;
}

const service::station_event* station_rig::last_change_to(const std::string& state) const {
  for (auto it = events.rbegin(); it != events.rend(); ++it)
    if (it->type == service::station_event::kind::state_change && it->state == state) return &*it;
  return nullptr;
}

}  // namespace gyrorts::test
