// sim_harness.hpp: gyrorts-sim as a child process and the service's stations in-process, for tests.
#pragma once

#include "child_process.hpp"
#include "service/config/config.hpp"
#include "service/fix.hpp"
#include "service/station/instrument_factory.hpp"
#include "service/station/node_manager.hpp"
#include "service/station_event.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/use_future.hpp>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

namespace gyrorts::testing {

inline std::filesystem::path temp_dir(const std::string& name) {
  auto dir =
      std::filesystem::temp_directory_path() / ("gyrorts-" + name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return nlohmann::json::parse(text.str(), nullptr, true, true);
}

inline void write_json(const std::filesystem::path& path, const nlohmann::json& doc) {
  std::ofstream(path) << doc.dump(2);
}

// gyrorts-sim on ephemeral loopback ports, reading the scene from `scene`.
class sim_process {
 public:
  sim_process(const std::filesystem::path& scene, const std::filesystem::path& truth_log)
      : child_({GYRORTS_SIM_PATH, "--scene", scene.string(), "--listen", "127.0.0.1:0", "--control",
                "127.0.0.1:0", "--truth-log", truth_log.string()}) {
    const auto line = child_.read_line();
    const auto ports = nlohmann::json::parse(line);
    geocom_port = ports.at("geocom_port").get<std::uint16_t>();
    control_port = ports.at("control_port").get<std::uint16_t>();
  }
  int stop() { return child_.stop(SIGTERM); }

  std::uint16_t geocom_port = 0;
  std::uint16_t control_port = 0;

 private:
  child_process child_;
};

// The truth log's observations: the true position of each prism measured.
struct truth_observation {
  std::string prism;
  geo::grid_point position;
};

inline std::vector<truth_observation> read_truth_log(const std::filesystem::path& path) {
  std::vector<truth_observation> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("kind", "") != "observation" || !j.contains("prism") ||
        !j.at("prism").is_string())
      continue;
    const auto& t = j.at("true");
    out.push_back({j.at("prism").get<std::string>(),
                   {t.at("northing").get<double>(), t.at("easting").get<double>(),
                    t.at("height").get<double>()}});
  }
  return out;
}

// The stations of a config, run in-process on two threads, recording what they publish.
class service_harness {
 public:
  explicit service_harness(service::service_config config) : work_(io_.get_executor()) {
    service::result_sinks sinks;
    sinks.on_fix = [this](const service::fix& f) {
      std::lock_guard lock(mutex_);
      fixes_.push_back(f);
      changed_.notify_all();
    };
    sinks.on_event = [this](const service::station_event& e) {
      std::lock_guard lock(mutex_);
      events_.push_back(e);
      changed_.notify_all();
    };
    sinks.on_setup = [this](const service::setup_record& s) {
      std::lock_guard lock(mutex_);
      setups_.push_back(s);
    };
    nodes_ = std::make_unique<service::node_manager>(
        io_.get_executor(), std::move(config),
        [](boost::asio::any_io_executor strand, const service::station_config& s) {
          return service::make_geocom_instrument(std::move(strand), s);
        },
        sinks);
    nodes_->start();
    for (int i = 0; i < 2; ++i) threads_.emplace_back([this] { io_.run(); });
  }

  ~service_harness() {
    boost::asio::co_spawn(io_, nodes_->shutdown(), boost::asio::use_future).wait();
    work_.reset();
    io_.stop();
    for (auto& t : threads_) t.join();
  }

  service::node_manager& nodes() { return *nodes_; }

  // Waits until `done` holds over the fixes and events recorded; false on timeout.
  bool wait_for(const std::function<bool(const std::vector<service::fix>&,
                                         const std::vector<service::station_event>&)>& done,
                std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return done(fixes_, events_); });
  }

  std::vector<service::fix> fixes() {
    std::lock_guard lock(mutex_);
    return fixes_;
  }
  std::vector<service::station_event> events() {
    std::lock_guard lock(mutex_);
    return events_;
  }
  std::vector<service::setup_record> setups() {
    std::lock_guard lock(mutex_);
    return setups_;
  }

  // Runs a station command and waits for its answer.
  service::result<std::string> command(const std::string& station, const std::string& name,
                                       std::optional<std::string> target = std::nullopt) {
    auto s = nodes_->find(station);
    return boost::asio::co_spawn(io_, s->command(name, std::move(target), "operator", "test"),
                                 boost::asio::use_future)
        .get();
  }

 private:
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  std::unique_ptr<service::node_manager> nodes_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<service::fix> fixes_;
  std::vector<service::station_event> events_;
  std::vector<service::setup_record> setups_;
};

}  // namespace gyrorts::testing
