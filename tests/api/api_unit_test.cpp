// api_unit_test.cpp: request targets, auth, the error mapping, static file paths, metrics text.
#include "api/auth.hpp"
#include "api/error_mapping.hpp"
#include "api/metrics.hpp"
#include "api/request_target.hpp"
#include "api/static_files.hpp"
#include "drivers/geocom/errc.hpp"
#include "tests/api/test_harness.hpp"

#include <boost/asio/error.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace gyrorts::api {
namespace {

using service::errc;

TEST(request_target, splits_and_decodes) {
  const auto t = parse_request_target("/api/v1/stations/s%201/events?limit=5&x=a+b&limit=7&e");
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->path, "/api/v1/stations/s 1/events");
  EXPECT_EQ(t->segments, (std::vector<std::string>{"api", "v1", "stations", "s 1", "events"}));
  EXPECT_EQ(t->query.get("limit"), "7");  // the last one wins
  EXPECT_EQ(t->query.get("x"), "a b");
  EXPECT_EQ(t->query.get("e"), "");
  EXPECT_FALSE(t->query.get("nope").has_value());
}

TEST(request_target, refuses_bad_escapes_and_non_paths) {
  for (const char* bad : {"stations", "", "/a%2", "/a%zz", "/a?b=%0", "/a%00b", "*"}) {
    const auto t = parse_request_target(bad);
    ASSERT_FALSE(t.has_value()) << bad;
    EXPECT_EQ(t.error().code, make_error_code(errc::malformed));
  }
}

// RFC 3629: what is not well-formed UTF-8 after decoding is refused, in the path and the query.
TEST(request_target, refuses_what_is_not_utf8) {
  for (const char* bad : {"/a?station=%FF", "/stations/%C0%AF", "/a?s=%ED%A0%80",
                          "/a?s=%F4%90%80%80", "/a?s=%E2%82", "/a?s=%80", "/a?s=\xC3"}) {
    const auto t = parse_request_target(bad);
    ASSERT_FALSE(t.has_value()) << bad;
    EXPECT_EQ(t.error().code, make_error_code(errc::malformed)) << bad;
    EXPECT_NE(t.error().message.find("UTF-8"), std::string::npos) << t.error().message;
  }
  // Two, three and four bytes (é, €, U+1F600), percent-encoded and raw.
  const auto t = parse_request_target("/stations/%C3%A9?s=%E2%82%AC&u=%F0%9F%98%80&r=\xC3\xA9");
  ASSERT_TRUE(t.has_value()) << t.error().message;
  EXPECT_EQ(t->query.get("s").value_or(""), "\xE2\x82\xAC");
  EXPECT_EQ(t->query.get("u").value_or(""), "\xF0\x9F\x98\x80");
  EXPECT_EQ(t->query.get("r").value_or(""), "\xC3\xA9");
}

TEST(query_params, typed_values_distinguish_wrong_type_from_bad_value) {
  const query_params q({{"n", "12"},
                        {"neg", "-3"},
                        {"huge", "99999999999999999999"},
                        {"word", "abc"},
                        {"d", "1.5e3"},
                        {"inf", "1e400"},
                        {"nan", "nan"},
                        {"t", "2024-05-01T00:00:00Z"},
                        {"bad_t", "yesterday"}});
  EXPECT_EQ(*q.get_int("n", 1, 100).value(), 12);
  EXPECT_FALSE(q.get_int("absent", 1, 100).value().has_value());
  EXPECT_EQ(q.get_int("neg", 1, 100).error().code, make_error_code(errc::invalid_value));
  EXPECT_EQ(q.get_int("huge", 1, 100).error().code, make_error_code(errc::invalid_value));
  EXPECT_EQ(q.get_int("word", 1, 100).error().code, make_error_code(errc::malformed));
  EXPECT_EQ(q.get_int("d", 1, 100).error().code, make_error_code(errc::malformed));
  EXPECT_DOUBLE_EQ(*q.get_double("d").value(), 1500.0);
  EXPECT_EQ(q.get_double("inf").error().code, make_error_code(errc::invalid_value));
  EXPECT_EQ(q.get_double("nan").error().code, make_error_code(errc::invalid_value));
  EXPECT_TRUE(q.get_time("t").value().has_value());
  EXPECT_EQ(q.get_time("bad_t").error().code, make_error_code(errc::malformed));
}

