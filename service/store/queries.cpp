// queries.cpp: the SQL of the API's reads and the mapping of rows back to service types.
#include "service/store/queries.hpp"

#include "service/store/pg_util.hpp"

#include <nlohmann/json.hpp>

#include <limits>
#include <mutex>
#include <stdexcept>

namespace gyrorts::service::store {

namespace {

const std::string fix_columns =
    "station, target, setup_id, seq, " + timestamptz_to_micros("measured_at") + ", " +
    timestamptz_to_micros("received_at") +
    ", hz, v, slope, northing, easting, height, array_to_string(covariance, ','),"
    " array_to_string(velocity, ','), smoothed_northing, smoothed_easting, smoothed_height,"
    " quality, latitude, longitude, ellipsoidal_height";

double num(const pqxx::field& f) {
  return parse_double(f.c_str());
}

// NULL (not yet computed) as NaN.
double num_or_nan(const pqxx::field& f) {
  return f.is_null() ? std::numeric_limits<double>::quiet_NaN() : num(f);
}

template <std::size_t N>
void parse_array(const pqxx::field& f, std::array<double, N>& out) {
  const std::string_view s = f.c_str();
  std::size_t pos = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const std::size_t comma = s.find(',', pos);
    if ((comma == std::string_view::npos) != (i + 1 == N))
      throw std::runtime_error("stored array has not " + std::to_string(N) + " elements");
    out[i] = parse_double(s.substr(pos, comma == std::string_view::npos ? s.npos : comma - pos));
    pos = comma + 1;
  }
}

service::fix to_fix(const pqxx::row& r) {
  service::fix f;
  f.station = r[0].as<std::string>();
  f.target = r[1].as<std::string>();
  f.setup_id = r[2].as<std::int64_t>();
  f.seq = r[3].as<std::int64_t>();
  f.measured_at = from_micros(r[4].as<std::int64_t>());
  f.received_at = from_micros(r[5].as<std::int64_t>());
  f.observation = {num(r[6]), num(r[7]), num(r[8])};
  f.position = {num(r[9]), num(r[10]), num(r[11])};
  parse_array(r[12], f.covariance);
  parse_array(r[13], f.velocity);
  f.smoothed = {num(r[14]), num(r[15]), num(r[16])};
  f.quality = static_cast<std::uint32_t>(r[17].as<std::int64_t>());
  f.geodetic = {num_or_nan(r[18]), num_or_nan(r[19]), num_or_nan(r[20])};
  return f;
}

service::station_event::kind event_kind(const std::string& s) {
  if (s == "state_change") return service::station_event::kind::state_change;
  if (s == "command") return service::station_event::kind::command;
  if (s == "alert") return service::station_event::kind::alert;
  return service::station_event::kind::fault;
}

// A WHERE clause over fixes for a track query, its parameters appended to `params`.
std::string track_where(const track_query& q, std::vector<std::string>& params) {
  params.push_back(q.target);
  std::string w = "target = $" + std::to_string(params.size());
  if (q.station) {
    params.push_back(*q.station);
    w += " AND station = $" + std::to_string(params.size());
  }
  if (q.from) {
    params.push_back(std::to_string(to_micros(*q.from)));
    w += " AND measured_at >= " +
         micros_to_timestamptz("$" + std::to_string(params.size()) + "::bigint");
  }
  if (q.to) {
    params.push_back(std::to_string(to_micros(*q.to)));
    w += " AND measured_at <= " +
         micros_to_timestamptz("$" + std::to_string(params.size()) + "::bigint");
  }
  return w;
}

}  // namespace

struct query_client::impl {
  std::string url;
  std::mutex m;
  std::unique_ptr<pqxx::connection> conn;

  // Runs fn(transaction) in a read-only transaction; one retry on a fresh connection when the
  // old one broke (the server restarted since the last query).
  template <class Fn>
  auto run(Fn&& fn) {
    const std::lock_guard lk(m);
    for (int attempt = 0;; ++attempt) {
      try {
        if (conn && connection_dropped(*conn)) conn.reset();  // the server restarted since
        if (!conn) conn = connect(url, "gyrorts-query");
        pqxx::read_transaction tx(*conn);
        auto out = fn(tx);
        tx.commit();
        return out;
      } catch (const pqxx::broken_connection& e) {
        conn.reset();
        if (attempt >= 1) throw db_unavailable(std::string("PostgreSQL went away: ") + e.what());
      }
    }
  }
};

