// site_start.cpp: the site tables and the list versions at start.
#include "app/site_start.hpp"

#include "service/hub/fix_json.hpp"
#include "service/records/site_rows_of.hpp"
#include "service/records/start_rule.hpp"
#include "service/store/pg_util.hpp"
#include "service/store/site_versions.hpp"

namespace gyrorts::app {

namespace {

namespace records = service::records;
namespace store = service::store;

// One list's choice; `items` becomes the served list. The version to store, if any, in `pending`.
template <class Item, class Parse>
records::start_choice choose(const std::string& db_url, const service::service_config& config,
                             const std::string& kind, const char* what, std::vector<Item>& items,
                             Parse parse, bool site_from_config,
                             const std::vector<std::pair<std::string, std::string>>& used,
                             std::optional<store::list_version>& latest) {
  latest = store::latest_list_version(db_url, config.site.id, kind);
  std::optional<records::stored_list> stored;
  std::vector<Item> stored_items;
  if (latest) {
    try {
      // Through today's validation, so that both sides have every key with today's defaults.
      stored_items = parse(nlohmann::json::parse(latest->list_json), "/" + kind);
    } catch (const std::exception& e) {
      throw site_start_error("the stored " + std::string(what) + " (version " +
                             std::to_string(latest->version) + ") are not valid now (" + e.what() +
                             "): start with --site-from-config to take the file's");
    }
    stored = records::stored_list{records::list_json(stored_items), latest->version, latest->by,
                                  service::format_utc(latest->at)};
  }
  auto choice =
      records::choose_start_list(what, records::list_json(items), stored, site_from_config, used);
  if (!choice.error.empty()) throw site_start_error(choice.error);
  if (choice.source == records::start_source::stored) items = std::move(stored_items);
  return choice;
}

store::list_version file_version(const service::service_config& config, const std::string& kind,
                                 const records::list_changes& changes, const nlohmann::json& list) {
  store::list_version v;
  v.site = config.site.id;
  v.kind = kind;
  v.by = "config";
  v.source = "config";
  v.changes_json = records::to_json(changes).dump();
  v.list_json = list.dump();
  return v;
}

}  // namespace

site_start sync_site(const std::string& db_url, service::service_config& config,
                     bool site_from_config) {
  site_start out;
  std::optional<store::list_version> latest_cp, latest_tg;
  const auto cp = choose(db_url, config, "control_points", "control points", config.control_points,
                         service::parse_control_points, site_from_config,
                         records::used_control_points(config), latest_cp);
  const auto tg =
      choose(db_url, config, "targets", "targets", config.targets, service::parse_targets,
             site_from_config, records::used_targets(config), latest_tg);
  auto c = store::connect(db_url, "gyrorts-site");
  pqxx::work tx(*c);
  store::save_site(tx, records::site_rows_of(config), true);
  out.control_points_version = latest_cp ? latest_cp->version : 0;
  out.targets_version = latest_tg ? latest_tg->version : 0;
  if (cp.store_file_version) {
    // A first version lists every item as added.
    const auto changes = latest_cp ? cp.changes
                                   : records::diff_lists(nlohmann::json::array(),
                                                         records::list_json(config.control_points));
    out.control_points_version =
        store::store_list_version(tx, file_version(config, "control_points", changes,
                                                   records::list_json(config.control_points)))
            .version;
  }
  if (tg.store_file_version) {
    const auto changes = latest_tg ? tg.changes
                                   : records::diff_lists(nlohmann::json::array(),
                                                         records::list_json(config.targets));
    out.targets_version =
        store::store_list_version(
            tx, file_version(config, "targets", changes, records::list_json(config.targets)))
            .version;
  }
  tx.commit();
  for (const auto* w : {&cp.warning, &tg.warning})
    if (!w->empty()) out.warnings.push_back(*w);
  return out;
}

}  // namespace gyrorts::app
