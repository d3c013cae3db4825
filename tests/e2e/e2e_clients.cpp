// e2e_clients.cpp: the end-to-end tests' HTTP, WebSocket and PostgreSQL clients (Beast, libpqxx).
#include "tests/e2e/e2e_clients.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <pqxx/pqxx>

#include <condition_variable>
#include <mutex>
#include <thread>

namespace gyrorts::e2e {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;

struct ws_stream::impl {
  impl() : ws(io), guard(io.get_executor()) {}

  void read_next() {
    ws.async_read(buffer, [this](beast::error_code ec, std::size_t) {
      std::lock_guard lock(m);
      if (ec) {
        closed = true;
        if (ec == websocket::error::closed) close_code = ws.reason().code;
        cv.notify_all();
        return;
      }
      messages.push_back(json::parse(beast::buffers_to_string(buffer.data()), nullptr, false));
      buffer.consume(buffer.size());
      cv.notify_all();
      boost::asio::post(io, [this] { read_next(); });
    });
  }

  boost::asio::io_context io;
  websocket::stream<beast::tcp_stream> ws;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> guard;
  beast::flat_buffer buffer;
  std::thread thread;
  unsigned status = 0;
  bool open = false;
  std::mutex m;
  std::condition_variable cv;
  std::vector<json> messages;
  bool closed = false;
  int close_code = 0;
};

ws_stream::ws_stream(std::uint16_t port, const std::string& target, const ws_options& o)
    : impl_(std::make_unique<impl>()) {
  auto& s = *impl_;
  auto& socket = beast::get_lowest_layer(s.ws).socket();
  socket.open(boost::asio::ip::tcp::v4());
  if (o.receive_buffer > 0)
    socket.set_option(boost::asio::socket_base::receive_buffer_size(o.receive_buffer));
  beast::error_code ec;
  beast::get_lowest_layer(s.ws).expires_after(std::chrono::seconds(15));
  beast::get_lowest_layer(s.ws).connect({boost::asio::ip::make_address("127.0.0.1"), port}, ec);
  if (ec) return;
  if (!o.bearer.empty())
    s.ws.set_option(websocket::stream_base::decorator([b = o.bearer](websocket::request_type& r) {
      r.set(http::field::authorization, "Bearer " + b);
    }));
  s.ws.read_message_max(16 * 1024 * 1024);
  websocket::response_type res;
  s.ws.handshake(res, "127.0.0.1", target, ec);
  s.status = res.result_int();
  beast::get_lowest_layer(s.ws).expires_never();
  if (ec || s.status != 101) return;
  s.open = true;
  if (!o.paused) boost::asio::post(s.io, [&s] { s.read_next(); });
  s.thread = std::thread([&s] { s.io.run(); });
}

ws_stream::~ws_stream() {
  auto& s = *impl_;
  if (s.thread.joinable()) {
    boost::asio::post(s.io, [&s] {
      beast::error_code ec;
      beast::get_lowest_layer(s.ws).socket().close(ec);
    });
    s.guard.reset();
    s.thread.join();
  }
}

unsigned ws_stream::handshake_status() const {
  return impl_->status;
}
bool ws_stream::upgraded() const {
  return impl_->open;
}
void ws_stream::resume() {
  boost::asio::post(impl_->io, [s = impl_.get()] { s->read_next(); });
}
std::vector<json> ws_stream::messages() {
  std::lock_guard lock(impl_->m);
  return impl_->messages;
}
bool ws_stream::closed() {
  std::lock_guard lock(impl_->m);
  return impl_->closed;
}
int ws_stream::close_code() {
  std::lock_guard lock(impl_->m);
  return impl_->close_code;
}
bool ws_stream::wait_for(const std::function<bool(const std::vector<json>&)>& done,
                         std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->m);
  return impl_->cv.wait_for(lock, timeout, [&] { return done(impl_->messages); });
}
bool ws_stream::wait_closed(std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->m);
  return impl_->cv.wait_for(lock, timeout, [&] { return impl_->closed; });
}

std::vector<json> fixes_of(const std::vector<json>& messages, const std::string& station) {
  std::vector<json> out;
  for (const auto& m : messages)
    if (m.is_object() && m.value("type", "") == "fix" && m.value("station", "") == station)
      out.push_back(m);
  return out;
}

std::vector<std::int64_t> seqs_of(const std::vector<json>& fixes) {
  std::vector<std::int64_t> out;
  for (const auto& f : fixes) out.push_back(f.at("seq").get<std::int64_t>());
  return out;
}

std::vector<std::string> states_of(const std::vector<json>& messages, const std::string& station) {
  std::vector<std::string> out;
  for (const auto& m : messages)
    if (m.is_object() && m.value("type", "") == "state" && m.value("station", "") == station)
      out.push_back(m.value("state", ""));
  return out;
}

std::vector<db_fix> db_fixes(const std::string& url, const std::string& station) {
  pqxx::connection c(url);
  pqxx::nontransaction tx(c);
  std::vector<db_fix> out;
  for (const auto& r : tx.exec_params(
           "SELECT seq, (extract(epoch FROM measured_at) * 1000000)::bigint, setup_id, northing, "
           "easting, height, slope FROM fixes WHERE station = $1 ORDER BY seq",
           station))
    out.push_back({r[0].as<std::int64_t>(), r[1].as<std::int64_t>(), r[2].as<std::int64_t>(),
                   r[3].as<double>(), r[4].as<double>(), r[5].as<double>(), r[6].as<double>()});
  return out;
}

std::vector<db_target_fix> db_target_track(const std::string& url, const std::string& target) {
  pqxx::connection c(url);
  pqxx::nontransaction tx(c);
  std::vector<db_target_fix> out;
  for (const auto& r : tx.exec_params(
           "SELECT (extract(epoch FROM t) * 1000000)::bigint, updated_by, northing, easting, "
           "height, sqrt(covariance[1] + covariance[5]), cardinality(stations) FROM target_track "
           "WHERE target = $1 ORDER BY t, updated_by",
           target))
    out.push_back({r[0].as<std::int64_t>(), r[1].as<std::string>(), r[2].as<double>(),
                   r[3].as<double>(), r[4].as<double>(), r[5].as<double>(),
                   r[6].as<std::size_t>()});
  return out;
}

std::int64_t db_count(const std::string& url, const std::string& sql, const std::string& station) {
  pqxx::connection c(url);
  pqxx::nontransaction tx(c);
  return tx.exec_params1(sql, station)[0].as<std::int64_t>();
}

seq_audit audit(const std::vector<db_fix>& rows) {
  seq_audit a;
  std::int64_t expect = 1;
  for (const auto& r : rows) {
    if (r.seq < expect) {
      a.repeated.push_back(r.seq);
      continue;
    }
    for (; expect < r.seq; ++expect) a.missing.push_back(expect);
    expect = r.seq + 1;
    a.max = r.seq;
  }
  return a;
}

}  // namespace gyrorts::e2e
