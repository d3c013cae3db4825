// static_files.hpp: the dashboard's files under a root directory, with safe path handling.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace gyrorts::api {

struct static_file {
  std::string content_type;
  std::string body;
};

// The file for a decoded URL path ("/" and directories mean their index.html). Nothing when the
// root is empty, the path has "." / ".." / empty-name tricks, a backslash or NUL, resolves outside
// the root (symbolic links included), is not a regular file, or is larger than 16 MiB.
std::optional<static_file> load_static_file(const std::string& root, std::string_view path);

// A MIME type from the file name's extension.
std::string_view mime_type(std::string_view path);

}  // namespace gyrorts::api
