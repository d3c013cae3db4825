// stream_clients.hpp: M WebSocket clients of /api/v1/stream on one thread: per-station seq
// checks, end-to-end latency (simulator epoch -> frame received) and the service's epoch error.
#pragma once

#include "tools/load/histogram.hpp"
#include "tools/load/sim_farm.hpp"

#include <boost/asio/io_context.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace gyrorts::load {

struct client_stats {
  bool connected = false;
  bool closed_early = false;  // the connection ended before stop()
  std::string close_reason;   // close code and reason, or the error
  double closed_after_s = 0;  // closed early: seconds after the clients started
  std::uint64_t fixes = 0;    // fix frames received (whole run)
  std::uint64_t states = 0;   // state frames received
  std::uint64_t gaps = 0;     // seqs missing between consecutive fixes of a station
  std::uint64_t gap_events = 0;
  std::uint64_t out_of_order = 0;  // seq not above the previous one of its station
  std::uint64_t unparsed = 0;
  std::vector<std::int64_t> last_seq;  // per station, 0: none yet
};

struct stream_totals {
  std::uint64_t fixes = 0, states = 0, gaps = 0, gap_events = 0, out_of_order = 0, unparsed = 0;
  std::uint64_t connected = 0, closed_early = 0;
  double first_close_after_s = -1;  // -1: none closed early
  std::vector<std::string> close_reasons;
};

class stream_clients {
 public:
  stream_clients(std::string host, std::uint16_t port, std::string token, std::size_t clients,
                 std::size_t stations, const epoch_index& epochs, double rate_hz);
  ~stream_clients();
  stream_clients(const stream_clients&) = delete;
  stream_clients& operator=(const stream_clients&) = delete;

  void start();
  // Waits until every client completed its handshake (or failed); false on timeout.
  bool wait_connected(std::chrono::seconds timeout);
  // Latencies are recorded only while measuring.
  void set_measuring(bool on) { measuring_.store(on); }
  void stop();

  // Fix frames received by all clients so far (any thread).
  std::uint64_t fixes_received() const { return received_.load(); }
  // Valid after stop().
  const latency_histogram& end_to_end() const { return end_to_end_; }
  const latency_histogram& epoch_error() const { return epoch_error_; }
  std::uint64_t unmatched() const { return unmatched_; }
  std::uint64_t measured_fixes() const { return measured_; }
  stream_totals totals() const;
  const std::vector<client_stats>& clients() const { return stats_; }

 private:
  struct client;
  void on_message(client_stats& s, std::string_view text);

  boost::asio::io_context io_;
  std::string host_;
  std::uint16_t port_;
  std::string token_;
  const epoch_index& epochs_;
  std::int64_t tolerance_us_;
  std::vector<client_stats> stats_;
  std::vector<std::shared_ptr<client>> clients_;
  std::thread thread_;
  std::chrono::steady_clock::time_point started_;
  std::atomic<bool> measuring_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> handshakes_{0};
  std::atomic<std::uint64_t> received_{0};
  latency_histogram end_to_end_;   // us: frame received - simulator epoch
  latency_histogram epoch_error_;  // us: |service's "t" - simulator epoch|
  std::uint64_t unmatched_ = 0;
  std::uint64_t measured_ = 0;
};

// The UTC microseconds of "YYYY-MM-DDTHH:MM:SS.ffffffZ", or -1.
std::int64_t parse_utc_micros(std::string_view text);

}  // namespace gyrorts::load
