// static_files.cpp: resolves a URL path inside the dashboard root and reads the file.
#include "api/static_files.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

namespace gyrorts::api {
namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t max_file_bytes = 16u * 1024u * 1024u;

bool ends_with(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

// True when every segment of the URL path is an ordinary name.
bool safe_segments(std::string_view path) {
  if (path.empty() || path.front() != '/') return false;
  std::string_view rest = path.substr(1);
  while (!rest.empty()) {
    const auto slash = rest.find('/');
    const std::string_view seg = rest.substr(0, slash);
    if (seg == "." || seg == "..") return false;
    if (seg.empty() && slash != std::string_view::npos) return false;  // "//"
    if (seg.find('\\') != std::string_view::npos || seg.find('\0') != std::string_view::npos)
      return false;
    if (slash == std::string_view::npos) break;
    rest.remove_prefix(slash + 1);
  }
  return true;
}

}  // namespace

std::string_view mime_type(std::string_view path) {
  if (ends_with(path, ".html") || ends_with(path, ".htm")) return "text/html; charset=utf-8";
  if (ends_with(path, ".css")) return "text/css; charset=utf-8";
  if (ends_with(path, ".js") || ends_with(path, ".mjs")) return "text/javascript; charset=utf-8";
  if (ends_with(path, ".json")) return "application/json";
  if (ends_with(path, ".svg")) return "image/svg+xml";
  if (ends_with(path, ".png")) return "image/png";
  if (ends_with(path, ".jpg") || ends_with(path, ".jpeg")) return "image/jpeg";
  if (ends_with(path, ".ico")) return "image/vnd.microsoft.icon";
  if (ends_with(path, ".txt")) return "text/plain; charset=utf-8";
  if (ends_with(path, ".woff2")) return "font/woff2";
  if (ends_with(path, ".map")) return "application/json";
  return "application/octet-stream";
}

std::optional<static_file> load_static_file(const std::string& root, std::string_view path) {
  if (root.empty() || !safe_segments(path)) return std::nullopt;
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  fs::path wanted = base / fs::path(std::string(path.substr(1)));
  if (path.back() == '/' || fs::is_directory(wanted, ec)) wanted /= "index.html";
  const fs::path real = fs::canonical(wanted, ec);
  if (ec) return std::nullopt;
  // The resolved file must lie inside the root.
  const auto [root_end, ignored] =
      std::mismatch(base.begin(), base.end(), real.begin(), real.end());
  if (root_end != base.end()) return std::nullopt;
  if (!fs::is_regular_file(real, ec) || ec) return std::nullopt;
  const auto size = fs::file_size(real, ec);
  if (ec || size > max_file_bytes) return std::nullopt;
  std::ifstream in(real, std::ios::binary);
  if (!in) return std::nullopt;
  static_file out;
  out.body.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  out.content_type = std::string(mime_type(real.filename().string()));
  return out;
}

}  // namespace gyrorts::api
