// geocom_command.cpp: `gyrorts geocom`, the field tool: one GeoCOM request, its reply as JSON.
#include "drivers/geocom/client.hpp"
#include "drivers/geocom/rpc.hpp"
#include "drivers/geocom/typed_reply.hpp"
#include "service/cli/command.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include <charconv>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::cli {
namespace {

namespace geocom = gyrorts::geocom;

constexpr const char* usage_text =
    "usage: gyrorts geocom (--connect HOST:PORT | --serial DEV [--baud N] [--parity "
    "none|odd|even])\n"
    "                      [--crc] [--timeout MS] NAME_OR_RPC [PARAMS...]\n"
    "  Sends one GeoCOM request and prints the reply as JSON:\n"
    "  {\"rpc\", \"rc\", \"rc_name\", \"severity\", \"values\": [...]}.\n"
    "  NAME_OR_RPC: a name such as TMC_GetFullMeas (case-insensitive) or a number (any RPC).\n"
    "  PARAMS: for a known RPC, values of its parameter types (angles in rad, lengths in m,\n"
    "  times in ms, booleans 0/1); for an unknown number, raw GeoCOM tokens.\n"
    "  Exit: 0 reply with rc not an error, 1 rc (or rc_com) an error, 2 no reply or bad usage.\n";

int bad_usage(const std::string& why) {
  std::cerr << "gyrorts geocom: " << why << "\n" << usage_text;
  return 2;
}

template <class T>
std::optional<T> to_number(std::string_view text) {
  T value{};
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

// Encodes one command-line value as the GeoCOM type `type`.
std::optional<std::string> encode_arg(std::string_view arg, char type) {
  switch (type) {
    case 'd': {
      auto v = geocom::decode_double(arg);
      if (!v) return std::nullopt;
      return geocom::encode_double(*v);
    }
    case 'l': {
      auto v = geocom::decode_long(arg);
      if (!v) return std::nullopt;
      return geocom::encode_long(*v);
    }
    case 'b':
      if (arg == "1" || arg == "true" || arg == "on") return "1";
      if (arg == "0" || arg == "false" || arg == "off") return "0";
      return std::nullopt;
    case 's':
      if (!arg.empty() && arg.front() == '"') {
        if (!geocom::decode_string(arg)) return std::nullopt;
        return std::string(arg);
      }
      return geocom::encode_string(arg);
    default: {
      const std::string quoted =
          arg.empty() || arg.front() != '\'' ? "'" + std::string(arg) + "'" : std::string(arg);
      if (!geocom::decode_hex(quoted)) return std::nullopt;
      return quoted;
    }
  }
}

nlohmann::ordered_json decode_value(const std::string& token, char type) {
  switch (type) {
    case 'd':
      if (auto v = geocom::decode_double(token)) return *v;
      break;
    case 'l':
      if (auto v = geocom::decode_long(token)) return *v;
      break;
    case 'b':
      if (auto v = geocom::decode_bool(token)) return *v;
      break;
    case 's':
      if (auto v = geocom::decode_string(token)) return *v;
      break;
    default:
      break;
  }
  return token;  // hex bytes and anything that does not decode stay as sent
}

nlohmann::ordered_json to_json(std::uint32_t number, const geocom::reply& r) {
  const int rc = r.rc_com != 0 ? r.rc_com : r.rc;
  nlohmann::ordered_json out{{"rpc", number},
                             {"rc", rc},
                             {"rc_name", std::string(geocom::rc_name(rc))},
                             {"severity", drivers::to_string(geocom::rc_severity(rc))},
                             {"values", nlohmann::ordered_json::array()}};
  if (r.rc_com != 0) out["rc_com"] = r.rc_com;
  const geocom::rpc::rpc_info* info = geocom::rpc::find(number);
  const auto fields =
      info ? geocom::rpc::fields_of(info->returns) : std::vector<geocom::rpc::field>{};
  for (std::size_t i = 0; i < r.params.size(); ++i) {
    out["values"].push_back(i < fields.size() ? decode_value(r.params[i], fields[i].type)
                                              : nlohmann::ordered_json(r.params[i]));
  }
  return out;
}

}  // namespace

int geocom_command(std::span<char* const> args) {
  geocom::config cfg;
  std::optional<std::chrono::milliseconds> timeout;
  bool have_link = false;
  std::vector<std::string_view> rest;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--help" || a == "-h") {
      std::cout << usage_text;
      return 0;
    } else if (a == "--connect" && has_value) {
      const std::string_view target = args[++i];
      const std::size_t colon = target.rfind(':');
      const auto port = colon == std::string_view::npos
                            ? std::nullopt
                            : to_number<std::uint16_t>(target.substr(colon + 1));
      if (!port || colon == 0) return bad_usage("--connect needs HOST:PORT");
      cfg.kind = geocom::transport::tcp;
      cfg.host = std::string(target.substr(0, colon));
      cfg.port = *port;
      have_link = true;
    } else if (a == "--serial" && has_value) {
      cfg.kind = geocom::transport::serial;
      cfg.device = args[++i];
      have_link = true;
    } else if (a == "--baud" && has_value) {
      const auto baud = to_number<unsigned>(args[++i]);
      if (!baud || *baud == 0) return bad_usage("--baud needs a positive number");
      cfg.baud = *baud;
    } else if (a == "--parity" && has_value) {
      const std::string_view p = args[++i];
      if (p == "none") {
        cfg.parity_mode = geocom::parity::none;
      } else if (p == "odd") {
        cfg.parity_mode = geocom::parity::odd;
      } else if (p == "even") {
        cfg.parity_mode = geocom::parity::even;
      } else {
        return bad_usage("--parity is none, odd or even");
      }
    } else if (a == "--timeout" && has_value) {
      const auto ms = to_number<std::int64_t>(args[++i]);
      if (!ms || *ms <= 0) return bad_usage("--timeout needs milliseconds > 0");
      timeout = std::chrono::milliseconds(*ms);
    } else if (a == "--crc") {
      cfg.crc = true;
    } else if (a.size() > 2 && a.substr(0, 2) == "--") {
      return bad_usage("unknown or incomplete option " + std::string(a));
    } else {
      rest.push_back(a);
    }
  }
  if (!have_link) return bad_usage("give --connect HOST:PORT or --serial DEV");
  if (rest.empty()) return bad_usage("name the RPC");

  const auto number = geocom::rpc::parse(rest.front());
  if (!number) return bad_usage("unknown RPC " + std::string(rest.front()));
  geocom::request req;
  req.rpc = *number;
  const geocom::rpc::rpc_info* info = geocom::rpc::find(*number);
  const std::size_t given = rest.size() - 1;
  if (info != nullptr) {
    const auto fields = geocom::rpc::fields_of(info->params);
    if (fields.size() != given) {
      return bad_usage(
          std::string(info->name) + " takes " + std::to_string(fields.size()) +
          " parameter(s): " + std::string(info->params.empty() ? "none" : info->params));
    }
    for (std::size_t i = 0; i < given; ++i) {
      auto token = encode_arg(rest[i + 1], fields[i].type);
      if (!token) {
        return bad_usage("parameter " + std::string(fields[i].name) + " is not a value of type " +
                         fields[i].type);
      }
      req.params.push_back(*token);
    }
  } else {
    for (std::size_t i = 0; i < given; ++i) req.params.emplace_back(rest[i + 1]);
  }

  cfg.reconnect_attempts = 0;  // one attempt: a field check, not a service
  boost::asio::io_context io;
  geocom::geocom_client client(io.get_executor(), cfg);
  geocom::result<geocom::timed_reply> outcome = make_error_code(geocom::client_errc::not_connected);
  const auto wait = timeout.value_or(geocom::timeout_for(req.rpc, cfg.timeout));
  boost::asio::co_spawn(
      client.get_executor(),
      [&]() -> boost::asio::awaitable<void> {
        if (auto opened = co_await client.connect(); !opened) {
          outcome = opened.error();
          co_return;
        }
        outcome = co_await client.call(req, wait);
        client.close();
      },
      [](std::exception_ptr e) {
        if (e) std::rethrow_exception(e);
      });
  io.run();

  if (!outcome) {
    std::cerr << "gyrorts geocom: no reply: " << outcome.error().message() << "\n";
    return 2;
  }
  const nlohmann::ordered_json out = to_json(req.rpc, outcome->message);
  std::cout << out.dump() << "\n";
  return out["severity"] == "error" ? 1 : 0;
}

}  // namespace gyrorts::cli
