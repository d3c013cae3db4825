// request_generator.hpp: random and mutated HTTP requests for the REST fuzz: methods, paths and
// query keys from the OpenAPI document, headers (Authorization, sizes, framing), bodies (mutated
// commands, control points and targets, invalid UTF-8, huge numbers, deep nesting, truncation).
#pragma once

#include <nlohmann/json.hpp>

#include <random>
#include <string>
#include <vector>

namespace gyrorts::badinput {

// One request as the fuzz sends it, with what the judge needs to know about it.
struct fuzz_request {
  std::string method;
  std::string target;
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
  bool chunked = false;
  bool raw = false;         // `bytes` is sent as is (not a well-formed HTTP request)
  bool short_body = false;  // Content-Length larger than the body: the server must time out
  std::string bytes;        // the serialised request
  std::string kind;         // for the statistics
};

struct api_surface {
  // (method, path pattern) from the OpenAPI document's paths, e.g. ("get", "/stations/{id}").
  std::vector<std::pair<std::string, std::string>> operations;
  std::vector<std::string> query_keys;
};

inline api_surface surface_of(const nlohmann::json& openapi) {
  api_surface s;
  for (const auto& [path, ops] : openapi.at("paths").items())
    for (const auto& [method, op] : ops.items()) {
      s.operations.emplace_back(method, path);
      if (!op.contains("parameters")) continue;
      for (const auto& p : op.at("parameters"))
        if (p.value("in", "") == "query") s.query_keys.push_back(p.at("name").get<std::string>());
    }
  s.query_keys.push_back("access_token");
  s.query_keys.push_back("x");
  return s;
}

class request_generator {
 public:
  request_generator(std::uint64_t seed, api_surface surface, std::string station,
                    std::string operator_token, std::string viewer_token)
      : rng_(seed),
        surface_(std::move(surface)),
        station_(std::move(station)),
        operator_(std::move(operator_token)),
        viewer_(std::move(viewer_token)) {}

  std::size_t below(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }
  bool chance(std::size_t one_in) { return below(one_in) == 0; }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[below(v.size())];
  }

  std::string bytes(std::size_t max_len, bool printable) {
    std::string s(below(max_len + 1), '\0');
    for (auto& c : s) c = static_cast<char>(printable ? 32 + below(95) : below(256));
    return s;
  }

  static std::string percent(const std::string& raw) {
    static const char* hex = "0123456789ABCDEF";
    std::string out;
    for (const char ch : raw) {
      const auto c = static_cast<unsigned char>(ch);
      if (std::isalnum(c) != 0 || c == '-' || c == '_' || c == '.') {
        out.push_back(static_cast<char>(c));
      } else {
        out += '%';
        out += hex[c >> 4];
        out += hex[c & 15];
      }
    }
    return out;
  }

  std::string query_value() {
    switch (below(7)) {
      case 0:
        return pick<std::string>({station_, "shearer-1", "CP-R1", "nope", "json", "geojson", "0"});
      case 1:
        return pick<std::string>({"-1", "1e999", "99999999999999999999999", "9223372036854775807",
                                  "-9223372036854775808", "nan", "inf", "0x10", "1.5", "", "5"});
      case 2:
        return pick<std::string>({"2026-12-14T00:00:00Z", "0000-01-01T00:00:00Z",
                                  "9999-12-31T23:59:59.999999999Z", "2026-02-30T00:00:00Z",
                                  "2026-12-14T00:00:00+99:99", "yesterday"});
      case 3:
        return std::string(below(3000), '9');
      case 4:
        return pick<std::string>({"%00", "%zz", "%", "%2", "+", "%C3%28", "%FF%FE", "%ED%A0%80"});
      case 5:
        return pick<std::string>({viewer_, "junk", ""});  // never the operator's: PUT ignores it
      default:
        return percent(bytes(24, chance(2)));
    }
  }

  std::string id_segment() {
    return pick<std::string>({station_, station_, "nope", "..", "%2e%2e", "%00", "%zz", "", "a%2Fb",
                              std::string(5000, 'x'), "%FF", "face-1%20"});
  }

