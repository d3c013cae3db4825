// start_rule.hpp: which list a start serves when the file's and the stored version differ.
// The rule (docs/configuration.md, "Control points and targets that last"): the stored version
// wins, with a warning naming what differs; `serve --site-from-config` takes the file's list and
// stores it as a new version.
#pragma once

#include "service/records/list_diff.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gyrorts::service::records {

struct stored_list {
  nlohmann::json list;  // as the API serves it
  std::int64_t version = 0;
  std::string by;  // who stored it
  std::string at;  // when, as text
};

enum class start_source { file, stored };

struct start_choice {
  start_source source = start_source::file;
  bool store_file_version = false;  // store the file's list as a new version (source "config")
  list_changes changes;             // from the stored version to the file's list
  std::string warning;              // empty: nothing to say
  std::string error;                // not empty: the service cannot start with this choice
};

// `what`: "control points" or "targets". `used`: (station, id) pairs the stations' configuration
// refers to; a served list lacking one of them is an error naming both.
start_choice choose_start_list(std::string_view what, const nlohmann::json& file_list,
                               const std::optional<stored_list>& stored, bool site_from_config,
                               const std::vector<std::pair<std::string, std::string>>& used);

}  // namespace gyrorts::service::records