query_client::query_client(std::string db_url) : impl_(std::make_unique<impl>()) {
  impl_->url = std::move(db_url);
}

query_client::~query_client() = default;

std::vector<service::fix> query_client::track(const track_query& q) {
  std::vector<std::string> params;
  const std::string sql = "SELECT " + fix_columns + " FROM fixes WHERE " + track_where(q, params) +
                          " ORDER BY measured_at, station, seq LIMIT " + std::to_string(q.limit);
  return impl_->run([&](pqxx::transaction_base& tx) {
    std::vector<service::fix> out;
    for (const auto& row : tx.exec_params(sql, pqxx::prepare::make_dynamic_params(params)))
      out.push_back(to_fix(row));
    return out;
  });
}

std::vector<service::target_fix> query_client::target_track(const track_query& q) {
  std::vector<std::string> params{q.target};
  std::string where = "target = $1";
  if (q.from) {
    params.push_back(std::to_string(to_micros(*q.from)));
    where += " AND t >= " + micros_to_timestamptz("$" + std::to_string(params.size()) + "::bigint");
  }
  if (q.to) {
    params.push_back(std::to_string(to_micros(*q.to)));
    where += " AND t <= " + micros_to_timestamptz("$" + std::to_string(params.size()) + "::bigint");
  }
  const std::string sql = "SELECT target, seq, " + timestamptz_to_micros("t") +
                          ", northing, easting, height, latitude, longitude, ellipsoidal_height,"
                          " array_to_string(covariance, ','), array_to_string(velocity, ','),"
                          " array_to_json(stations)::text, updated_by FROM target_track WHERE " +
                          where + " ORDER BY t, updated_by LIMIT " + std::to_string(q.limit);
  return impl_->run([&](pqxx::transaction_base& tx) {
    std::vector<service::target_fix> out;
    for (const auto& r : tx.exec_params(sql, pqxx::prepare::make_dynamic_params(params))) {
      service::target_fix f;
      f.target = r[0].as<std::string>();
      f.seq = r[1].as<std::int64_t>();
      f.t = from_micros(r[2].as<std::int64_t>());
      f.position = {num(r[3]), num(r[4]), num(r[5])};
      f.geodetic = {num_or_nan(r[6]), num_or_nan(r[7]), num_or_nan(r[8])};
      parse_array(r[9], f.covariance);
      parse_array(r[10], f.velocity);
      for (const auto& s : nlohmann::json::parse(r[11].as<std::string>()))
        f.stations.push_back(s.get<std::string>());
      f.updated_by = r[12].as<std::string>();
      out.push_back(std::move(f));
    }
    return out;
  });
}

std::string query_client::track_geojson(const track_query& q) {
  std::vector<std::string> params;
  const std::string sql =
      "SELECT json_build_object('type', 'FeatureCollection',"
      " 'crs', (SELECT CASE WHEN srid > 0 THEN json_build_object('type', 'name', 'properties',"
      "   json_build_object('name', 'EPSG:' || srid)) END FROM geometry_columns"
      "   WHERE f_table_schema = current_schema() AND f_table_name = 'fixes'"
      "   AND f_geometry_column = 'geom'),"
      " 'features', coalesce(json_agg(json_build_object('type', 'Feature',"
      "   'id', station || ':' || seq, 'geometry', ST_AsGeoJSON(geom, 6)::json,"
      "   'properties', json_build_object('station', station, 'target', target, 'seq', seq,"
      "     'setup_id', setup_id, 'measured_at',"
      "     to_char(measured_at AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS.US\"Z\"'),"
      "     'northing', northing, 'easting', easting, 'height', height,"
      "     'sigma_northing', sqrt(greatest(covariance[1], 0)),"
      "     'sigma_easting', sqrt(greatest(covariance[5], 0)),"
      "     'sigma_height', sqrt(greatest(covariance[9], 0)), 'quality', quality))"
      "   ORDER BY measured_at, station, seq), '[]'::json))::text"
      " FROM (SELECT * FROM fixes WHERE " +
      track_where(q, params) +
      " AND abs(northing) < 'Infinity' AND abs(easting) < 'Infinity'"
      " AND abs(height) < 'Infinity' ORDER BY measured_at, station, seq LIMIT " +
      std::to_string(q.limit) + ") f";
  return impl_->run([&](pqxx::transaction_base& tx) {
    return tx.exec_params1(sql, pqxx::prepare::make_dynamic_params(params))[0].as<std::string>();
  });
}