  std::string path() {
    switch (below(10)) {
      case 0:
        return pick<std::string>({"/", "/index.html", "/../../etc/passwd", "/%2e%2e/x", "//",
                                  "/api", "/api/v1", "/api/v1/", "/api/v2/health", "/.git/config",
                                  "/app.js", "/api/v1//stations", "/api/v1/stations/"});
      case 1: {
        std::string p = "/api/v1";
        for (std::size_t i = 0, n = 1 + below(4); i < n; ++i) p += "/" + query_value();
        return p;
      }
      case 2:
        return "/api/v1/" + percent(bytes(40, false));
      default: {
        std::string p = "/api/v1" + pick(surface_.operations).second;
        for (std::size_t at; (at = p.find("{id}")) != std::string::npos;)
          p.replace(at, 4, id_segment());
        return p;
      }
    }
  }

  std::string query() {
    std::string q;
    for (std::size_t i = 0, n = below(5); i < n; ++i)
      q += (i == 0 ? "?" : "&") + pick(surface_.query_keys) + "=" + query_value();
    if (chance(40)) q += pick<std::string>({"?", "?&&", "?=", "?a", "#frag", "?limit=1&limit=2"});
    return q;
  }

  std::string authorization() {
    switch (below(10)) {
      case 0:
      case 1:
        return {};
      case 2:
      case 3:
      case 4:
        return "Bearer " + operator_;
      case 5:
      case 6:
        return "Bearer " + viewer_;
      case 7:
        return pick<std::string>({"bearer  " + operator_ + "  ", "BEARER " + viewer_});
      default:
        return pick<std::string>(
            {"Bearer junk", "Basic b3BlcmF0b3I6eA==", "Bearer", "Bearer ", operator_,
             "Bearer " + operator_ + "x", "Bearer " + std::string(10000, 'k'), "Token " + operator_,
             "Bearer " + operator_.substr(0, operator_.size() - 1), "Bearer \x01\x02"});
    }
  }

  // A JSON value from the pool of awkward ones.
  nlohmann::json awkward_value(int depth = 0) {
    switch (below(depth > 2 ? 7 : 9)) {
      case 0:
        return nullptr;
      case 1:
        return pick<double>({1e308, -1e308, 5e-324, -0.0, 0.1, 1e15, -1e9, 123456789.123});
      case 2:
        return chance(2);
      case 3:
        return pick<std::string>({"", "level", "track", "shearer-1", "CP-R1", station_,
                                  std::string(2000, 'a'), std::string("\0nul", 4)});
      case 4:
        return static_cast<long long>(below(2000000)) - 1000000;
      case 5:
        return pick<long long>({9223372036854775807LL, -9223372036854775807LL - 1, 0, 1, -1});
      case 6:
        return static_cast<double>(below(2000)) / 7.0 - 140.0;
      case 7: {
        nlohmann::json a = nlohmann::json::array();
        for (std::size_t i = 0, n = below(4); i < n; ++i) a.push_back(awkward_value(depth + 1));
        return a;
      }
      default: {
        nlohmann::json o = nlohmann::json::object();
        static const std::vector<std::string> keys{"id",     "northing", "easting", "height",
                                                   "region", "command",  "target",  "x"};
        for (std::size_t i = 0, n = below(4); i < n; ++i) o[pick(keys)] = awkward_value(depth + 1);
        return o;
      }
    }
  }

