// service_process.cpp: the service's config, process, HTTP probe, /proc samples and row counts.
#include "tools/load/service_process.hpp"

#include "tools/load/sim_farm.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>
#include <pqxx/pqxx>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace gyrorts::load {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using asio::ip::tcp;

nlohmann::json read_json_with_comments(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  return nlohmann::json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
}

nlohmann::json service_config(const nlohmann::json& base, const config_options& o) {
  const auto& cp0 = base.at("control_points").at(0);
  const auto& target0 = base.at("targets").at(0);
  const auto& station0 = base.at("stations").at(0);
  nlohmann::json c;
  c["site"] = base.at("site");
  c["database"] = {{"journal_dir", o.journal_dir.string()}};
  c["api"] = {{"listen", o.listen},
              {"max_connections", 4096},
              {"tokens",
               {{{"token", operator_token}, {"role", "operator"}, {"name", "load operator"}},
                {{"token", viewer_token}, {"role", "viewer"}, {"name", "load viewer"}}}}};
  if (o.replay_memory) c["api"]["replay_memory"] = *o.replay_memory;
  if (o.replay_memory_seconds) c["api"]["replay_memory_seconds"] = *o.replay_memory_seconds;
  if (o.stream_queue) c["api"]["stream_queue"] = *o.stream_queue;
  c["control_points"] = nlohmann::json::array();
  c["targets"] = nlohmann::json::array();
  c["stations"] = nlohmann::json::array();
  for (std::size_t k = 0; k < o.stations; ++k) {
    const std::string n = std::to_string(k + 1);
    auto cp = cp0;
    cp["id"] = "CP-" + n;
    c["control_points"].push_back(cp);
    auto t = target0;
    t["id"] = "shearer-" + n;
    c["targets"].push_back(t);
    auto s = station0;
    s["id"] = station_id(k);
    s["instrument"] = {{"transport", "tcp"},
                       {"host", "127.0.0.1"},
                       {"port", o.ports.at(k)},
                       {"latency_ms", static_cast<long>(std::lround(o.latency_ms))}};
    s["control_points"] = nlohmann::json::array({cp["id"]});
    s["targets"] = nlohmann::json::array({t["id"]});
    s["rate_hz"] = o.rate_hz;
    s["automatic"] = true;
    c["stations"].push_back(s);
  }
  return c;
}

std::uint16_t free_port() {
  asio::io_context io;
  tcp::acceptor a(io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  return a.local_endpoint().port();
}

http_reply http_get(const std::string& host, std::uint16_t port, const std::string& target,
                    const std::string& token, std::chrono::milliseconds timeout) {
  http_reply out;
  try {
    asio::io_context io;
    beast::tcp_stream stream(io);
    stream.expires_after(timeout);
    stream.connect(tcp::endpoint(asio::ip::make_address(host), port));
    http::request<http::empty_body> req{http::verb::get, target, 11};
    req.set(http::field::host, host + ":" + std::to_string(port));
    req.set(http::field::authorization, "Bearer " + token);
    http::write(stream, req);
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(64u << 20);
    http::read(stream, buffer, parser);
    out.status = static_cast<int>(parser.get().result_int());
    out.body = std::move(parser.get().body());
    boost::system::error_code ignored;
    stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  } catch (const std::exception&) {
    out.status = 0;
  }
  return out;
}

serve_process::serve_process(const std::filesystem::path& binary,
                             const std::vector<std::string>& args,
                             const std::filesystem::path& log) {
  std::vector<std::string> argv_text{binary.string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const int rc = posix_spawn(&pid_, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + binary.string());
}

serve_process::~serve_process() {
  if (pid_ > 0 && !status_) stop(std::chrono::seconds(10));
}

bool serve_process::running() {
  if (status_) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) {
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return false;
  }
  return true;
}

int serve_process::stop(std::chrono::seconds grace) {
  if (!running()) return *status_;
  kill(pid_, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + grace;
  while (running()) {
    if (std::chrono::steady_clock::now() > until) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
      status_ = 128 + SIGKILL;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return *status_;
}

proc_sample sample_process(pid_t pid) {
  proc_sample s;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return s;
  // Fields after the command name (which may hold spaces) start after the last ')'.
  const auto close = text.rfind(')');
  if (close == std::string::npos) return s;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  std::uint64_t utime = 0, stime = 0;
  for (int i = 3; fields >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) {
      stime = std::stoull(field);
      break;
    }
  }
  const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
  s.cpu_seconds = static_cast<double>(utime + stime) / tick;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) s.rss_kib = std::stoull(line.substr(6));
    if (line.rfind("VmHWM:", 0) == 0) s.hwm_kib = std::stoull(line.substr(6));
  }
  s.ok = true;
  return s;
}

std::pair<std::uint64_t, std::uint64_t> machine_jiffies() {
  std::ifstream stat("/proc/stat");
  std::string cpu;
  stat >> cpu;
  std::uint64_t v = 0, busy = 0, total = 0;
  for (int i = 0; i < 8 && stat >> v; ++i) {
    total += v;
    if (i != 3 && i != 4) busy += v;  // idle and iowait are not busy
  }
  return {busy, total};
}

namespace {
std::string run_capture(const std::string& command) {
  std::array<char, 512> buf{};
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + command);
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p)) out += buf.data();
  const int rc = pclose(p);
  if (rc != 0) throw std::runtime_error(command + " failed");
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}
}  // namespace

std::string pg_start(const std::filesystem::path& script, const std::filesystem::path& dir) {
  const std::string out =
      run_capture("bash '" + script.string() + "' start '" + dir.string() + "'");
  const auto nl = out.rfind('\n');
  return nl == std::string::npos ? out : out.substr(nl + 1);
}

void pg_stop(const std::filesystem::path& script, const std::filesystem::path& dir) {
  try {
    run_capture("bash '" + script.string() + "' stop '" + dir.string() + "' >/dev/null 2>&1");
  } catch (const std::exception&) {
    // Already stopped.
  }
}

std::uint64_t count_fixes(const std::string& db_url) {
  pqxx::connection c(db_url);
  pqxx::nontransaction tx(c);
  return tx.exec1("SELECT count(*) FROM fixes")[0].as<std::uint64_t>();
}

std::vector<stored_station> stored_per_station(const std::string& db_url,
                                               const std::map<std::string, std::int64_t>& after) {
  pqxx::connection c(db_url);
  pqxx::nontransaction tx(c);
  std::vector<stored_station> out;
  for (const auto& row :
       tx.exec("SELECT station, count(*), min(seq), max(seq) FROM fixes GROUP BY station "
               "ORDER BY station")) {
    stored_station s;
    s.station = row[0].as<std::string>();
    s.rows = row[1].as<std::uint64_t>();
    s.min_seq = row[2].as<std::int64_t>();
    s.max_seq = row[3].as<std::int64_t>();
    const auto before = after.find(s.station);
    if (before != after.end()) {
      const auto r = tx.exec_params1(
          "SELECT count(*), coalesce(min(seq), 0), coalesce(max(seq), 0) FROM fixes "
          "WHERE station = $1 AND seq > $2",
          s.station, before->second);
      s.rows = r[0].as<std::uint64_t>();
      s.min_seq = r[1].as<std::int64_t>();
      s.max_seq = r[2].as<std::int64_t>();
      if (s.rows == 0) continue;
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace gyrorts::load
