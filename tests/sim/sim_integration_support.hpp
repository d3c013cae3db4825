// sim_integration_support.hpp: what the integration tests share: running the project's GeoCOM
// client synchronously, a raw line client, and the truth-log analysis against the noise model.
#pragma once

#include "drivers/geocom/config.hpp"
#include "drivers/geocom/geocom_instrument.hpp"
#include "sim_process.hpp"
#include "sim_test_support.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/use_future.hpp>
#include <boost/asio/write.hpp>

#include <gtest/gtest.h>

#include <future>
#include <optional>

namespace gyrorts::sim::test {

// Runs one coroutine of the client to completion on `io`.
template <class T>
T run(boost::asio::io_context& io, const geocom::geocom_client::executor_type& executor,
      boost::asio::awaitable<T> op) {
  auto done = boost::asio::co_spawn(executor, std::move(op), boost::asio::use_future);
  io.restart();
  while (done.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
    io.run_one_for(std::chrono::milliseconds(50));
    if (io.stopped()) io.restart();
  }
  return done.get();
}

inline geocom::config client_config(std::uint16_t port) {
  geocom::config c;
  c.port = port;
  c.timeout.poll_interval = std::chrono::milliseconds(20);
  c.timeout.normal = std::chrono::milliseconds(3000);
  c.reconnect_initial = std::chrono::milliseconds(20);
  c.reconnect_attempts = 3;
  return c;
}

// The project's instrument driver on its own io_context.
struct client {
  boost::asio::io_context io;
  geocom::geocom_instrument instrument;
  explicit client(const geocom::config& c) : instrument(io.get_executor(), c) {}
  template <class T>
  T operator()(boost::asio::awaitable<T> op) {
    return run(io, instrument.executor(), std::move(op));
  }
};

// A blocking line client for byte-exact exchanges.
class raw_client {
 public:
  explicit raw_client(std::uint16_t port) : socket_(io_) {
    socket_.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  }
  void send(const std::string& bytes) { boost::asio::write(socket_, boost::asio::buffer(bytes)); }
  // The next line with its CR LF, or nothing within the timeout; "EOF" when the peer closed.
  std::optional<std::string> line(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto lf = pending_.find('\n');
      if (lf != std::string::npos) {
        std::string out = pending_.substr(0, lf + 1);
        pending_.erase(0, lf + 1);
        return out;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{socket_.native_handle(), POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      char buffer[4096];
      const auto n = ::read(socket_.native_handle(), buffer, sizeof buffer);
      if (n <= 0) return std::string("EOF");
      pending_.append(buffer, static_cast<std::size_t>(n));
    }
  }
  std::string call(const std::string& request) {
    send(request);
    return line().value_or("(timeout)");
  }

 private:
  boost::asio::io_context io_;
  boost::asio::ip::tcp::socket socket_;
  std::string pending_;
};

inline std::string request_line(std::uint32_t rpc, const std::vector<std::string>& params = {}) {
  return geocom::encode_request({rpc, std::nullopt, params});
}

// One served observation of the truth log with its true sight and the scene's sigmas.
struct judged_observation {
  std::string prism;
  double dhz = 0.0, dv = 0.0, ds = 0.0;         // served minus true
  double sigma_angle = 0.0, sigma_slope = 0.0;  // the scene's noise with resolution
  double slope = 0.0, v = 0.0;
};

// Judges every truth-log observation with a distance: the angles against the prism at the angle
// epoch, the slope against the prism at the distance epoch, both seen from the logged station.
inline std::vector<judged_observation> judge(const scene& s,
                                             const std::vector<nlohmann::json>& log) {
  std::vector<judged_observation> out;
  const auto& rts = s.rts;
  const double q_a = rts.angle_resolution, q_s = rts.distance_resolution;
  const double sigma_angle = std::sqrt(rts.angle_sigma * rts.angle_sigma + q_a * q_a / 12.0);
  for (const auto& line : log) {
    if (line["kind"] != "observation" || line["served"]["slope"].is_null() ||
        line["prism"].is_null()) {
      continue;
    }
    const std::string id = line["prism"];
    double reflector = 0.0;
    for (const auto* list : {&s.control_points, &s.targets}) {
      for (const auto& p : *list) {
        if (p.id == id) reflector = p.reflector_height;
      }
    }
    const auto& st = line["station_truth"];
    const geo::grid_point station{st["northing"], st["easting"], st["height"]};
    const double omega = st["orientation_rad"];
    const auto mark = [](const nlohmann::json& p) {
      return geo::grid_point{p["northing"], p["easting"], p["height"]};
    };
    const auto at_angles = expect_sight(s, station, omega, mark(line["true"]), reflector);
    const auto at_distance =
        expect_sight(s, station, omega, mark(line["true_at_distance"]), reflector);
    double hz = line["served"]["hz"], v = line["served"]["v"];
    if (v > geo::pi) {
      hz = geo::normalize_2pi(hz - geo::pi);
      v = geo::two_pi - v;
    }
    judged_observation j;
    j.prism = id;
    j.dhz = geo::angle_difference(hz, at_angles.hz);
    j.dv = v - at_angles.v;
    j.ds = line["served"]["slope"].get<double>() - at_distance.slope;
    j.sigma_angle = sigma_angle;
    const double sd = rts.distance_sigma_a + rts.distance_sigma_ppm * 1e-6 * at_distance.slope;
    j.sigma_slope = std::sqrt(sd * sd + q_s * q_s / 12.0);
    j.slope = at_distance.slope;
    j.v = at_angles.v;
    out.push_back(j);
  }
  return out;
}

// The pooled z-scores of the three observables have mean 0 and sd 1, each within 4.5 of its own
// standard errors (1/sqrt(n) for the mean, 1/sqrt(2 (n - 1)) for the sd).
inline void expect_noise_model(const std::vector<judged_observation>& obs) {
  ASSERT_GT(obs.size(), 30u);
  std::vector<double> zhz, zv, zs;
  for (const auto& o : obs) {
    zhz.push_back(o.dhz / o.sigma_angle);
    zv.push_back(o.dv / o.sigma_angle);
    zs.push_back(o.ds / o.sigma_slope);
  }
  const double n = static_cast<double>(obs.size());
  const double mean_tolerance = 4.5 / std::sqrt(n);
  const double sd_tolerance = 4.5 / std::sqrt(2.0 * (n - 1.0));
  const char* names[] = {"hz", "v", "slope"};
  int i = 0;
  for (const auto* z : {&zhz, &zv, &zs}) {
    const auto st = stats_of(*z);
    EXPECT_NEAR(st.mean, 0.0, mean_tolerance) << names[i] << ", n = " << st.n;
    EXPECT_NEAR(st.sd, 1.0, sd_tolerance) << names[i] << ", n = " << st.n;
    ++i;
  }
}

}  // namespace gyrorts::sim::test
