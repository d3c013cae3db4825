// rest_fuzz_test.cpp: random and mutated requests against the real `gyrorts serve` (PostgreSQL, a
// live station on gyrorts-sim): no 5xx, every 4xx a JSON error, the configuration unchanged but
// for the valid authorised writes, the service alive, healthy and free of sanitizer reports.
// GYRORTS_BADINPUT_REQUESTS (default 10000) and GYRORTS_BADINPUT_SEED choose the run.
#include "tests/badinput/rest_fuzz_support.hpp"

#include <gtest/gtest.h>

#include <iostream>

namespace gyrorts::badinput {
namespace {

struct tally {
  std::map<int, std::size_t> statuses;
  std::map<std::string, std::size_t> kinds;
  std::size_t valid_writes = 0, refused_writes = 0, upgrades = 0;
};

// Builds one request of a randomly chosen kind.
fuzz_request next_request(request_generator& g, const json& control_points, const json& targets) {
  fuzz_request r;
  const auto auth = g.authorization();
  if (!auth.empty()) r.headers.emplace_back("Authorization", auth);
  const std::size_t roll = g.below(100);
  if (roll < 45) {
    r.kind = "route";
    r.method = g.pick<std::string>({"GET", "GET", "GET", "POST", "PUT", "DELETE", "HEAD", "PATCH",
                                    "OPTIONS", "get", "FOO", "CONNECT"});
    r.target = g.path() + g.query();
    if (r.method != "GET" && r.method != "HEAD" ? g.chance(2) : g.chance(8))
      r.body = g.chance(2) ? g.awkward_value().dump() : g.mangle(g.awkward_value().dump());
  } else if (roll < 60) {
    r.kind = "command";
    r.method = g.chance(10) ? "PUT" : "POST";
    r.target = "/api/v1/stations/" + (g.chance(8) ? g.id_segment() : station_id) + "/commands";
    r.body = g.command_body();
  } else if (roll < 82) {
    const bool cps = g.chance(2);
    r.kind = cps ? "put control_points" : "put targets";
    r.method = g.chance(15) ? "POST" : "PUT";
    r.target = cps ? "/api/v1/control_points" : "/api/v1/targets";
    // A query the route ignores (awkward queries on these paths come with the route kind).
    if (g.chance(20)) r.target += "?x=" + std::to_string(g.below(1000));
    json list = g.mutate(cps ? control_points : targets, g.below(4));
    if (g.chance(4) && list.is_array()) {
      // A new item that may well be valid.
      json extra = (cps ? control_points : targets).at(0);
      extra["id"] = "fuzz-" + std::to_string(g.below(50));
      list.push_back(g.mutate(extra, g.below(2)));
    }
    if (g.chance(2)) list = json{{cps ? "control_points" : "targets", list}};
    r.body = g.chance(5) ? g.mangle(list.dump()) : list.dump();
  } else if (roll < 88) {
    r.kind = "body oddity";
    r.method = g.pick<std::string>({"PUT", "POST"});
    r.target = g.pick<std::string>({"/api/v1/control_points", "/api/v1/targets",
                                    "/api/v1/stations/" + station_id + "/commands"});
    switch (g.below(7)) {
      case 0:
        r.body = request_generator::deep(65 + g.below(200));
        break;
      case 1:
        r.body = request_generator::deep(5000 + g.below(50000));
        break;
      case 2:
        r.body = "{\"command\": \"\xff\xfe" + std::string(g.below(3), '\xc0') + "\"}";
        break;
      case 3:
        r.body = g.pick<std::string>({"[1e400]", "{\"command\": 1e400}", "[-1e400, 1e-400]",
                                      "[123456789012345678901234567890123456789]",
                                      "{\"command\": \"\\ud800\"}", "[\"\\u0000\"]"});
        break;
      case 4:
        r.body = g.bytes(500, false);
        break;
      case 5:
        r.body = g.command_body();
        r.chunked = true;
        break;
      default:
        r.body = g.command_body();
        r.headers.emplace_back("Expect", "100-continue");
        break;
    }
  } else if (roll < 94) {
    r.kind = "header oddity";
    r.method = "GET";
    r.target = "/api/v1/stations";
    switch (g.below(5)) {
      case 0:
        r.headers.emplace_back("X-Huge", std::string(17000 + g.below(40000), 'h'));
        break;
      case 1:
        for (std::size_t i = 0, n = 1 + g.below(300); i < n; ++i)
          r.headers.emplace_back("X-Many-" + std::to_string(i), "v");
        break;
      case 2:
        r.headers.emplace_back("Content-Type", g.bytes(100, true));
        r.headers.emplace_back("Accept", g.bytes(100, true));
        break;
      case 3:
        r.headers.emplace_back("Connection", "close");
        break;
      default:
        r.headers.emplace_back("Content-Length",
                               g.pick<std::string>({"-1", "abc", "1e3", "18446744073709551616"}));
        r.raw = true;
        break;
    }
  } else if (roll < 97) {
    r.kind = "websocket";
    r.method = g.chance(8) ? "POST" : "GET";
    r.target = g.pick<std::string>({"/api/v1/stream", "/api/v1/stream", "/api/v1/health",
                                    "/api/v1/stream?since=" + g.query_value(),
                                    "/api/v1/stream?access_token=" + viewer_token});
    r.headers.emplace_back("Upgrade", g.chance(10) ? "h2c" : "websocket");
    r.headers.emplace_back("Connection", "Upgrade");
    if (!g.chance(6))
      r.headers.emplace_back("Sec-WebSocket-Key",
                             g.chance(6) ? g.bytes(30, true) : "dGhlIHNhbXBsZSBub25jZQ==");
    if (!g.chance(6)) r.headers.emplace_back("Sec-WebSocket-Version", g.chance(6) ? "99" : "13");
  } else {
    r.kind = "raw";
    r.raw = true;
    r.method = "GET";
    switch (g.below(4)) {
      case 0:
        r.bytes = g.bytes(400, g.chance(2)) + "\r\n\r\n";
        break;
      case 1:
        r.bytes =
            "GET /api/v1/health HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n";
        break;
      case 2:
        r.bytes = "GET " + std::string(20000, 'a') + " HTTP/1.1\r\n\r\n";
        break;
      default:
        r.bytes =
            "PUT /api/v1/targets HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n"
            "Content-Length: 7\r\n\r\n[]";
        break;
    }
    return r;
  }
  if (g.chance(1000)) r.short_body = true;  // the server waits request_timeout_ms, then closes
  if (g.chance(300)) r.body = std::string((1u << 20) + 1 + g.below(4096), ' ');  // 413
  serialise(r);
  return r;
}

// What an operator defines of the targets: everything but the corridor's live part (`region`,
// the corridor now, and the corridor's anchor and offset follow the station's set-ups, so they
// change while the fuzz runs; `corridor.reference` is the definition).
json defined_part(json targets) {
  for (auto& t : targets) {
    t.erase("region");
    if (!t.contains("corridor")) continue;
    for (const char* live : {"anchor", "anchored", "offset"}) t["corridor"].erase(live);
  }
  return targets;
}

// Checks one answer: no 5xx, every error a JSON {"error": {"code", "message"}}.
std::string check_answer(const fuzz_request& r, const raw_answer& a) {
  if (a.status >= 500) return "a 5xx";
  if (a.status == 0) {
    // Only a request that is not well-formed HTTP may be dropped without an answer.
    if (r.raw || r.short_body) return {};
    return "no answer (" + a.error + ")";
  }
  if (a.status >= 400 && r.method != "HEAD") {
    if (a.content_type.rfind("application/json", 0) != 0) return "a 4xx that is not JSON";
    const auto body = json::parse(a.body, nullptr, false);
    if (body.is_discarded() || !body.contains("error") || !body["error"].is_object() ||
        !body["error"].contains("code") || !body["error"]["code"].is_string() ||
        !body["error"].contains("message") || !body["error"]["message"].is_string())
      return "a 4xx without the JSON error body";
  }
  return {};
}

TEST(rest_fuzz, random_and_mutated_requests_against_the_running_service) {
  const std::size_t requests = env_number("GYRORTS_BADINPUT_REQUESTS", 10000);
  const std::uint64_t seed = env_number("GYRORTS_BADINPUT_SEED", 20261214);
  SCOPED_TRACE("seed " + std::to_string(seed) + " (GYRORTS_BADINPUT_SEED), " +
               std::to_string(requests) + " requests");
  live_service service;
  raw_http client(service.port());
  std::cout << "gyrorts serve on port " << service.port() << "\n";

  // A live station: connected to the simulator and past its first state.
  json station;
  for (int i = 0; i < 300; ++i) {
    station = get_json(client, "/api/v1/stations/" + station_id);
    if (!station["instrument"].is_null()) break;
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_FALSE(station["instrument"].is_null()) << station.dump();

  json control_points = get_json(client, "/api/v1/control_points")["control_points"];
  json targets = get_json(client, "/api/v1/targets")["targets"];
  request_generator gen(seed, surface_of(get_json(client, "/api/v1/openapi.json")), station_id,
                        operator_token, viewer_token);
  tally t;
  std::deque<std::string> recent;
  std::size_t failures = 0;
  const auto started = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < requests && failures < 20; ++i) {
    fuzz_request r = next_request(gen, control_points, targets);
    ++t.kinds[r.kind];
    recent.push_back(std::to_string(i) + " " + r.kind + ": " + shown(r.bytes));
    if (recent.size() > 5) recent.pop_front();
    const bool head = r.method == "HEAD";
    const raw_answer a = client.exchange(r.bytes, head, r.short_body ? 5s : 20s);
    ++t.statuses[a.status];
    if (const auto problem = check_answer(r, a); !problem.empty()) {
      ++failures;
      ADD_FAILURE() << "request " << i << " (" << r.kind << "): " << problem << "; status "
                    << a.status << "; sent " << shown(r.bytes) << "; answer " << shown(a.body);
    }
    if (a.status == 101) {
      // An accepted upgrade: garbage frames (reserved bits set) must make the server close.
      ++t.upgrades;
      // At least 15 bytes after the first, so that the longest frame header is complete.
      std::string garbage = gen.bytes(48, false) + std::string(15, '\x7f');
      garbage.insert(garbage.begin(), static_cast<char>(0xF0 | gen.below(16)));
      if (!client.send_and_expect_close(garbage, 10s)) {
        ++failures;
        ADD_FAILURE() << "request " << i << ": the stream stayed open after garbage frames";
      }
    }
    // The judge of the configuration writes.
    const std::string path = r.target.substr(0, r.target.find('?'));
    const bool write = r.method == "PUT" && !r.raw && !r.short_body &&
                       (path == "/api/v1/control_points" || path == "/api/v1/targets");
    if (write) {
      const std::string key = path == "/api/v1/control_points" ? "control_points" : "targets";
      const auto stored = is_operator(r) ? accepted_list(r.body, key) : std::nullopt;
      if (stored && a.status == 200) {
        ++t.valid_writes;
        (key == "control_points" ? control_points : targets) = *stored;
        if (json::parse(a.body)[key] != *stored) {
          ++failures;
          ADD_FAILURE() << "request " << i << ": the answer is not the list sent: " << a.body;
        }
      } else if (stored || a.status == 200) {
        ++failures;
        ADD_FAILURE() << "request " << i << ": "
                      << (stored ? "a valid write was refused" : "an invalid write was stored")
                      << " (status " << a.status << "): " << shown(r.body) << " -> " << a.body;
      } else {
        ++t.refused_writes;
      }
    }
    if (i % 500 == 499 || i + 1 == requests) {
      ASSERT_TRUE(service.serve().alive()) << "gyrorts serve died after request " << i << "\n"
                                           << recent.front() << "\n"
                                           << service.serve().err();
      EXPECT_EQ(get_json(client, "/api/v1/control_points")["control_points"], control_points)
          << "after request " << i;
      EXPECT_EQ(defined_part(get_json(client, "/api/v1/targets")["targets"]), defined_part(targets))
          << "after request " << i;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  // Healthy at the end: the database up, the station still there, the process stops cleanly.
  const json health = get_json(client, "/api/v1/health");
  EXPECT_EQ(health["status"], "ok") << health.dump();
  EXPECT_EQ(health["stations"].size(), 1u) << health.dump();
  client.close();
  std::cout << "rest fuzz: " << requests << " requests in " << seconds << " s ("
            << static_cast<double>(requests) / seconds << "/s), seed " << seed << "; "
            << t.valid_writes << " valid writes stored, " << t.refused_writes << " writes refused, "
            << t.upgrades << " upgrades\n  status:";
  for (const auto& [status, n] : t.statuses) std::cout << " " << status << "=" << n;
  std::cout << "\n  kinds:";
  for (const auto& [kind, n] : t.kinds) std::cout << " " << kind << "=" << n;
  std::cout << "\n";
  EXPECT_GT(t.valid_writes, requests / 500) << "the fuzz should also store valid writes";
  EXPECT_GT(t.statuses[200], requests / 20);
  EXPECT_GT(t.statuses[400], requests / 50);
  EXPECT_GT(t.statuses[401], requests / 50);
  EXPECT_GT(t.statuses[404], requests / 50);
  EXPECT_EQ(service.serve().stop(SIGTERM), 0);
  const std::string err = service.serve().err();
  EXPECT_EQ(err.find("Sanitizer"), std::string::npos) << err;
  EXPECT_EQ(err.find("runtime error:"), std::string::npos) << err;
  EXPECT_EQ(service.sim().stop(SIGTERM), 0) << service.sim().err();
}

}  // namespace
}  // namespace gyrorts::badinput
