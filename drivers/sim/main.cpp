// main.cpp: gyrorts-sim: load the scene, bind a GeoCOM port per station and the control port, print
// them, run until SIGINT/SIGTERM (exit 0). Exit 2 for bad usage or an invalid scene, 1 when a port
// cannot be bound. With --replay, the replay of a trace instead (replay_run.hpp).
#include "drivers/cli/options.hpp"
#include "drivers/cli/version.hpp"
#include "drivers/sim/cli.hpp"
#include "drivers/sim/control_server.hpp"
#include "drivers/sim/geocom_server.hpp"
#include "drivers/sim/replay_run.hpp"
#include "drivers/sim/scene.hpp"
#include "drivers/sim/scene_error.hpp"
#include "drivers/sim/simulator.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/signal_set.hpp>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <variant>
#include <vector>

namespace asio = boost::asio;
using asio::ip::tcp;
using namespace gyrorts::sim;

int main(int argc, char** argv) {
  const auto parsed = parse_cli(std::vector<std::string>(argv + 1, argv + argc));
  if (const auto* error = std::get_if<cli_error>(&parsed))
    return gyrorts::cli::report_usage_error(std::cerr, "gyrorts-sim", error->message,
                                            gyrorts::cli::first_line(usage_text));
  const auto& options = std::get<cli_options>(parsed);
  if (options.help) {
    std::cout << usage_text;
    return 0;
  }
  if (options.version) {
    std::cout << gyrorts::build::version_line("gyrorts-sim") << "\n";
    return 0;
  }
  if (!options.replay.empty()) return run_replay(options);

  std::unique_ptr<simulator> sim;
  try {
    auto document = read_scene_json(options.scene);
    const scene s = parse_scene(document);
    sim = std::make_unique<simulator>(std::move(document), options.seed.value_or(s.seed),
                                      options.truth_log);
  } catch (const scene_error& e) {
    std::cerr << "gyrorts-sim: " << options.scene << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "gyrorts-sim: " << e.what() << "\n";
    return 2;
  }

  std::vector<std::string> station_ids;
  for (std::size_t i = 0; i < sim->station_count(); ++i) station_ids.push_back(sim->station_id(i));
  const auto listens = station_listens(options.listens, station_ids);
  if (const auto* error = std::get_if<cli_error>(&listens))
    return gyrorts::cli::report_usage_error(std::cerr, "gyrorts-sim", error->message,
                                            gyrorts::cli::first_line(usage_text));

  asio::io_context io;
  std::vector<std::unique_ptr<geocom_server>> geocom;
  std::unique_ptr<control_server> control;
  try {
    const auto& at = std::get<std::vector<host_port>>(listens);
    for (std::size_t i = 0; i < at.size(); ++i) {
      geocom.push_back(std::make_unique<geocom_server>(
          io, tcp::endpoint(asio::ip::make_address(at[i].host), at[i].port), *sim, i));
    }
    if (options.control) {
      control = std::make_unique<control_server>(
          io, tcp::endpoint(asio::ip::make_address(options.control->host), options.control->port),
          *sim);
    }
  } catch (const std::exception& e) {
    std::cerr << "gyrorts-sim: cannot listen: " << e.what() << "\n";
    return 1;
  }

  asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) {
    for (auto& g : geocom) g->stop();
    if (control) control->stop();
    io.stop();
  });

  for (auto& g : geocom) g->start();
  if (control) control->start();
  // geocom_port: the first station's (what a one-station client reads); geocom_ports: every one.
  nlohmann::ordered_json ports = {{"geocom_port", geocom.front()->port()}};
  ports["control_port"] =
      control ? nlohmann::ordered_json(control->port()) : nlohmann::ordered_json(nullptr);
  ports["geocom_ports"] = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < geocom.size(); ++i) {
    ports["geocom_ports"][station_ids[i]] = geocom[i]->port();
  }
  std::cout << ports.dump() << std::endl;

  io.run();
  std::cerr << "gyrorts-sim: stopped after " << sim->requests() << " requests\n";
  return 0;
}
