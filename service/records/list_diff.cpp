// list_diff.cpp: the difference of two lists by id and key.
#include "service/records/list_diff.hpp"

#include <algorithm>
#include <set>

namespace gyrorts::service::records {

namespace {

std::string id_of(const nlohmann::json& item) {
  const auto it = item.find("id");
  return it != item.end() && it->is_string() ? it->get<std::string>() : std::string();
}

const nlohmann::json* find_id(const nlohmann::json& list, const std::string& id) {
  for (const auto& item : list)
    if (id_of(item) == id) return &item;
  return nullptr;
}

std::vector<std::string> differing_keys(const nlohmann::json& a, const nlohmann::json& b) {
  std::set<std::string> keys;
  for (const auto& [k, v] : a.items()) keys.insert(k);
  for (const auto& [k, v] : b.items()) keys.insert(k);
  std::vector<std::string> out;
  for (const auto& k : keys) {
    const auto ia = a.find(k);
    const auto ib = b.find(k);
    if (ia == a.end() || ib == b.end() || *ia != *ib) out.push_back(k);
  }
  return out;
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

list_changes diff_lists(const nlohmann::json& before, const nlohmann::json& after) {
  list_changes out;
  std::vector<std::string> common_before, common_after;
  for (const auto& item : after) {
    const auto id = id_of(item);
    const auto* old = find_id(before, id);
    if (!old) {
      out.added.push_back(id);
      continue;
    }
    common_after.push_back(id);
    if (auto keys = differing_keys(*old, item); !keys.empty())
      out.changed.emplace_back(id, std::move(keys));
  }
  for (const auto& item : before) {
    const auto id = id_of(item);
    if (find_id(after, id))
      common_before.push_back(id);
    else
      out.removed.push_back(id);
  }
  out.reordered = common_before != common_after;
  return out;
}

nlohmann::json to_json(const list_changes& changes) {
  nlohmann::json changed = nlohmann::json::array();
  for (const auto& [id, fields] : changes.changed)
    changed.push_back({{"id", id}, {"fields", fields}});
  return {{"added", changes.added},
          {"removed", changes.removed},
          {"changed", std::move(changed)},
          {"reordered", changes.reordered}};
}

std::string describe(const list_changes& changes) {
  std::vector<std::string> parts;
  if (!changes.added.empty()) parts.push_back(joined(changes.added) + " added");
  if (!changes.removed.empty()) parts.push_back(joined(changes.removed) + " removed");
  for (const auto& [id, fields] : changes.changed)
    parts.push_back(id + ": " + joined(fields) + " changed");
  if (changes.reordered) parts.emplace_back("order changed");
  if (parts.empty()) return "no change";
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

}  // namespace gyrorts::service::records