  // Structural mutations of a valid document: values replaced, keys removed or added, elements
  // duplicated or dropped. `rounds` of them (0: the document as it is).
  nlohmann::json mutate(nlohmann::json doc, std::size_t rounds) {
    for (std::size_t r = 0; r < rounds; ++r) {
      std::vector<nlohmann::json*> nodes;
      collect(doc, nodes);
      nlohmann::json& n = *nodes[below(nodes.size())];
      switch (below(7)) {
        case 0:
          n = awkward_value();
          break;
        case 1:
          if (n.is_object() && !n.empty()) {
            auto it = n.begin();
            std::advance(it, static_cast<std::ptrdiff_t>(below(n.size())));
            n.erase(it);
          }
          break;
        case 2:
          if (n.is_object()) n[pick<std::string>({"x", "id", "sigma", "extra"})] = awkward_value();
          break;
        case 3:
          if (n.is_array() && !n.empty()) n.push_back(n[below(n.size())]);
          break;
        case 4:
          if (n.is_array() && !n.empty())
            n.erase(n.begin() + static_cast<std::ptrdiff_t>(below(n.size())));
          break;
        case 5:
          if (n.is_number())
            n = n.get<double>() + (static_cast<double>(below(2001)) - 1000.0) / 100.0;
          break;
        default:
          if (n.is_number()) n = n.get<double>() * pick<double>({-1.0, 1e3, 1e6, 0.0, 1e300});
          break;
      }
    }
    return doc;
  }

  // Byte mutations: flips, insertions, deletions, truncation.
  std::string mangle(std::string text) {
    for (std::size_t r = 0, n = 1 + below(4); r < n && !text.empty(); ++r) {
      const std::size_t at = below(text.size());
      switch (below(5)) {
        case 0:
          text[at] = static_cast<char>(below(256));
          break;
        case 1:
          text.insert(at, pick<std::string>({"\xff", "\xc0\xaf", "\xed\xa0\x80", "\\ud800", "\"",
                                             "{", "]", ",", "1e400", "\\", "\x00"}));
          break;
        case 2:
          text.erase(at, 1 + below(8));
          break;
        case 3:
          text.resize(at);
          break;
        default:
          text.insert(at, text.substr(at, below(20)));
          break;
      }
    }
    return text;
  }

  std::string command_body() {
    static const std::vector<std::string> commands{"level",
                                                   "orient",
                                                   "search_control_point",
                                                   "accept",
                                                   "refuse",
                                                   "register",
                                                   "search_target",
                                                   "track",
                                                   "stop",
                                                   "auto",
                                                   "manual",
                                                   "moved",
                                                   "reset",
                                                   "fly",
                                                   "LEVEL",
                                                   ""};
    nlohmann::json doc{{"command", pick(commands)}};
    if (chance(2)) doc["target"] = pick<std::string>({"shearer-1", "nope", ""});
    if (chance(3)) doc = mutate(doc, 1 + below(3));
    return chance(5) ? mangle(doc.dump()) : doc.dump();
  }

  static std::string deep(std::size_t levels) {
    return std::string(levels, '[') + "1" + std::string(levels, ']');
  }

 private:
  static void collect(nlohmann::json& v, std::vector<nlohmann::json*>& out) {
    out.push_back(&v);
    if (v.is_object() || v.is_array())
      for (auto& child : v) collect(child, out);
  }

  std::mt19937_64 rng_;
  api_surface surface_;
  std::string station_, operator_, viewer_;
};

// The serialised request: request line, Host, the headers, framing, body.
inline std::string serialise(fuzz_request& r) {
  std::string out = r.method + " " + r.target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  for (const auto& [name, value] : r.headers) out += name + ": " + value + "\r\n";
  if (r.chunked) {
    out += "Transfer-Encoding: chunked\r\n\r\n";
    std::size_t at = 0;
    while (at < r.body.size()) {
      const std::size_t n = std::min<std::size_t>(r.body.size() - at, 1 + at % 700);
      char size[32];
      std::snprintf(size, sizeof size, "%zx\r\n", n);
      out += size + r.body.substr(at, n) + "\r\n";
      at += n;
    }
    out += "0\r\n\r\n";
  } else {
    const std::size_t declared = r.body.size() + (r.short_body ? 10 : 0);
    if (!r.body.empty() || r.method == "POST" || r.method == "PUT" || r.short_body)
      out += "Content-Length: " + std::to_string(declared) + "\r\n";
    out += "\r\n" + r.body;
  }
  r.bytes = out;
  return out;
}

}  // namespace gyrorts::badinput
