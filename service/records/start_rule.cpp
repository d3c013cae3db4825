// start_rule.cpp: the stored edit wins over the file, unless --site-from-config.
#include "service/records/start_rule.hpp"

namespace gyrorts::service::records {

namespace {

bool has_id(const nlohmann::json& list, const std::string& id) {
  for (const auto& item : list)
    if (item.is_object() && item.value("id", "") == id) return true;
  return false;
}

}  // namespace

start_choice choose_start_list(std::string_view what, const nlohmann::json& file_list,
                               const std::optional<stored_list>& stored, bool site_from_config,
                               const std::vector<std::pair<std::string, std::string>>& used) {
  start_choice out;
  const std::string name(what);
  if (!stored) {
    out.store_file_version = true;  // the first version: the file's
    return out;
  }
  out.changes = diff_lists(stored->list, file_list);
  if (out.changes.empty()) return out;  // the same list: nothing to store, nothing to say
  const std::string stored_name = "the stored " + name + " (version " +
                                  std::to_string(stored->version) + ", by " + stored->by + " at " +
                                  stored->at + ")";
  if (site_from_config) {
    out.store_file_version = true;
    out.warning = "taking the file's " + name + " (--site-from-config) over " + stored_name +
                  "; the file differs: " + describe(out.changes);
    return out;
  }
  out.source = start_source::stored;
  out.warning = "serving " + stored_name +
                ", not the file's, which differs: " + describe(out.changes) +
                " (serve --site-from-config takes the file's)";
  for (const auto& [station, id] : used)
    if (!has_id(stored->list, id)) {
      out.error = stored_name + " lack \"" + id + "\", which station " + station +
                  " uses: correct them through the API, or start with --site-from-config to take"
                  " the file's";
      break;
    }
  return out;
}

}  // namespace gyrorts::service::records
