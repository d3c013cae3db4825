// node_manager.cpp: creating, starting and stopping the stations; the shared catalogue.
#include "service/station/node_manager.hpp"

#include <algorithm>

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/use_awaitable.hpp>

namespace gyrorts::service {

namespace asio = boost::asio;

node_manager::node_manager(asio::any_io_executor executor, service_config config,
                           instrument_factory make_instrument, result_sinks sinks)
    : executor_(std::move(executor)),
      config_(std::move(config)),
      make_instrument_(std::move(make_instrument)),
      sinks_(std::move(sinks)) {
  auto items = std::make_shared<catalogue>();
  items->control_points = config_.control_points;
  items->targets = config_.targets;
  items_ = std::move(items);
  // Each station's last set-up: the approximate position of its next one, and its corridors'
  // anchors (a corridor a PUT gave is the stored targets' version, served at start).
  std::vector<std::optional<setup_record>> restored;
  for (const auto& sc : config_.stations)
    restored.push_back(sinks_.last_setup ? sinks_.last_setup(sc.id) : std::nullopt);
  for (std::size_t i = 0; i < config_.stations.size(); ++i) {
    const auto& sc = config_.stations[i];
    station_sinks ss;
    ss.on_fix = sinks_.on_fix;
    ss.on_event = sinks_.on_event;
    ss.on_setup = sinks_.on_setup;
    ss.store_calibration = sinks_.store_calibration;
    ss.accepted_constant = sinks_.accepted_constant;
    const std::int64_t next_seq = (sinks_.last_seq ? sinks_.last_seq(sc.id) : 0) + 1;
    const std::int64_t next_setup = (sinks_.last_setup_id ? sinks_.last_setup_id(sc.id) : 0) + 1;
    auto strand = asio::make_strand(executor_);
    auto instrument = make_instrument_(strand, sc);
    stations_.push_back(std::make_shared<station>(
        std::move(strand), sc, site_model::make(config_.site, sc), items_, std::move(instrument),
        ss, next_seq, next_setup, std::move(restored[i])));
  }
}

void node_manager::start() {
  for (const auto& s : stations_) s->start();
}

asio::awaitable<void> node_manager::shutdown() {
  for (const auto& s : stations_) co_await s->shutdown();
}

std::shared_ptr<station> node_manager::find(std::string_view id) const {
  for (const auto& s : stations_)
    if (s->id() == id) return s;
  return nullptr;
}

std::shared_ptr<const catalogue> node_manager::items() const {
  std::lock_guard lock(mutex_);
  return items_;
}

void node_manager::replace(std::shared_ptr<const catalogue> next, bool reanchor) {
  {
    std::lock_guard lock(mutex_);
    items_ = next;
  }
  for (const auto& s : stations_) s->replace_catalogue(next, reanchor);
}

namespace {

// The first id a station uses that `list` lacks, as a refusal; none when every one is there.
template <class Item, class Uses>
result<void> every_used_id_in(const std::vector<station_config>& stations,
                              const std::vector<Item>& list, Uses uses, const char* what) {
  for (const auto& s : stations)
    for (const auto& id : uses(s)) {
      const bool present =
          std::any_of(list.begin(), list.end(), [&](const Item& item) { return item.id == id; });
      if (!present)
        return failure(errc::invalid_value,
                       std::string(what) + " \"" + id + "\" is used by station " + s.id);
    }
  return {};
}

}  // namespace

result<void> node_manager::check_control_points(
    const std::vector<control_point_config>& list) const {
  return every_used_id_in(
      config_.stations, list,
      [](const station_config& s) -> const auto& { return s.control_points; }, "control point");
}

result<void> node_manager::check_targets(const std::vector<target_config>& list) const {
  return every_used_id_in(
      config_.stations, list, [](const station_config& s) -> const auto& { return s.targets; },
      "target");
}

result<void> node_manager::replace_control_points(std::vector<control_point_config> list,
                                                  std::int64_t version) {
  if (auto used = check_control_points(list); !used) return used;
  auto next = std::make_shared<catalogue>(*items());
  next->control_points = std::move(list);
  next->control_points_version = version;
  replace(std::move(next));
  return {};
}

result<void> node_manager::replace_targets(std::vector<target_config> list, std::int64_t version) {
  if (auto used = check_targets(list); !used) return used;
  auto next = std::make_shared<catalogue>(*items());
  next->targets = std::move(list);
  next->targets_version = version;
  next->configured.clear();
  for (const auto& t : next->targets)
    for (const auto& c : config_.targets)
      if (c.id == t.id && !same_region(c.region, t.region)) next->configured[t.id] = c.region;
  // The corridors given are where the face is now: each is anchored at the current set-up.
  replace(std::move(next), true);
  return {};
}

void node_manager::set_list_versions(std::int64_t control_points_version,
                                     std::int64_t targets_version) {
  auto next = std::make_shared<catalogue>(*items());
  next->control_points_version = control_points_version;
  next->targets_version = targets_version;
  replace(std::move(next));
}

}  // namespace gyrorts::service
