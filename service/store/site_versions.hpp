// site_versions.hpp: the stored versions of a site's control point and target lists.
#pragma once

#include "service/store/site.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gyrorts::service::store {

struct list_version {
  std::string site;
  std::string kind;          // "control_points" or "targets"
  std::int64_t version = 0;  // 1, 2, ... per site and kind (assigned by store_list_version)
  std::chrono::system_clock::time_point at;  // when it was stored (the database's clock)
  std::string by;                            // the token's name, or "config"
  std::string source;                        // "api" or "config"
  std::string changes_json = "{}";           // JSON object text
  std::string list_json = "[]";              // JSON array text
};

// The newest version of the site's list of `kind`, if any.
std::optional<list_version> latest_list_version(const std::string& db_url, const std::string& site,
                                                const std::string& kind);
// Every version, oldest first.
std::vector<list_version> list_versions(const std::string& db_url, const std::string& site,
                                        const std::string& kind);

// In one transaction: stores `v` as the next version of its site's list (the number is assigned
// under a lock of that list, so concurrent writers never take the same one) and replaces the
// site's rows of that table by `rows` (control_point_row or target_row, matching v.kind).
// Returns the stored version with its number and time. Throws db_unavailable or pqxx errors;
// nothing is stored then.
list_version store_list_version(const std::string& db_url, const list_version& v,
                                const std::vector<control_point_row>& rows);
list_version store_list_version(const std::string& db_url, const list_version& v,
                                const std::vector<target_row>& rows);
// The same inside the caller's transaction (at start, with save_site).
list_version store_list_version(pqxx::work& tx, const list_version& v);

}  // namespace gyrorts::service::store
