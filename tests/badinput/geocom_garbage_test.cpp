// geocom_garbage_test.cpp: gyrorts-sim's GeoCOM server fed garbage over TCP: junk gets no reply,
// every %R1 line a typed reply (rc 3080 undecodable, 3081 unknown RPC, 3101 bad CRC, rc 2 bad
// parameters, ...), replies stay in order, and the server survives (docs/simulator.md, GeoCOM).
#include "drivers/geocom/codec.hpp"
#include "tests/badinput/program_run.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace gyrorts::badinput {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A line-oriented client with a timeout on every step.
class line_client {
 public:
  explicit line_client(std::uint16_t port) : stream_(io_) {
    stream_.expires_after(10s);
    boost::system::error_code ec;
    stream_.async_connect({boost::asio::ip::make_address("127.0.0.1"), port},
                          [&](boost::system::error_code e) { ec = e; });
    run();
    if (ec) throw boost::system::system_error(ec, "connect");
  }
  void send(const std::string& bytes) {
    stream_.expires_after(30s);
    boost::system::error_code ec;
    boost::asio::async_write(stream_, boost::asio::buffer(bytes),
                             [&](boost::system::error_code e, std::size_t) { ec = e; });
    run();
    if (ec) throw boost::system::system_error(ec, "write");
  }
  // The next line without CR LF; throws on timeout or EOF.
  std::string line() {
    stream_.expires_after(30s);
    boost::system::error_code ec;
    std::size_t n = 0;
    boost::asio::async_read_until(stream_, boost::asio::dynamic_buffer(buffer_), '\n',
                                  [&](boost::system::error_code e, std::size_t k) {
                                    ec = e;
                                    n = k;
                                  });
    run();
    if (ec) throw boost::system::system_error(ec, "read");
    std::string out = buffer_.substr(0, n);
    buffer_.erase(0, n);
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    return out;
  }

 private:
  void run() {
    io_.restart();
    io_.run();
  }
  boost::asio::io_context io_;
  boost::beast::tcp_stream stream_;
  std::string buffer_;
};

// The RPCs the simulator answers (docs/simulator.md).
const std::vector<std::uint32_t> known_rpcs{
    0,     107,   108,   110,   5003,  5004,  5011,  5039,  2003,  2006, 2008, 2009,
    2010,  2012,  2020,  2023,  2024,  2082,  2107,  2108,  2113,  2117, 2167, 6001,
    6002,  6021,  9013,  9027,  9028,  9029,  9037,  9043,  9047,  9048, 9051, 9052,
    17008, 17019, 17021, 18005, 18007, 18008, 31001, 31002, 31003, 31004};

struct garbage {
  std::string line;                   // without LF
  std::optional<int> rc;              // the rc the reply must carry, when the class fixes it
  std::optional<std::uint16_t> trid;  // the trid the reply must echo
};

garbage next_garbage(std::mt19937_64& rng, std::uint16_t trid) {
  const auto below = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  const auto junk = [&](std::size_t max) {
    std::string s(below(max + 1), '\0');
    for (auto& c : s) {
      c = static_cast<char>(below(256));
      if (c == '\n') c = '\t';
    }
    return s;
  };
  const auto param = [&]() -> std::string {
    static const std::vector<std::string> pool{
        "0",     "1",   "-1",     "1.5",    "1e308",      "1e400",
        "\"x\"", "\"",  "'0AFF'", "'0G'",   "",           "99999999999999999999",
        "-0.0",  "nan", "inf",    "\"\\\"", "2147483648", ",,"};
    return pool[below(pool.size())];
  };
  switch (below(8)) {
    case 0:  // no %R1: skipped
      for (;;) {
        auto s = junk(200);
        if (s.find("%R1") == std::string::npos) return {s, std::nullopt, std::nullopt};
      }
    case 1:  // %R1 and junk: one reply
      return {junk(20) + "%R1" + junk(100), std::nullopt, std::nullopt};
    case 2: {  // an RPC not in the table
      std::uint32_t rpc = 0;
      do {
        rpc = static_cast<std::uint32_t>(below(70000));
      } while (std::find(known_rpcs.begin(), known_rpcs.end(), rpc) != known_rpcs.end());
      return {"%R1Q," + std::to_string(rpc) + "," + std::to_string(trid) + ":", 3081, trid};
    }
    case 3: {  // a wrong CRC
      geocom::request q{known_rpcs[below(known_rpcs.size())], trid, {}};
      std::string text = geocom::encode_request(q, true);
      text.resize(text.size() - 2);
      const auto colon = text.find(':');
      const auto comma = text.rfind(',', colon);
      const auto crc = std::stoul(text.substr(comma + 1, colon - comma - 1));
      text.replace(comma + 1, colon - comma - 1, std::to_string((crc + 1 + below(100)) % 65536));
      return {text, 3101, std::nullopt};
    }
    case 4:  // longer than 64 KiB
      return {"%R1Q,0," + std::to_string(trid) + ":" + std::string(65 * 1024 + below(4096), '1'),
              3080, std::nullopt};
    default: {  // a known RPC with random parameters: a typed reply, the trid echoed
      std::string text = "%R1Q," + std::to_string(known_rpcs[below(known_rpcs.size())]) + "," +
                         std::to_string(trid) + ":";
      for (std::size_t i = 0, n = below(8); i < n; ++i) text += (i ? "," : "") + param();
      if (below(4) == 0) {
        // A mutated byte somewhere after the header.
        const std::size_t at = text.find(':') + below(text.size() - text.find(':'));
        text.insert(at, 1, static_cast<char>(33 + below(90)));
      }
      // The trid echoed is the one the (mutated) request carries, when it still decodes.
      const auto parsed = geocom::parse_request(text);
      return {text, std::nullopt, parsed ? parsed->trid : std::nullopt};
    }
  }
}

