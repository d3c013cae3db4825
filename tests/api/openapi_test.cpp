// openapi_test.cpp: the OpenAPI document against the route table and the running server.
#include "api/openapi.hpp"
#include "api/routes.hpp"
#include "tests/api/test_harness.hpp"

#include <boost/beast/http/verb.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

namespace gyrorts::api {
namespace {

namespace http = boost::beast::http;
using testing::operator_token;

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

const nlohmann::json& document() {
  static const nlohmann::json doc = nlohmann::json::parse(openapi_document());
  return doc;
}

// Every "$ref" below `node`.
void collect_refs(const nlohmann::json& node, std::vector<std::string>& out) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      if (key == "$ref" && value.is_string()) out.push_back(value.get<std::string>());
      collect_refs(value, out);
    }
  } else if (node.is_array()) {
    for (const auto& v : node) collect_refs(v, out);
  }
}

TEST(openapi, the_compiled_document_is_the_file) {
  std::ifstream in(std::string(GYRORTS_SOURCE_DIR) + "/api/openapi.json");
  std::stringstream file;
  file << in.rdbuf();
  EXPECT_EQ(nlohmann::json::parse(file.str()), document());
  EXPECT_EQ(document()["openapi"], "3.1.0");
  EXPECT_EQ(document()["servers"][0]["url"], std::string(api_prefix));
}

TEST(openapi, every_route_is_documented_with_its_access) {
  const auto& paths = document()["paths"];
  for (const auto& r : routes()) {
    const std::string path(r.pattern);
    const std::string method = lower(http::to_string(r.method));
    ASSERT_TRUE(paths.contains(path)) << path;
    ASSERT_TRUE(paths[path].contains(method)) << method << " " << path;
    const auto& op = paths[path][method];
    EXPECT_EQ(op["operationId"], std::string(r.operation_id)) << path;
    EXPECT_EQ(op["x-gyrorts-access"], std::string(to_string(r.needed))) << path;
    EXPECT_EQ(op["security"].empty(), r.needed == access::open) << path;
    EXPECT_TRUE(op["responses"].is_object() && !op["responses"].empty()) << path;
    // Each {name} of the pattern is a documented path parameter.
    for (std::size_t open = path.find('{'); open != std::string::npos;
         open = path.find('{', open + 1)) {
      const std::string name = path.substr(open + 1, path.find('}', open) - open - 1);
      bool declared = false;
      for (const auto& p : op.value("parameters", nlohmann::json::array()))
        declared = declared || (p["in"] == "path" && p["name"] == name && p["required"] == true);
      EXPECT_TRUE(declared) << name << " in " << path;
    }
  }
}

TEST(openapi, every_documented_operation_is_a_route) {
  std::set<std::pair<std::string, std::string>> table;
  for (const auto& r : routes())
    table.emplace(std::string(r.pattern), lower(http::to_string(r.method)));
  std::set<std::string> operation_ids;
  for (const auto& [path, item] : document()["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      EXPECT_TRUE(table.count({path, method})) << method << " " << path;
      EXPECT_TRUE(operation_ids.insert(op["operationId"].get<std::string>()).second);
    }
  }
  EXPECT_EQ(operation_ids.size(), routes().size());
}

TEST(openapi, every_reference_resolves) {
  std::vector<std::string> refs;
  collect_refs(document(), refs);
  EXPECT_FALSE(refs.empty());
  for (const auto& ref : refs) {
    ASSERT_EQ(ref.rfind("#/components/schemas/", 0), 0u) << ref;
    EXPECT_TRUE(document()["components"]["schemas"].contains(ref.substr(21))) << ref;
  }
}

// Walks the running server: every documented operation answers (not 404 "no such route", not
// 405), and the document it serves is this one.
TEST(openapi, the_running_server_has_every_documented_route) {
  testing::running_server server;
  EXPECT_EQ(testing::http_call(server.port(), http::verb::get, "/api/v1/openapi.json").json(),
            document());
  for (const auto& [path, item] : document()["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      std::string target = std::string(api_prefix) + path;
      // {id}: a station, or a target under /targets.
      if (const auto at = target.find("{id}"); at != std::string::npos)
        target.replace(at, 4, path.starts_with("/targets/") ? "t1" : "s1");
      std::string body;
      if (method == "post") body = R"({"command":"reset"})";
      if (method == "put") {  // what is there now, so that later checks still find t1
        const auto now = testing::http_call(server.port(), http::verb::get, target, operator_token);
        body = now.json()[path.substr(1)].dump();
      }
      if (path == "/tracks" || path == "/analysis") target += "?target=t1";
      std::string upper = method;
      for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      const auto verb = http::string_to_verb(upper);
      const auto r = testing::http_call(server.port(), verb, target, operator_token, body);
      EXPECT_NE(r.error_code(), "not_found") << method << " " << target;
      EXPECT_NE(r.status, 405u) << method << " " << target;
      EXPECT_LT(r.status, 500u) << method << " " << target;
      if (path == "/stream") {
        EXPECT_EQ(r.status, 426u);
      } else if (path != "/analysis") {  // the test backend has no configured truth: 422
        EXPECT_EQ(r.status, 200u) << method << " " << target << " " << r.body;
      }
    }
  }
}

}  // namespace
}  // namespace gyrorts::api
