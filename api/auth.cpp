// auth.cpp: token lookup (constant time per token) and the role check of a route.
#include "api/auth.hpp"

#include <cstddef>

namespace gyrorts::api {
namespace {

// Compares without an early exit on the first differing byte.
bool same_secret(std::string_view a, std::string_view b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = a.size() < b.size() ? a.size() : b.size();
  for (std::size_t i = 0; i < n; ++i)
    diff = static_cast<unsigned char>(
        diff | (static_cast<unsigned char>(a[i]) ^ static_cast<unsigned char>(b[i])));
  return diff == 0;
}

bool iequals_prefix(std::string_view text, std::string_view prefix) {
  if (text.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    char c = text[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != prefix[i]) return false;
  }
  return true;
}

}  // namespace

std::string_view to_string(role value) {
  return value == role::operator_ ? "operator" : "viewer";
}

std::string_view to_string(access value) {
  switch (value) {
    case access::open:
      return "open";
    case access::read:
      return "read";
    case access::write:
      return "write";
  }
  return "open";
}

service::result<principal> authorize(const server_config& config, access needed,
                                     std::string_view authorization, std::string_view query_token) {
  using service::errc;
  if (needed == access::open) return principal{role::viewer, "anonymous"};
  std::string_view token;
  bool presented = false;
  if (!authorization.empty()) {
    if (!iequals_prefix(authorization, "bearer ")) {
      return service::failure{errc::unauthorized,
                              "the Authorization header must be 'Bearer TOKEN'"};
    }
    token = authorization.substr(7);
    while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
    while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
    presented = true;
  } else if (!query_token.empty()) {
    token = query_token;
    presented = true;
  }

  if (!presented) {
    if (needed == access::read && config.allow_anonymous_reads)
      return principal{role::viewer, "anonymous"};
    return service::failure{errc::unauthorized, "a bearer token is required"};
  }

  const token_config* match = nullptr;
  for (const auto& t : config.tokens) {
    if (same_secret(t.token, token) && !t.token.empty()) match = &t;
  }
  if (match == nullptr) return service::failure{errc::unauthorized, "unknown token"};
  if (needed == access::write && match->access != role::operator_) {
    return service::failure{
        errc::forbidden, "this needs the operator role; token '" + match->name + "' is a viewer"};
  }
  return principal{match->access, match->name};
}

}  // namespace gyrorts::api