TEST(auth, roles_and_anonymous_reads) {
  server_config c = testing::test_config();
  const std::string viewer = std::string("Bearer ") + testing::viewer_token;
  const std::string op = std::string("bearer  ") + testing::operator_token + " ";
  EXPECT_EQ(authorize(c, access::read, viewer, "")->name, "ana");
  EXPECT_EQ(authorize(c, access::write, op, "")->name, "olga");
  EXPECT_EQ(authorize(c, access::write, viewer, "").error().code, make_error_code(errc::forbidden));
  EXPECT_EQ(authorize(c, access::read, "", "").error().code, make_error_code(errc::unauthorized));
  EXPECT_EQ(authorize(c, access::read, "Basic dXNlcjpwdw==", "").error().code,
            make_error_code(errc::unauthorized));
  EXPECT_EQ(authorize(c, access::read, "Bearer wrong", "").error().code,
            make_error_code(errc::unauthorized));
  EXPECT_EQ(authorize(c, access::read, "", testing::viewer_token)->name, "ana");
  EXPECT_TRUE(authorize(c, access::open, "Bearer wrong", "").has_value());
  c.allow_anonymous_reads = true;
  EXPECT_EQ(authorize(c, access::read, "", "")->name, "anonymous");
  EXPECT_EQ(authorize(c, access::read, "Bearer wrong", "").error().code,
            make_error_code(errc::unauthorized));
  EXPECT_EQ(authorize(c, access::write, "", "").error().code, make_error_code(errc::unauthorized));
  // A token that is a prefix of a real one is not that one.
  EXPECT_FALSE(authorize(c, access::read, "Bearer viewer-secret", "").has_value());
}

TEST(error_mapping, every_service_code_and_other_categories) {
  const std::vector<std::pair<errc, unsigned>> expected{{errc::invalid_in_state, 409},
                                                        {errc::unknown_station, 404},
                                                        {errc::unknown_target, 404},
                                                        {errc::unknown_id, 404},
                                                        {errc::invalid_value, 422},
                                                        {errc::malformed, 400},
                                                        {errc::unauthorized, 401},
                                                        {errc::forbidden, 403},
                                                        {errc::too_large, 413},
                                                        {errc::db_unavailable, 503},
                                                        {errc::busy, 503}};
  for (const auto& [code, status] : expected) {
    const auto e = to_http(service::failure{code, "why"});
    EXPECT_EQ(e.status, status) << service::errc_name(code);
    EXPECT_EQ(e.code, service::errc_name(code));
    EXPECT_EQ(e.message, "why");
  }
  const auto rc = to_http(service::failure{geocom::make_error_code(geocom::errc::aut_no_target)});
  EXPECT_EQ(rc.status, 502u);
  EXPECT_NE(rc.message.find("GRC_AUT_NO_TARGET"), std::string::npos);
  EXPECT_EQ(to_http(service::failure{geocom::make_error_code(geocom::client_errc::timeout)}).status,
            504u);
  EXPECT_EQ(
      to_http(service::failure{geocom::make_error_code(geocom::client_errc::link_down)}).status,
      503u);
  // By condition: a busy instrument is unavailable for now, not an instrument error.
  EXPECT_EQ(to_http(service::failure{geocom::make_error_code(geocom::errc::tmc_busy)}).status,
            503u);
  const auto said = to_http(
      service::failure{geocom::make_error_code(geocom::errc::aut_no_target), "searching face-1"});
  EXPECT_EQ(said.code, "instrument_error");
  EXPECT_NE(said.message.find("GRC_AUT_NO_TARGET"), std::string::npos) << said.message;
  EXPECT_NE(said.message.find("searching face-1"), std::string::npos) << said.message;
  EXPECT_EQ(to_http(service::failure{make_error_code(boost::asio::error::timed_out)}).status, 504u);
  EXPECT_EQ(to_http(service::failure{make_error_code(boost::system::errc::io_error)}).status, 500u);
  EXPECT_EQ(error_body("c", "m"), (nlohmann::json{{"error", {{"code", "c"}, {"message", "m"}}}}));
}

TEST(static_files, serves_inside_the_root_only) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(GYRORTS_BINARY_DIR) / "api_static_test" / "root";
  fs::remove_all(root.parent_path());
  fs::create_directories(root / "js");
  std::ofstream(root / "index.html") << "<p>index</p>";
  std::ofstream(root / "js" / "app.js") << "let a = 1;";
  std::ofstream(root.parent_path() / "secret.txt") << "secret";
  fs::create_symlink(root.parent_path() / "secret.txt", root / "link.txt");
  const std::string r = root.string();

  EXPECT_EQ(load_static_file(r, "/")->body, "<p>index</p>");
  EXPECT_EQ(load_static_file(r, "/")->content_type, "text/html; charset=utf-8");
  EXPECT_EQ(load_static_file(r, "/js/app.js")->content_type, "text/javascript; charset=utf-8");
  EXPECT_FALSE(load_static_file(r, "/js").has_value());  // a directory without index.html
  for (const char* bad : {"/../secret.txt", "/js/../../secret.txt", "/./index.html", "//etc/passwd",
                          "/link.txt", "/nope.html", "/js\\..\\..\\secret.txt", "relative"}) {
    EXPECT_FALSE(load_static_file(r, bad).has_value()) << bad;
  }
  EXPECT_FALSE(load_static_file("", "/").has_value());
}

TEST(metrics, label_values_are_escaped) {
  EXPECT_EQ(escape_label("a\"b\\c\nd"), "a\\\"b\\\\c\\nd");
}

}  // namespace
}  // namespace gyrorts::api
