// fuzz_test.cpp: thousands of malformed, mistyped, huge and random requests: no 5xx, no crash.
#include "api/routes.hpp"
#include "tests/api/test_harness.hpp"

#include <gtest/gtest.h>

#include <random>

namespace gyrorts::api::testing {
namespace {

namespace http = boost::beast::http;

class generator {
 public:
  explicit generator(std::uint32_t seed) : rng_(seed) {}

  std::size_t below(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[below(v.size())];
  }

  std::string random_bytes(std::size_t max_len, bool printable) {
    std::string s(below(max_len + 1), '\0');
    for (auto& c : s) c = static_cast<char>(printable ? 32 + below(95) : below(256));
    return s;
  }

  std::string percent_encoded(const std::string& raw) {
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

  std::string value() {
    switch (below(8)) {
      case 0:
        return pick<std::string>({"s1", "s2", "t1", "t2", "json", "geojson", "5", "0"});
      case 1:
        return pick<std::string>({"-1", "1e999", "-1e999", "99999999999999999999999999",
                                  "9223372036854775807", "-9223372036854775808", "nan", "inf",
                                  "0x10", "1.5", "", "1e308"});
      case 2:
        return pick<std::string>({"2024-05-01T00:00:00Z", "0000-01-01T00:00:00Z",
                                  "9999-12-31T23:59:59.999999999Z", "2024-02-30T00:00:00Z",
                                  "2024-05-01T00:00:00+99:99", "yesterday"});
      case 3:
        return std::string(below(3000), '9');
      case 4:
        return pick<std::string>({"%00", "%zz", "%", "%2", "+", "%C3%28", "%FF%FE"});
      default:
        return percent_encoded(random_bytes(24, below(2) == 0));
    }
  }

  std::string path() {
    static const std::vector<std::string> ids{"s1",  "s2",  "zz", "..",    "%2e%2e",
                                              "%00", "%zz", "",   "a%2Fb", std::string(5000, 'x')};
    const auto& all = routes();
    switch (below(4)) {
      case 0: {
        std::string p = "/api/v1" + std::string(all[below(all.size())].pattern);
        if (const auto at = p.find("{id}"); at != std::string::npos) p.replace(at, 4, pick(ids));
        return p;
      }
      case 1: {
        std::string p = below(2) == 0 ? "/api/v1" : "";
        for (std::size_t i = 0, n = 1 + below(5); i < n; ++i) p += "/" + value();
        return p;
      }
      case 2:
        return pick<std::string>({"/", "/index.html", "/../../etc/passwd", "/%2e%2e/x", "//",
                                  "/api", "/api/v1", "/api/v1/", "/api/v2/health", "/.git/config",
                                  "/api/v1/stations/s1/commands/x"});
      default:
        return "/api/v1/" + percent_encoded(random_bytes(40, false));
    }
  }

  std::string query() {
    static const std::vector<std::string> keys{
        "target", "station",        "from",          "to",           "limit",        "format",
        "since",  "truth_northing", "truth_easting", "truth_height", "access_token", "x"};
    std::string q;
    for (std::size_t i = 0, n = below(6); i < n; ++i) {
      q += (i == 0 ? "?" : "&") + pick(keys) + "=" + value();
    }
    return q;
  }

  std::string json_value(int depth) {
    switch (below(depth > 3 ? 6 : 9)) {
      case 0:
        return "null";
      case 1:
        return pick<std::string>(
            {"1e308", "-1e308", "1e400", "-0", "123456789012345678901234567890", "0.1"});
      case 2:
        return pick<std::string>({"true", "false"});
      case 3:
        return "\"" +
               pick<std::string>({"level", "search_target", "track", "t1", "s1", "", "\\u0000",
                                  "\\ud800", "\xff\xfe"}) +
               "\"";
      case 4:
        return "\"" + std::string(below(2000), 'a') + "\"";
      case 5:
        return std::to_string(static_cast<long long>(below(1000000)) - 500000);
      case 6: {
        std::string a = "[";
        for (std::size_t i = 0, n = below(4); i < n; ++i)
          a += (i ? "," : "") + json_value(depth + 1);
        return a + "]";
      }
      default: {
        static const std::vector<std::string> keys{"command",        "target",  "id",
                                                   "northing",       "easting", "height",
                                                   "control_points", "targets", "x"};
        std::string o = "{";
        for (std::size_t i = 0, n = below(4); i < n; ++i)
          o += std::string(i ? "," : "") + "\"" + pick(keys) + "\":" + json_value(depth + 1);
        return o + "}";
      }
    }
  }

  std::string body() {
    switch (below(6)) {
      case 0:
        return "";
      case 1:
        return random_bytes(200, false);
      case 2: {  // truncated JSON
        const std::string j = json_value(0);
        return j.substr(0, below(j.size() + 1));
      }
      case 3:
        return std::string(200 + below(200), '[');  // deeper than allowed
      default:
        return json_value(0);
    }
  }

 private:
  std::mt19937 rng_;
};

TEST(fuzz, random_requests_never_get_a_5xx_and_the_server_survives) {
  server_config config = test_config();
  config.request_timeout = std::chrono::milliseconds(500);
  running_server server(config);
  generator gen(20240501u);
  http_client client(server.port());
  const std::vector<http::verb> methods{http::verb::get,   http::verb::get,     http::verb::post,
                                        http::verb::put,   http::verb::delete_, http::verb::head,
                                        http::verb::patch, http::verb::options};
  const std::vector<std::string> tokens{"", viewer_token, operator_token, operator_token, "junk"};
  std::map<unsigned, int> statuses;
  constexpr int requests = 3000;
  for (int i = 0; i < requests; ++i) {
    if (gen.below(20) == 0) {
      const unsigned s = client.raw(gen.random_bytes(300, gen.below(2) == 0) + "\r\n\r\n");
      EXPECT_LT(s, 500u) << "raw request " << i;
      ++statuses[s];
      continue;
    }
    const auto method = gen.pick(methods);
    const std::string target = gen.path() + gen.query();
    const std::string body = gen.body();
    const auto r = client.call(method, target, gen.pick(tokens), body);
    ++statuses[r.status];
    ASSERT_NE(r.status, 0u) << "no reply to request " << i << ": " << target.substr(0, 200);
    EXPECT_LT(r.status, 500u) << i << " " << http::to_string(method) << " " << target.substr(0, 200)
                              << " body " << body.substr(0, 200) << " -> " << r.body;
  }
  // A fair share (at least 1 %) of every kind of answer, so the fuzz reached past the parsers. The
  // shares move with the route table (the generator picks among its paths).
  EXPECT_GT(statuses[200], requests / 100);
  EXPECT_GT(statuses[400], requests / 100);
  EXPECT_GT(statuses[401], requests / 100);
  EXPECT_GT(statuses[404], requests / 100);
  EXPECT_EQ(http_call(server.port(), http::verb::get, "/api/v1/health").status, 200u);
  for (const auto& line : server.log_lines()) {
    EXPECT_EQ(line.find(operator_token), std::string::npos) << line;
  }
}

}  // namespace
}  // namespace gyrorts::api::testing