TEST(geocom_garbage, the_simulator_answers_garbage_with_typed_errors_and_survives) {
  const auto dir =
      fs::temp_directory_path() / ("gyrorts-badinput-geocom-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // The demo scene without its reply latency, so that thousands of round trips take seconds.
  auto scene = nlohmann::json::parse(
      slurp(fs::path(GYRORTS_SOURCE_DIR) / "config/scenes/demo-face.json"), nullptr, true, true);
  scene["rts"]["latency_ms"] = 0;
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << scene.dump(2);
  background_program sim(
      {GYRORTS_SIM_PATH, "--scene", (dir / "scene.json").string(), "--listen", "127.0.0.1:0"}, dir);
  const auto ports = sim.wait_for_line("geocom_port", 30s);
  ASSERT_FALSE(ports.empty()) << sim.err();
  const auto port = nlohmann::json::parse(ports).at("geocom_port").get<std::uint16_t>();

  std::mt19937_64 rng(20261214);
  std::map<int, int> rcs;
  int lines = 0, replies = 0;
  for (int connection = 0; connection < 3; ++connection) {
    line_client client(port);
    for (int i = 0; i < 700; ++i, ++lines) {
      const auto trid = static_cast<std::uint16_t>(1 + (lines % 30000));
      const garbage g = next_garbage(rng, trid);
      const std::uint16_t probe = static_cast<std::uint16_t>(trid + 1);
      client.send(g.line + (i % 2 ? "\r\n" : "\n") +
                  geocom::encode_request(geocom::request{0, probe, {}}));
      const bool answered = g.line.find("%R1") != std::string::npos;
      if (answered) {
        const std::string line = client.line();
        const auto r = geocom::parse_reply(line);
        ASSERT_TRUE(r.has_value()) << "untyped reply " << line << " to " << g.line.substr(0, 200);
        ++rcs[r->rc];
        ++replies;
        if (g.rc) {
          EXPECT_EQ(r->rc, *g.rc) << line << " to " << g.line.substr(0, 200);
        }
        if (g.trid) {
          EXPECT_EQ(r->trid, g.trid) << line << " to " << g.line.substr(0, 200);
        }
      }
      // The probe's reply comes next: nothing else was answered, the order is kept.
      const auto p = geocom::parse_reply(client.line());
      ASSERT_TRUE(p.has_value());
      ASSERT_EQ(p->trid, probe) << "after " << g.line.substr(0, 200);
      ASSERT_EQ(p->rc, 0);
    }
    // Fragmented garbage with no LF at all, then the connection is replaced by the next one.
    client.send(std::string(1000, '%') + "R1Q,5004,1:\"");
  }
  std::cout << lines << " garbage lines, " << replies << " typed replies; rc:";
  for (const auto& [rc, n] : rcs) std::cout << " " << rc << "=" << n;
  std::cout << "\n";
  EXPECT_GT(rcs[3080], 0);
  EXPECT_GT(rcs[3081], 0);
  EXPECT_GT(rcs[3101], 0);
  EXPECT_GT(rcs[2], 0);
  EXPECT_TRUE(sim.alive());
  EXPECT_EQ(sim.stop(SIGTERM), 0);
  const auto err = sim.err();
  EXPECT_EQ(err.find("Sanitizer"), std::string::npos) << err;
  EXPECT_EQ(err.find("runtime error:"), std::string::npos) << err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gyrorts::badinput
