// connection.hpp: one MQTT client connection (libmosquitto) driven from an Asio strand by its
// socket.
#pragma once

#include "drivers/mqtt/backoff.hpp"
#include "drivers/mqtt/broker_url.hpp"

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

struct mosquitto;

namespace gyrorts::drivers::mqtt {

struct last_will {
  std::string topic;
  std::string payload;
  int qos = 1;
  bool retain = true;
};

struct connection_options {
  broker_url broker;
  std::string ca_file;  // mqtts: the CA certificates (PEM); empty: the system's
  std::string client_id;
  std::string username;  // empty: none
  std::string password;
  int keepalive_s = 30;
  // false: a persistent session, so that the broker keeps what it owes across a reconnect (needs
  // a fixed client_id).
  bool clean_session = false;
  std::optional<last_will> will;
  int max_inflight = 64;  // QoS 1 messages sent and not yet acknowledged, at most
  std::chrono::milliseconds backoff_first{250};
  std::chrono::milliseconds backoff_cap{10000};
};

// Called on the strand, from inside the connection's own calls.
struct connection_events {
  std::function<void(bool session_present)> connected;          // CONNACK accepted
  std::function<void(const std::string& reason)> disconnected;  // after `connected` only
  std::function<void(int mid)> delivered;  // QoS 1: its PUBACK came; QoS 0: it was written
  std::function<void(const std::string& line)> log;
};

// libmosquitto without its thread: the socket waits in an asio stream_descriptor (a dup of
// libmosquitto's descriptor, so that libmosquitto closing its own never races the reactor) for
// readability and, when libmosquitto wants it, writability; mosquitto_loop_read/write then do
// the work, and a 1 s timer runs mosquitto_loop_misc (keepalive). Lost connections are retried
// with backoff; messages of QoS 1 still unacknowledged are resent by libmosquitto after the
// reconnect. Every member function runs on the strand given to the constructor.
class connection {
 public:
  connection(boost::asio::any_io_executor strand, connection_options options,
             connection_events events);
  ~connection();
  connection(const connection&) = delete;
  connection& operator=(const connection&) = delete;

  // Connects, and keeps reconnecting until stop().
  void start();
  // Sends DISCONNECT (the broker then does not publish the will) and stops reconnecting.
  void stop();
  // CONNACK received and the socket still open.
  bool connected() const { return connected_; }
  // Hands a message to libmosquitto: its message id, or nothing (not connected, or refused).
  std::optional<int> publish(const std::string& topic, std::string_view payload, int qos,
                             bool retain);
  // Connections accepted by the broker since start(), the first included.
  std::uint64_t connections() const { return connections_.load(); }

 private:
  static void on_connect(struct mosquitto*, void* self, int rc, int flags);
  static void on_publish(struct mosquitto*, void* self, int mid);

  void attempt();
  void lost(const std::string& reason);
  void after_io(int rc);
  void arm_read();
  void arm_write();
  void arm_misc();
  void close_descriptor();
  void log(const std::string& line) const;

  boost::asio::any_io_executor strand_;
  connection_options options_;
  connection_events events_;
  struct mosquitto* mosq_ = nullptr;
  boost::asio::posix::stream_descriptor socket_;
  boost::asio::steady_timer retry_timer_;
  boost::asio::steady_timer misc_timer_;
  backoff backoff_;
  std::uint64_t generation_ = 0;  // a new one per socket: completions of an old one are ignored
  bool started_ = false;
  bool stopping_ = false;
  bool host_set_ = false;  // mosquitto_connect_async once, mosquitto_reconnect_async after
  bool open_ = false;      // a socket is being driven
  bool read_armed_ = false;
  bool write_armed_ = false;
  bool connected_ = false;
  std::atomic<std::uint64_t> connections_{0};
};

}  // namespace gyrorts::drivers::mqtt