std::vector<service::fix> query_client::analysis_fixes(const std::string& target,
                                                       std::optional<time_point> from,
                                                       std::optional<time_point> to) {
  track_query q{target, std::nullopt, from, to, 0};
  std::vector<std::string> params;
  const std::string sql = "SELECT " + fix_columns + " FROM fixes WHERE " + track_where(q, params) +
                          " ORDER BY measured_at, station, seq";
  return impl_->run([&](pqxx::transaction_base& tx) {
    std::vector<service::fix> out;
    for (const auto& row : tx.exec_params(sql, pqxx::prepare::make_dynamic_params(params)))
      out.push_back(to_fix(row));
    return out;
  });
}

service::availability_inputs query_client::availability_inputs(const std::string& target,
                                                               std::optional<time_point> from,
                                                               std::optional<time_point> to) {
  std::vector<std::string> params{target};
  std::string fix_range, track_range, event_range;
  if (from) {
    params.push_back(std::to_string(to_micros(*from)));
    const auto p = micros_to_timestamptz("$" + std::to_string(params.size()) + "::bigint");
    fix_range += " AND measured_at >= " + p;
    track_range += " AND t >= " + p;
  }
  if (to) {
    params.push_back(std::to_string(to_micros(*to)));
    const auto p = micros_to_timestamptz("$" + std::to_string(params.size()) + "::bigint");
    fix_range += " AND measured_at <= " + p;
    track_range += " AND t <= " + p;
    event_range += " AND e.t <= " + p;
  }
  // sigma_h: the semi-major axis of the horizontal standard error ellipse, the square root of the
  // larger eigenvalue of the (N, E) block. Predicted (no distance), filter-rejected and
  // stale-set-up fixes do not count (quality bits 2, 4, 8: service::quality_flag).
  const std::string sigma_h =
      "sqrt(greatest((covariance[1] + covariance[5]) / 2 + sqrt(((covariance[1] - covariance[5]) /"
      " 2) ^ 2 + covariance[2] ^ 2), 0))";
  const std::string fixes_sql = "SELECT station, " + timestamptz_to_micros("measured_at") + ", " +
                                sigma_h + ", (quality & 14) = 0 FROM fixes WHERE target = $1" +
                                fix_range + " ORDER BY station, measured_at, seq";
  const std::string track_sql = "SELECT " + timestamptz_to_micros("t") + ", " + sigma_h +
                                " FROM target_track WHERE target = $1" + track_range +
                                " ORDER BY t, updated_by";
  const std::string events_sql =
      "SELECT e.station, " + timestamptz_to_micros("e.t") +
      ", e.from_state, e.state, e.reason FROM events e"
      " WHERE e.kind = 'state_change' AND e.station IN (SELECT DISTINCT station FROM fixes"
      " WHERE target = $1" +
      fix_range + ")" + event_range + " ORDER BY e.station, e.t, e.id";
  return impl_->run([&](pqxx::transaction_base& tx) {
    service::availability_inputs in;
    const auto dyn = [&] {
      return pqxx::prepare::make_dynamic_params(params);
    };
    for (const auto& r : tx.exec_params(fixes_sql, dyn())) {
      const auto station = r[0].as<std::string>();
      if (in.stations.empty() || in.stations.back().station != station)
        in.stations.push_back({station, {}, {}});
      in.stations.back().epochs.push_back(
          {from_micros(r[1].as<std::int64_t>()), num(r[2]), r[3].as<bool>()});
    }
    for (const auto& r : tx.exec_params(track_sql, dyn()))
      in.fused.push_back({from_micros(r[0].as<std::int64_t>()), num(r[1]), true});
    for (const auto& r : tx.exec_params(events_sql, dyn())) {
      const auto station = r[0].as<std::string>();
      for (auto& s : in.stations) {
        if (s.station != station) continue;
        service::station_event e;
        e.station = station;
        e.t = from_micros(r[1].as<std::int64_t>());
        e.from_state = r[2].as<std::string>();
        e.state = r[3].as<std::string>();
        e.reason = r[4].as<std::string>();
        s.events.push_back(std::move(e));
      }
    }
    return in;
  });
}

std::vector<service::fix> query_client::fixes_since(const std::string& station,
                                                    std::int64_t since_seq, std::size_t limit) {
  const std::string sql = "SELECT " + fix_columns +
                          " FROM fixes WHERE station = $1 AND seq > $2 ORDER BY seq LIMIT " +
                          std::to_string(limit);
  return impl_->run([&](pqxx::transaction_base& tx) {
    std::vector<service::fix> out;
    for (const auto& row : tx.exec_params(sql, station, since_seq)) out.push_back(to_fix(row));
    return out;
  });
}

