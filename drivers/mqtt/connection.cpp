// connection.cpp: libmosquitto on an Asio strand: connect, read/write readiness, keepalive,
// backoff.
#include "drivers/mqtt/connection.hpp"

#include <fcntl.h>
#include <mosquitto.h>
#include <unistd.h>
#include <boost/asio/post.hpp>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace gyrorts::drivers::mqtt {

namespace asio = boost::asio;

namespace {

std::string error_text(int rc) {
  if (rc == MOSQ_ERR_ERRNO) return std::strerror(errno);
  return mosquitto_strerror(rc);
}

void check(int rc, const char* what) {
  if (rc != MOSQ_ERR_SUCCESS)
    throw std::runtime_error(std::string("mqtt: ") + what + ": " + error_text(rc));
}

}  // namespace

connection::connection(asio::any_io_executor strand, connection_options options,
                       connection_events events)
    : strand_(std::move(strand)),
      options_(std::move(options)),
      events_(std::move(events)),
      socket_(strand_),
      retry_timer_(strand_),
      misc_timer_(strand_),
      backoff_(options_.backoff_first, options_.backoff_cap) {
  static std::once_flag init;
  std::call_once(init, [] { mosquitto_lib_init(); });
  if (options_.client_id.empty() && !options_.clean_session)
    throw std::invalid_argument("mqtt: a persistent session needs a client id");
  mosq_ = mosquitto_new(options_.client_id.empty() ? nullptr : options_.client_id.c_str(),
                        options_.clean_session, this);
  if (mosq_ == nullptr) throw std::runtime_error("mqtt: mosquitto_new failed");
  try {
    check(mosquitto_int_option(mosq_, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311),
          "protocol version");
    check(mosquitto_int_option(mosq_, MOSQ_OPT_TCP_NODELAY, 1), "TCP_NODELAY");
    check(mosquitto_max_inflight_messages_set(mosq_, static_cast<unsigned>(options_.max_inflight)),
          "max inflight");
    if (!options_.username.empty())
      check(mosquitto_username_pw_set(
                mosq_, options_.username.c_str(),
                options_.password.empty() ? nullptr : options_.password.c_str()),
            "username");
    if (options_.will) {
      const auto& w = *options_.will;
      check(mosquitto_will_set(mosq_, w.topic.c_str(), static_cast<int>(w.payload.size()),
                               w.payload.data(), w.qos, w.retain),
            "last will");
    }
    if (options_.broker.tls) {
      if (options_.ca_file.empty()) {
        check(mosquitto_int_option(mosq_, MOSQ_OPT_TLS_USE_OS_CERTS, 1), "system CA certificates");
      } else {
        check(
            mosquitto_tls_set(mosq_, options_.ca_file.c_str(), nullptr, nullptr, nullptr, nullptr),
            "CA file");
      }
    }
  } catch (...) {
    mosquitto_destroy(mosq_);
    throw;
  }
  mosquitto_connect_with_flags_callback_set(mosq_, &connection::on_connect);
  mosquitto_publish_callback_set(mosq_, &connection::on_publish);
}

connection::~connection() {
  close_descriptor();
  mosquitto_destroy(mosq_);
}

void connection::log(const std::string& line) const {
  if (events_.log) events_.log(line);
}

void connection::start() {
  if (started_) return;
  started_ = true;
  attempt();
  arm_misc();
}

void connection::attempt() {
  if (stopping_) return;
  const auto& b = options_.broker;
  const int rc = host_set_
                     ? mosquitto_reconnect_async(mosq_)
                     : mosquitto_connect_async(mosq_, b.host.c_str(), b.port, options_.keepalive_s);
  host_set_ = true;
  const int fd = mosquitto_socket(mosq_);
  if (rc != MOSQ_ERR_SUCCESS || fd < 0) {
    lost("cannot connect to " + b.host + ":" + std::to_string(b.port) + ": " + error_text(rc));
    return;
  }
  const int mine = ::fcntl(fd, F_DUPFD_CLOEXEC, 0);
  if (mine < 0) {
    lost(std::string("dup: ") + std::strerror(errno));
    return;
  }
  ++generation_;
  boost::system::error_code ec;
  socket_.assign(mine, ec);
  if (ec) {
    ::close(mine);
    lost("cannot watch the socket: " + ec.message());
    return;
  }
  open_ = true;
  after_io(MOSQ_ERR_SUCCESS);
}

void connection::close_descriptor() {
  ++generation_;
  read_armed_ = write_armed_ = false;
  open_ = false;
  boost::system::error_code ec;
  if (socket_.is_open()) socket_.close(ec);
}

