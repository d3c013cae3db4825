// site_versions.cpp: storing and reading the versions of the control point and target lists.
#include "service/store/site_versions.hpp"

#include "service/store/db_sink.hpp"
#include "service/store/pg_util.hpp"

namespace gyrorts::service::store {

namespace {

const std::string columns = "site, kind, version, " + timestamptz_to_micros("changed_at") +
                            ", changed_by, source, changes::text, list::text";

list_version version_of(const pqxx::row& r) {
  return {r[0].as<std::string>(),  r[1].as<std::string>(),
          r[2].as<std::int64_t>(), from_micros(r[3].as<std::int64_t>()),
          r[4].as<std::string>(),  r[5].as<std::string>(),
          r[6].as<std::string>(),  r[7].as<std::string>()};
}

template <class Rows, class Replace>
list_version store_with_rows(const std::string& db_url, const list_version& v, const Rows& rows,
                             Replace replace) {
  auto c = connect(db_url, "gyrorts-site");
  pqxx::work tx(*c);
  auto stored = store_list_version(tx, v);
  replace(tx, valid_utf8(v.site), rows);
  tx.commit();
  return stored;
}

}  // namespace

std::optional<list_version> latest_list_version(const std::string& db_url, const std::string& site,
                                                const std::string& kind) {
  auto c = connect(db_url, "gyrorts-site");
  pqxx::read_transaction tx(*c);
  const auto r = tx.exec_params("SELECT " + columns +
                                    " FROM site_list_versions WHERE site = $1 AND kind = $2"
                                    " ORDER BY version DESC LIMIT 1",
                                site, kind);
  tx.commit();
  if (r.empty()) return std::nullopt;
  return version_of(r[0]);
}

std::vector<list_version> list_versions(const std::string& db_url, const std::string& site,
                                        const std::string& kind) {
  auto c = connect(db_url, "gyrorts-site");
  pqxx::read_transaction tx(*c);
  std::vector<list_version> out;
  for (const auto& r : tx.exec_params("SELECT " + columns +
                                          " FROM site_list_versions WHERE site = $1 AND"
                                          " kind = $2 ORDER BY version",
                                      site, kind))
    out.push_back(version_of(r));
  tx.commit();
  return out;
}

list_version store_list_version(pqxx::work& tx, const list_version& v) {
  const std::string site = valid_utf8(v.site);
  // One writer per list at a time: the next number is read and taken under this lock.
  tx.exec_params("SELECT pg_advisory_xact_lock(hashtext('gyrorts-site-list/' || $1 || '/' || $2))",
                 site, v.kind);
  const auto r = tx.exec_params1(
      "INSERT INTO site_list_versions (site, kind, version, changed_by, source, changes, list)"
      " SELECT $1, $2, coalesce(max(version), 0) + 1, $3, $4, $5::jsonb, $6::jsonb"
      " FROM site_list_versions WHERE site = $1 AND kind = $2 RETURNING " +
          columns,
      site, v.kind, valid_utf8(v.by), v.source, valid_utf8(v.changes_json),
      valid_utf8(v.list_json));
  return version_of(r);
}

list_version store_list_version(const std::string& db_url, const list_version& v,
                                const std::vector<control_point_row>& rows) {
  return store_with_rows(db_url, v, rows, replace_control_point_rows);
}

list_version store_list_version(const std::string& db_url, const list_version& v,
                                const std::vector<target_row>& rows) {
  return store_with_rows(db_url, v, rows, replace_target_rows);
}

}  // namespace gyrorts::service::store
