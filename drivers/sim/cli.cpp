// cli.cpp: parsing of gyrorts-sim's options.
#include "drivers/sim/cli.hpp"

#include "drivers/cli/options.hpp"

#include <boost/asio/ip/address.hpp>

#include <array>
#include <charconv>

namespace gyrorts::sim {

const char* const usage_text =
    "usage: gyrorts-sim (--scene FILE | --replay TRACE) --listen HOST:PORT... [OPTIONS]\n"
    "  Serves GeoCOM on --listen (one client at a time per station) and, with --control, the\n"
    "  control endpoint (HTTP, loopback only). Port 0 picks a free port. On start it prints one\n"
    "  JSON line {\"geocom_port\":N,\"control_port\":M,\"geocom_ports\":{\"ID\":N,...}} on\n"
    "  stdout. SIGINT/SIGTERM stop it (exit 0).\n"
    "  --scene FILE          the scene (config/scenes/*.json, docs/simulator.md)\n"
    "  --replay TRACE        instead of a scene: answer each request with the reply an instrument\n"
    "                        link's trace recorded for it; a request that is not the trace's next\n"
    "                        one gets rc 3085 and ends the replay (exit 1). Not with --control,\n"
    "                        --truth-log or --seed\n"
    "  --listen HOST:PORT    the GeoCOM port (a numeric address); for a scene of several\n"
    "                        stations once per station in order, or once for all: PORT, PORT+1,\n"
    "                        ... (port 0: a free port each)\n"
    "  --control HOST:PORT   the control endpoint (a loopback address)\n"
    "  --truth-log FILE      write the truth of every observation there (JSON lines)\n"
    "  --seed N              the noise seed (default: the scene's)\n"
    "  -h, --help            this text     --version  the version and git commit\n"
    "  Exit: 0 stopped by a signal, 1 a port cannot be bound or a replayed request differed,\n"
    "  2 bad usage, an invalid scene or trace.\n";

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
  static constexpr std::array<cli::option, 6> known{{
      {"--scene", "FILE"},
      {"--replay", "TRACE"},
      {"--listen", "HOST:PORT", true},
      {"--control", "HOST:PORT"},
      {"--truth-log", "FILE"},
      {"--seed", "N"},
  }};
  cli_options out;
  try {
    const auto parsed = cli::parse(args, known);
    out.help = parsed.help;
    out.version = parsed.version;
    if (out.help || out.version) return out;
    out.scene = parsed.get("--scene").value_or("");
    out.replay = parsed.get("--replay").value_or("");
    out.truth_log = parsed.get("--truth-log").value_or("");
    const auto host_port_of = [](const char* name,
                                 const std::string& value) -> std::variant<host_port, cli_error> {
      if (const auto hp = parse_host_port(value)) return *hp;
      return cli_error{std::string("option '") + name +
                       "': expected HOST:PORT with a numeric address, got '" + value + "'"};
    };
    for (const auto& value : parsed.all("--listen")) {
      auto hp = host_port_of("--listen", value);
      if (auto* e = std::get_if<cli_error>(&hp)) return *e;
      out.listens.push_back(std::get<host_port>(hp));
    }
    if (!out.listens.empty()) out.listen = out.listens.front();
    if (const auto value = parsed.get("--control")) {
      auto hp = host_port_of("--control", *value);
      if (auto* e = std::get_if<cli_error>(&hp)) return *e;
      if (!is_loopback(std::get<host_port>(hp).host))
        return cli_error{"option '--control': must be a loopback address, got '" + *value + "'"};
      out.control = std::get<host_port>(hp);
    }
    if (const auto seed = parsed.get("--seed")) {
      std::uint64_t value = 0;
      const auto [end, ec] = std::from_chars(seed->data(), seed->data() + seed->size(), value);
      if (seed->empty() || ec != std::errc{} || end != seed->data() + seed->size())
        return cli_error{"option '--seed': expected a non-negative integer, got '" + *seed + "'"};
      out.seed = value;
    }
    if (!out.replay.empty()) {
      if (parsed.has("--scene")) return cli_error{"give --scene or --replay, not both"};
      for (const char* scene_only : {"--control", "--truth-log", "--seed"})
        if (parsed.has(scene_only))
          return cli_error{std::string("option '") + scene_only + "' needs a scene, not --replay"};
      if (out.listens.size() > 1)
        return cli_error{"option '--listen': a replay plays one instrument, give it once"};
    } else if (out.scene.empty()) {
      return cli_error{"option '--scene' (or '--replay') is required"};
    }
    if (!parsed.has("--listen")) return cli_error{"option '--listen' is required"};
  } catch (const cli::usage_error& e) {
    return cli_error{e.what()};
  }
  return out;
}

std::variant<std::vector<host_port>, cli_error> station_listens(
    const std::vector<host_port>& listens, const std::vector<std::string>& stations) {
  const std::size_t n = stations.size();
  if (listens.size() == n) return listens;
  if (listens.size() != 1) {
    std::string ids;
    for (const auto& id : stations) ids += (ids.empty() ? "" : ", ") + id;
    return cli_error{"option '--listen': given " + std::to_string(listens.size()) +
                     " times for a scene of " + std::to_string(n) + " station" +
                     (n == 1 ? "" : "s") + " (" + ids +
                     "): give it once (the stations take PORT, PORT+1, ...) or once per station"};
  }
  std::vector<host_port> out;
  const host_port& first = listens.front();
  if (first.port != 0 && first.port + n - 1 > 65535)
    return cli_error{"option '--listen': ports " + std::to_string(first.port) + " to " +
                     std::to_string(first.port + n - 1) + " for " + std::to_string(n) +
                     " stations pass 65535"};
  for (std::size_t i = 0; i < n; ++i) {
    host_port hp = first;
    if (first.port != 0) hp.port = static_cast<std::uint16_t>(first.port + i);
    out.push_back(hp);
  }
  return out;
}

}  // namespace gyrorts::sim