void connection::lost(const std::string& reason) {
  const bool was_connected = connected_;
  connected_ = false;
  close_descriptor();
  if (was_connected) {
    log("connection to the broker lost: " + reason);
    if (events_.disconnected) events_.disconnected(reason);
  }
  if (stopping_) return;
  const auto delay = backoff_.next();
  if (!was_connected) log(reason + "; next attempt in " + std::to_string(delay.count()) + " ms");
  retry_timer_.expires_after(delay);
  retry_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) attempt();
  });
}

// After every call into libmosquitto that may have read, written or closed: carries on waiting,
// or notices that the connection is gone.
void connection::after_io(int rc) {
  if (!open_) return;
  if (rc != MOSQ_ERR_SUCCESS || mosquitto_socket(mosq_) < 0) {
    lost(rc == MOSQ_ERR_SUCCESS ? std::string("closed") : error_text(rc));
    return;
  }
  if (!read_armed_) arm_read();
  if (!write_armed_ && mosquitto_want_write(mosq_)) arm_write();
}

void connection::arm_read() {
  read_armed_ = true;
  socket_.async_wait(asio::posix::descriptor_base::wait_read,
                     [this, gen = generation_](const boost::system::error_code& ec) {
                       if (ec || gen != generation_) return;
                       read_armed_ = false;
                       int rc = mosquitto_loop_read(mosq_, 1);
                       // A TLS handshake in progress also wants writing: loop_read drives it.
                       after_io(rc);
                     });
}

void connection::arm_write() {
  write_armed_ = true;
  socket_.async_wait(asio::posix::descriptor_base::wait_write,
                     [this, gen = generation_](const boost::system::error_code& ec) {
                       if (ec || gen != generation_) return;
                       write_armed_ = false;
                       int rc = mosquitto_loop_write(mosq_, 1);
                       // While a TLS handshake is in progress loop_write does nothing and
                       // loop_read takes the next step of it.
                       if (rc == MOSQ_ERR_SUCCESS && options_.broker.tls)
                         rc = mosquitto_loop_read(mosq_, 1);
                       after_io(rc);
                     });
}

void connection::arm_misc() {
  misc_timer_.expires_after(std::chrono::seconds(1));
  misc_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || stopping_) return;
    if (open_) after_io(mosquitto_loop_misc(mosq_));
    arm_misc();
  });
}

std::optional<int> connection::publish(const std::string& topic, std::string_view payload, int qos,
                                       bool retain) {
  if (!connected_) return std::nullopt;
  int mid = 0;
  const int rc = mosquitto_publish(mosq_, &mid, topic.c_str(), static_cast<int>(payload.size()),
                                   payload.data(), qos, retain);
  if (rc != MOSQ_ERR_SUCCESS) {
    if (rc == MOSQ_ERR_NO_CONN || rc == MOSQ_ERR_CONN_LOST || rc == MOSQ_ERR_ERRNO) {
      after_io(rc);
    } else {
      log("publish to " + topic + " refused: " + error_text(rc));
    }
    return std::nullopt;
  }
  after_io(MOSQ_ERR_SUCCESS);
  return mid;
}

void connection::stop() {
  if (stopping_) return;
  stopping_ = true;
  retry_timer_.cancel();
  misc_timer_.cancel();
  if (open_) {
    // DISCONNECT is written at once when the socket takes it; the broker then drops the will.
    mosquitto_disconnect(mosq_);
    if (mosquitto_want_write(mosq_)) mosquitto_loop_write(mosq_, 1);
  }
  connected_ = false;
  close_descriptor();
}

void connection::on_connect(struct mosquitto*, void* self, int rc, int flags) {
  auto* c = static_cast<connection*>(self);
  if (rc != 0) {
    c->log(std::string("the broker refused the connection: ") + mosquitto_connack_string(rc));
    return;  // loop_read returns an error next, and lost() retries with backoff
  }
  c->connected_ = true;
  c->backoff_.reset();
  ++c->connections_;
  c->log("connected to " + c->options_.broker.host + ":" + std::to_string(c->options_.broker.port) +
         ((flags & 1) != 0 ? " (session resumed)" : ""));
  if (c->events_.connected) c->events_.connected((flags & 1) != 0);
}

void connection::on_publish(struct mosquitto*, void* self, int mid) {
  auto* c = static_cast<connection*>(self);
  if (c->events_.delivered) c->events_.delivered(mid);
}

}  // namespace gyrorts::drivers::mqtt