namespace {

const std::string setup_columns =
    "SELECT station, id, " + timestamptz_to_micros("t") +
    ", northing, easting, height, omega, convergence, gyro_constant,"
    " array_to_string(covariance, ','), method, residuals::text, sigma0, quality, face::text,"
    " coalesce(control_points_version, 0), coalesce(gyro_calibration, 0) FROM setups";

service::setup_record setup_of(const pqxx::row& r) {
  service::setup_record s;
  s.station = r[0].as<std::string>();
  s.id = r[1].as<std::int64_t>();
  s.t = from_micros(r[2].as<std::int64_t>());
  s.northing = num(r[3]);
  s.easting = num(r[4]);
  s.height = num(r[5]);
  s.omega = num(r[6]);
  s.convergence = num(r[7]);
  s.gyro_constant = num(r[8]);
  parse_array(r[9], s.covariance);
  s.method = r[10].as<std::string>();
  s.residuals_json = r[11].as<std::string>();
  s.sigma0 = num(r[12]);
  s.quality = r[13].as<std::string>();
  s.face_json = r[14].as<std::string>();
  s.control_points_version = r[15].as<std::int64_t>();
  s.gyro_calibration = r[16].as<std::int64_t>();
  return s;
}

}  // namespace

std::vector<service::setup_record> query_client::setups(const std::optional<std::string>& station,
                                                        std::size_t limit) {
  std::vector<std::string> params;
  std::string sql = setup_columns;
  if (station) {
    params.push_back(*station);
    sql += " WHERE station = $1";
  }
  sql += " ORDER BY t, station, id LIMIT " + std::to_string(limit);
  return impl_->run([&](pqxx::transaction_base& tx) {
    std::vector<service::setup_record> out;
    for (const auto& r : tx.exec_params(sql, pqxx::prepare::make_dynamic_params(params)))
      out.push_back(setup_of(r));
    return out;
  });
}

std::optional<service::setup_record> query_client::last_setup(const std::string& station) {
  return impl_->run([&](pqxx::transaction_base& tx) -> std::optional<service::setup_record> {
    const auto rows =
        tx.exec_params(setup_columns + " WHERE station = $1 ORDER BY id DESC LIMIT 1", station);
    if (rows.empty()) return std::nullopt;
    return setup_of(rows[0]);
  });
}

std::vector<service::station_event> query_client::events(const std::string& station,
                                                         std::size_t limit,
                                                         std::optional<time_point> from,
                                                         std::optional<time_point> to) {
  std::vector<std::string> params{station};
  std::string where = "station = $1";
  if (from) {
    params.push_back(std::to_string(to_micros(*from)));
    where += " AND t >= " + micros_to_timestamptz("$" + std::to_string(params.size()) + "::bigint");
  }
  if (to) {
    params.push_back(std::to_string(to_micros(*to)));
    where += " AND t <= " + micros_to_timestamptz("$" + std::to_string(params.size()) + "::bigint");
  }
  const std::string sql = "SELECT station, " + timestamptz_to_micros("t") +
                          ", kind, from_state, state, reason, role FROM (SELECT * FROM events"
                          " WHERE " +
                          where + " ORDER BY t DESC, id DESC LIMIT " + std::to_string(limit) +
                          ") e ORDER BY t, id";
  return impl_->run([&](pqxx::transaction_base& tx) {
    std::vector<service::station_event> out;
    for (const auto& r : tx.exec_params(sql, pqxx::prepare::make_dynamic_params(params))) {
      service::station_event e;
      e.station = r[0].as<std::string>();
      e.t = from_micros(r[1].as<std::int64_t>());
      e.type = event_kind(r[2].as<std::string>());
      e.from_state = r[3].as<std::string>();
      e.state = r[4].as<std::string>();
      e.reason = r[5].as<std::string>();
      e.role = r[6].as<std::string>();
      out.push_back(std::move(e));
    }
    return out;
  });
}

std::int64_t query_client::max_seq(const std::string& station) {
  return impl_->run([&](pqxx::transaction_base& tx) {
    return tx.exec_params1("SELECT coalesce(max(seq), 0) FROM fixes WHERE station = $1", station)[0]
        .as<std::int64_t>();
  });
}

}  // namespace gyrorts::service::store
