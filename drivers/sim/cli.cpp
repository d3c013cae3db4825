// cli.cpp: parsing of gyrorts-sim's options.
#include "drivers/sim/cli.hpp"

#include <boost/asio/ip/address.hpp>

#include <charconv>

namespace gyrorts::sim {

const char* const usage_text =
    "usage: gyrorts-sim --scene FILE --listen HOST:PORT [--control HOST:PORT]\n"
    "                   [--truth-log FILE] [--seed N]\n"
    "  Serves GeoCOM on --listen (one client at a time) and, with --control, the control\n"
    "  endpoint (HTTP, loopback only). Port 0 picks a free port. On start it prints one JSON\n"
    "  line {\"geocom_port\":N,\"control_port\":M} on stdout. SIGINT/SIGTERM stop it (exit 0).\n"
    "  See docs/simulator.md.\n";

std::optional<host_port> parse_host_port(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) return std::nullopt;
  std::string host = text.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  unsigned value = 0;
  const char* first = text.data() + colon + 1;
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec != std::errc{} || end != last || value > 65535) return std::nullopt;
  boost::system::error_code bad;
  boost::asio::ip::make_address(host, bad);
  if (bad) return std::nullopt;
  return host_port{host, static_cast<std::uint16_t>(value)};
}

bool is_loopback(const std::string& host) {
  boost::system::error_code bad;
  const auto address = boost::asio::ip::make_address(host, bad);
  return !bad && address.is_loopback();
}

std::variant<cli_options, cli_error> parse_cli(const std::vector<std::string>& args) {
  cli_options out;
  bool have_listen = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      out.help = true;
      return out;
    }
    if (i + 1 >= args.size()) return cli_error{a + " needs a value (or is not an option)"};
    const std::string& value = args[++i];
    if (a == "--scene") {
      out.scene = value;
    } else if (a == "--listen" || a == "--control") {
      const auto hp = parse_host_port(value);
      if (!hp) return cli_error{a + ": expected HOST:PORT with a numeric address, got " + value};
      if (a == "--listen") {
        out.listen = *hp;
        have_listen = true;
      } else {
        if (!is_loopback(hp->host)) return cli_error{"--control must be on loopback"};
        out.control = *hp;
      }
    } else if (a == "--truth-log") {
      out.truth_log = value;
    } else if (a == "--seed") {
      std::uint64_t seed = 0;
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), seed);
      if (ec != std::errc{} || end != value.data() + value.size()) {
        return cli_error{"--seed: expected a non-negative integer, got " + value};
      }
      out.seed = seed;
    } else {
      return cli_error{"unknown option " + a};
    }
  }
  if (out.scene.empty()) return cli_error{"--scene is required"};
  if (!have_listen) return cli_error{"--listen is required"};
  return out;
}

}  // namespace gyrorts::sim
