// list_diff.hpp: what changed between two versions of a list of objects with an "id".
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace gyrorts::service::records {

struct list_changes {
  std::vector<std::string> added;    // ids only in the new list, in its order
  std::vector<std::string> removed;  // ids only in the old list, in its order
  // Ids in both whose objects differ, in the new list's order, with the keys that differ (sorted).
  std::vector<std::pair<std::string, std::vector<std::string>>> changed;
  bool reordered = false;  // the same ids in another order

  bool empty() const { return added.empty() && removed.empty() && changed.empty() && !reordered; }
};

// `before` and `after` are JSON arrays of objects, each with a string "id" (as the API serves
// them). Numbers compare by value (0 equals 0.0).
list_changes diff_lists(const nlohmann::json& before, const nlohmann::json& after);

// {"added": [...], "removed": [...], "changed": [{"id", "fields": [...]}], "reordered": bool}
nlohmann::json to_json(const list_changes& changes);

// One line for a person: `K2 added; K1 removed; K3: northing, easting changed; order changed`,
// or "no change".
std::string describe(const list_changes& changes);

}  // namespace gyrorts::service::records
