// auth.hpp: bearer tokens with roles (viewer reads and streams, operator also writes).
#pragma once

#include "api/server_config.hpp"
#include "service/errors.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace gyrorts::api {

// What a route needs: nothing (health, openapi, dashboard), a reader, or an operator.
enum class access : std::uint8_t { open, read, write };
std::string_view to_string(access value);

struct principal {
  role access_role = role::viewer;
  std::string name;  // the token's name; "anonymous" without a token
};

// Checks the credentials of one request against what the route needs.
// `authorization` is the Authorization header ("Bearer TOKEN") or empty; `query_token` is the
// access_token query parameter (accepted on the WebSocket upgrade only) or empty.
// Failures: errc::unauthorized (none where one is needed, malformed header, unknown token),
// errc::forbidden (a viewer on a write route). Open routes check nothing. Where anonymous reads
// are allowed, a presented but unknown token is still refused: a wrong token never counts as none.
service::result<principal> authorize(const server_config& config, access needed,
                                     std::string_view authorization, std::string_view query_token);

}  // namespace gyrorts::api
