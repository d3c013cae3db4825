// serve_command.cpp: `gyrorts serve`: config, migrations, store, stations, API, graceful shutdown.
#include "api/server.hpp"
#include "app/calibration_store.hpp"
#include "app/cli/command.hpp"
#include "app/fusion_sink.hpp"
#include "app/service_backend.hpp"
#include "app/site_start.hpp"
#include "drivers/cli/options.hpp"
#include "drivers/spawn_log.hpp"
#include "geo/crs.hpp"
#include "service/config/config.hpp"
#include "service/hub/fix_hub.hpp"
#include "service/mqtt/publisher.hpp"
#include "service/station/face.hpp"
#include "service/station/instrument_factory.hpp"
#include "service/station/node_manager.hpp"
#include "service/store/fix_writer.hpp"
#include "service/store/migrations.hpp"
#include "service/store/queries.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

namespace gyrorts::cli {

namespace asio = boost::asio;

namespace {

constexpr const char* usage_text =
    "usage: gyrorts serve --config FILE [OPTIONS]\n"
    "  Runs the service: the stations of the configuration, the REST and WebSocket API, the\n"
    "  store. SIGINT/SIGTERM stop it gracefully (exit 0).\n"
    "  --config FILE              the service configuration (docs/configuration.md)\n"
    "  --check                    validate the configuration and the options, then exit\n"
    "  --listen HOST:PORT         override api.listen (a host name must resolve to an address\n"
    "                             of this machine)\n"
    "  --db URL                   override database.url (also $GYRORTS_DB_URL)\n"
    "  --journal DIR              override database.journal_dir (relative: to the working\n"
    "                             directory, as every path on the command line)\n"
    "  --instrument STATION=HOST:PORT   a station's instrument over TCP (repeatable)\n"
    "  --instrument STATION=serial:DEVICE[@BAUD]\n"
    "                                   ... or on a serial line (the file's parity)\n"
    "  --migrations DIR           the migrations (default: found next to the executable)\n"
    "  --site-from-config         serve the file's control points and targets, stored as a new\n"
    "                             version, where a stored edit differs (default: the stored edit)\n"
    "  --threads N                I/O threads, 1..64 (default 2)\n"
    "  -h, --help                 this text     --version  the version and git commit\n"
    "  Exit: 0 done, 1 failed (cannot listen, migrations), 2 bad usage or configuration.\n";

struct serve_options {
  std::string config_path;
  std::optional<std::string> listen;
  std::optional<std::string> db;
  std::optional<std::string> journal;
  std::vector<std::string> instruments;  // STATION=HOST:PORT
  std::optional<std::filesystem::path> migrations;
  int threads = 2;
  bool check = false;             // --check: validate the configuration and the flags, then exit
  bool site_from_config = false;  // the file's lists win over stored edits
  bool help = false;
};

serve_options parse_args(std::span<char* const> args) {
  static constexpr std::array<cli::option, 9> known{{
      {"--config", "FILE"},
      {"--check", ""},
      {"--listen", "HOST:PORT"},
      {"--db", "URL"},
      {"--journal", "DIR"},
      {"--instrument", "STATION=HOST:PORT|serial:DEVICE[@BAUD]", true},
      {"--migrations", "DIR"},
      {"--threads", "N"},
      {"--site-from-config", ""},
  }};
  serve_options o;
  const auto p = cli::parse(args, known);
  o.help = p.help || p.version;
  if (o.help) return o;
  o.config_path = p.get("--config").value_or("");
  o.check = p.has("--check");
  o.site_from_config = p.has("--site-from-config");
  o.listen = p.get("--listen");
  o.db = p.get("--db");
  o.journal = p.get("--journal");
  o.instruments = p.all("--instrument");
  if (const auto m = p.get("--migrations")) o.migrations = *m;
  if (const auto t = p.get("--threads"))
    o.threads = static_cast<int>(cli::to_integer("--threads", *t, 1, 64));
  if (o.config_path.empty()) throw cli::usage_error("option '--config' is required");
  return o;
}

std::pair<std::string, std::uint16_t> split_host_port(const std::string& text,
                                                      const std::string& key) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw service::config_error(key, "must be HOST:PORT");
  const std::string port_text = text.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (port_text.empty() || *end != '\0' || port < 0 || port > 65535)
    throw service::config_error(key, "port must be 0..65535");
  return {text.substr(0, colon), static_cast<std::uint16_t>(port)};
}

// The address serve binds for api.listen: a numeric address or a host name resolved here, and in
// either case an address of this machine. `serve --check` and `serve` both take it from here, so
// the check refuses exactly what serve would.
std::pair<std::string, std::uint16_t> listen_address(const std::string& listen) {
  auto [host, port] = split_host_port(listen, "/api/listen");
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  boost::system::error_code ec;
  auto address = asio::ip::make_address(host, ec);
  asio::io_context io;
  if (ec) {
    asio::ip::tcp::resolver resolver(io);
    const auto found =
        resolver.resolve(host, std::to_string(port), asio::ip::resolver_base::numeric_service, ec);
    if (ec || found.empty())
      throw service::config_error("/api/listen",
                                  "cannot resolve the host '" + host + "': " + ec.message());
    address = found.begin()->endpoint().address();
  }
  asio::ip::tcp::acceptor probe(io);
  probe.open(address.is_v4() ? asio::ip::tcp::v4() : asio::ip::tcp::v6(), ec);
  if (!ec) probe.bind({address, 0}, ec);
  if (ec)
    throw service::config_error("/api/listen", "'" + address.to_string() +
                                                   "' is not an address this machine can listen "
                                                   "on: " +
                                                   ec.message());
  return {address.to_string(), port};
}

// Anonymous reads are meant for a dashboard on the same machine. On an address other machines can
// reach (0.0.0.0, a network interface) they are refused unless the config asks for them there too.
void check_anonymous_reads(const service::api_config& api, const std::string& address) {
  if (!api.allow_anonymous_reads || api.anonymous_reads_beyond_loopback) return;
  if (asio::ip::make_address(address).is_loopback()) return;
  throw service::config_error("/api/allow_anonymous_reads",
                              "would let anyone who reaches " + address +
                                  " read without a token: listen on a loopback address, or set "
                                  "/api/anonymous_reads_beyond_loopback to true to allow it");
}

// The link an --instrument value names, as the keys of a station's instrument block:
// "HOST:PORT" (TCP) or "serial:DEVICE[@BAUD]" (a serial line; the file's parity stays).
nlohmann::json link_of(const std::string& value) {
  static constexpr std::string_view serial = "serial:";
  if (value.rfind(serial, 0) != 0) {
    const auto [host, port] = split_host_port(value, "--instrument");
    return {{"transport", "tcp"}, {"host", host}, {"port", port}};
  }
  std::string device = value.substr(serial.size());
  nlohmann::json link = {{"transport", "serial"}};
  if (const auto at = device.rfind('@'); at != std::string::npos) {
    const std::string baud = device.substr(at + 1);
    device.resize(at);
    if (baud.empty() || baud.size() > 9 ||
        baud.find_first_not_of("0123456789") != std::string::npos)
      throw service::config_error("--instrument/baud", "must be a number of bits per second");
    link["baud"] = std::stoll(baud);
  }
  link["device"] = device;
  return link;
}

void apply_overrides(service::service_config& c, const serve_options& o) {
  if (o.listen) c.api.listen = *o.listen;
  if (c.mqtt) {
    if (const char* env = std::getenv("GYRORTS_MQTT_USERNAME"); env && *env) c.mqtt->username = env;
    if (const char* env = std::getenv("GYRORTS_MQTT_PASSWORD"); env && *env) c.mqtt->password = env;
    if (!c.mqtt->password.empty() && c.mqtt->username.empty())
      throw service::config_error("/mqtt/password", "needs a username");
  }
  if (const char* env = std::getenv("GYRORTS_DB_URL"); env && *env) c.database.url = env;
  if (o.db) c.database.url = *o.db;
  if (o.journal) {
    if (o.journal->empty()) throw service::config_error("--journal", "must name a folder");
    c.database.journal_dir = std::filesystem::absolute(*o.journal).lexically_normal().string();
  }
  for (const auto& spec : o.instruments) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos)
      throw service::config_error("--instrument",
                                  "must be STATION=HOST:PORT or STATION=serial:DEVICE[@BAUD]");
    const std::string id = spec.substr(0, eq);
    const nlohmann::json link = link_of(spec.substr(eq + 1));
    bool found = false;
    for (auto& s : c.stations) {
      if (s.id != id) continue;
      service::override_link(s.instrument, link, "--instrument");
      found = true;
    }
    if (!found) throw service::config_error("--instrument", "unknown station \"" + id + "\"");
  }
}

api::server_config server_config_of(const service::service_config& c,
                                    const std::pair<std::string, std::uint16_t>& listen) {
  api::server_config s;
  const auto& [host, port] = listen;
  s.address = host;
  s.port = port;
  s.max_connections = c.api.max_connections;
  s.max_body_bytes = c.api.max_body_bytes;
  s.allow_anonymous_reads = c.api.allow_anonymous_reads;
  s.max_header_bytes = c.api.max_header_bytes;
  s.request_timeout = c.api.request_timeout;
  s.idle_timeout = c.api.idle_timeout;
  s.handler_timeout = c.api.handler_timeout;
  s.stream_write_timeout = c.api.stream_write_timeout;
  s.stream_idle_timeout = c.api.stream_idle_timeout;
  s.stream_send_buffer = c.api.stream_send_buffer_bytes;
  s.stream_replay_limit = c.api.stream_replay_limit;
  s.max_track_limit = c.api.max_track_limit;
  s.max_event_limit = c.api.max_event_limit;
  for (const auto& t : c.api.tokens)
    s.tokens.push_back(
        {t.token, t.role == "operator" ? api::role::operator_ : api::role::viewer, t.name});
  if (!c.api.dashboard_dir.empty()) {
    s.dashboard_dir = c.api.dashboard_dir;
  } else if (const char* env = std::getenv("GYRORTS_DASHBOARD_DIR"); env && *env) {
    s.dashboard_dir = env;
  } else {
    s.dashboard_dir = GYRORTS_DEFAULT_DASHBOARD_DIR;
  }
  return s;
}

// The MQTT publisher's options from the configuration (docs/mqtt.md).
service::mqtt::publisher_options mqtt_options_of(const service::service_config& c) {
  const auto& m = *c.mqtt;
  service::mqtt::publisher_options o;
  o.connection.broker = m.broker;
  o.connection.ca_file = m.ca_file;
  o.connection.client_id = m.client_id;
  o.connection.username = m.username;
  o.connection.password = m.password;
  o.connection.keepalive_s = m.keepalive_s;
  o.connection.clean_session = false;
  o.topic_prefix = m.topic_prefix;
  o.site = c.site.id;
  o.qos = m.qos;
  o.outbox_capacity = m.outbox_size;
  for (const auto& s : c.stations) o.stations.push_back(s.id);
  o.log = [](const std::string& line) {
    std::clog << "gyrorts " << line << std::endl;
  };
  return o;
}

}  // namespace

int serve_command(std::span<char* const> args) {
  service::service_config config;
  serve_options options;
  std::pair<std::string, std::uint16_t> listen;
  try {
    options = parse_args(args);
  } catch (const std::invalid_argument& e) {
    return cli::report_usage_error(std::cerr, "gyrorts serve", e.what(),
                                   cli::first_line(usage_text));
  }
  if (options.help) {
    std::cout << usage_text;
    return 0;
  }
  try {
    config = service::load_config(options.config_path);
    apply_overrides(config, options);
    listen = listen_address(config.api.listen);
    check_anonymous_reads(config.api, listen.first);
    // Fail early on an unknown CRS rather than in the first station.
    if (!config.site.crs.empty()) geo::crs::from_definition(config.site.crs);
  } catch (const service::config_error& e) {
    std::cerr << "gyrorts serve: config error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "gyrorts serve: config error: /site/crs: " << e.what() << "\n";
    return 2;
  }
  if (options.check) {
    std::cout << "gyrorts serve: " << options.config_path << ": configuration ok ("
              << config.stations.size() << " station(s)); journal in "
              << config.database.journal_dir << std::endl;
    return 0;
  }

  const auto grid = geo::crs::of_site(config.site.crs, config.site.lat_deg, config.site.lon_deg);
  app::site_start site_versions;
  service::gyro_constants gyro_constants;  // the accepted calibrations, per instrument serial
  if (!config.database.url.empty()) {
    bool migrated = false;
    try {
      const auto dir = service::store::locate_migrations_dir(options.migrations);
      service::store::apply_migrations(config.database.url, dir);
      migrated = true;
    } catch (const service::store::migration_error& e) {
      std::cerr << "gyrorts serve: migrations: " << e.what() << "\n";
      return 1;
    } catch (const std::exception& e) {
      // The database may be away at start: fixes go to the journal until it is back.
      std::cerr << "gyrorts serve: database not reachable at start (" << e.what()
                << "); journalling until it is\n";
    }
    if (migrated) {
      try {
        site_versions = app::sync_site(config.database.url, config, options.site_from_config);
        for (const auto& w : site_versions.warnings)
          std::cerr << "gyrorts serve: warning: " << w << "\n";
      } catch (const app::site_start_error& e) {
        std::cerr << "gyrorts serve: site: " << e.what() << "\n";
        return 2;
      } catch (const std::exception& e) {
        std::cerr << "gyrorts serve: warning: the site could not be written (" << e.what()
                  << "); serving the file's control points and targets\n";
      }
      try {
        const auto n =
            app::load_accepted_gyro_constants(config.database.url, config.site.id, gyro_constants);
        if (n > 0)
          std::clog << "gyrorts serve: " << n
                    << " instrument(s) use their latest accepted gyro calibration\n";
      } catch (const std::exception& e) {
        std::cerr << "gyrorts serve: warning: the accepted gyro calibrations could not be read ("
                  << e.what() << "); set-ups use gyro_constant_arcsec\n";
      }
    }
  }

  std::clog << "gyrorts serve: journal in " << config.database.journal_dir << "\n";
  service::store::writer_options wo;
  wo.db_url = config.database.url;
  wo.journal_dir = config.database.journal_dir;
  wo.srid = grid.epsg();
  wo.geographic_srid = grid.geographic_epsg();
  wo.geodetic = [model = service::site_model{grid, {}, 0.0, config.site.geoid_separation}](
                    const geo::grid_point& p) {
    return model.geodetic_of(p);
  };
  wo.batch_rows = config.database.batch_rows;
  wo.batch_interval = config.database.batch_interval;
  wo.queue_capacity = config.database.queue_capacity;
  service::store::fix_writer writer(wo);
  std::unique_ptr<service::store::query_client> queries;
  if (!config.database.url.empty())
    queries = std::make_unique<service::store::query_client>(config.database.url);

  service::fix_hub hub(service::hub_options{config.api.replay_memory, config.api.stream_queue,
                                            config.api.replay_memory_seconds});
  // With two threads or more the stations (instrument links, their jobs) get an I/O context and a
  // thread of their own, and the api (HTTP, the WebSocket fan-out) the others: a burst of stream
  // writes to many clients then never queues ahead of an instrument's reply, and neither context's
  // scheduler is contended by the other's work. With one thread both share it.
  const bool own_station_thread = options.threads >= 2;
  asio::io_context io(own_station_thread ? options.threads - 1 : 1);
  asio::io_context station_io(1);
  asio::io_context& stations_ctx = own_station_thread ? station_io : io;
  auto station_work = asio::make_work_guard(station_io);
  asio::thread_pool blocking(2);

  // The MQTT output gets the hub's frames (the stream's JSON text, made once) on the api's context:
  // the stations only append to its outbox.
  std::unique_ptr<service::mqtt::publisher> mqtt;
  if (config.mqtt) {
    try {
      mqtt = std::make_unique<service::mqtt::publisher>(io.get_executor(), mqtt_options_of(config));
    } catch (const std::exception& e) {
      std::cerr << "gyrorts serve: config error: /mqtt: " << e.what() << "\n";
      return 2;
    }
    std::clog << "gyrorts serve: MQTT to " << config.mqtt->url << ", topics "
              << mqtt->topics().site_filter() << std::endl;
  }

  // A target that two stations or more track gets one fused track of all their fixes.
  std::function<void(const service::station_event&)> on_event;
  std::function<std::string(const std::string&)> state_of;
  app::fusion_outputs fo;
  fo.hub = &hub;
  fo.on_fused = [&](const service::target_fix& t, const service::shared_frame& frame) {
    if (mqtt) mqtt->publish_target(frame);
    writer.submit(t);
  };
  fo.on_event = [&](const service::station_event& e) {
    on_event(e);
  };
  fo.state_of = [&](const std::string& station) {
    return state_of(station);
  };
  app::fusion_sink fusion(
      config.fusion.enabled ? config.shared_targets() : std::vector<std::string>{},
      config.fusion.params, service::site_model{grid, {}, 0.0, config.site.geoid_separation}, fo);
  if (fusion.active())
    std::clog << "gyrorts serve: fused tracks of " << config.shared_targets().size()
              << " target(s) seen by several stations" << std::endl;

  service::result_sinks sinks;
  sinks.on_fix = [&](const service::fix& f) {
    const auto frame = hub.publish(f);
    if (mqtt) mqtt->publish_fix(frame);
    writer.submit(f);
    fusion.on_fix(f);
  };
  on_event = [&](const service::station_event& e) {
    const auto frame = hub.publish(e);
    if (mqtt) mqtt->publish_event(e, frame);
    writer.submit(e);
    // One log line per state change and fault: what an operator reads when something is wrong.
    if (e.type != service::station_event::kind::command)
      std::clog << "gyrorts " << e.station << ": "
                << (e.type == service::station_event::kind::fault ? "fault in " + e.state
                    : e.type == service::station_event::kind::alert
                        ? "alert in " + e.state
                        : e.from_state + " -> " + e.state)
                << " (" << e.reason << ")\n";
  };
  sinks.on_event = on_event;
  sinks.on_setup = [&](const service::setup_record& s) {
    writer.submit(s);
  };
  sinks.last_seq = [&](std::string_view station) {
    return writer.max_seq(std::string(station));
  };
  sinks.last_setup_id = [&](std::string_view station) {
    return writer.max_setup_id(std::string(station));
  };
  // Where each station's last set-up left it (and its corridors' anchors): the database's last,
  // or the journal's and the queue's when newer (the database down, or behind).
  sinks.last_setup = [&](std::string_view station) -> std::optional<service::setup_record> {
    auto best = writer.pending_setup(std::string(station));
    if (queries) {
      try {
        if (auto stored = queries->last_setup(std::string(station));
            stored && (!best || stored->id > best->id ||
                       (stored->id == best->id &&
                        service::face_revision(*stored) > service::face_revision(*best))))
          best = std::move(stored);
      } catch (const std::exception& e) {
        std::clog << "gyrorts serve: " << station << ": last set-up not read from the database ("
                  << e.what() << "); the journal's is used\n";
      }
    }
    return best;
  };
  app::store_queries sq;
  if (!config.database.url.empty())
    app::wire_gyro_calibrations(sinks, sq, blocking.get_executor(), config.database.url,
                                config.site.id, gyro_constants);
  service::node_manager nodes(
      stations_ctx.get_executor(), config,
      [](asio::any_io_executor strand, const service::station_config& s) {
        return service::make_geocom_instrument(std::move(strand), s);
      },
      sinks);
  nodes.set_list_versions(site_versions.control_points_version, site_versions.targets_version);
  state_of = [&](const std::string& station) {
    const auto s = nodes.find(station);
    return s ? std::string(service::to_string(s->view().state)) : std::string();
  };

  sq.database_up = [&] {
    return writer.stats().db_up;
  };
  sq.queue_depth = [&] {
    const auto st = writer.stats();
    return st.queue_depth + st.journal_records;
  };
  sq.metrics = [&] {
    return service::store::metrics_text(writer.stats()) + fusion.metrics_text();
  };
  if (queries) {
    sq.tracks = [&](const api::track_query& q) {
      service::store::track_query sq2{q.target, q.station, q.from, q.to, q.limit};
      return queries->track(sq2);
    };
    sq.target_track = [&](const api::track_query& q) {
      service::store::track_query sq2{q.target, std::nullopt, q.from, q.to, q.limit};
      return queries->target_track(sq2);
    };
    sq.availability_inputs = [&](const api::availability_query& q) {
      return queries->availability_inputs(q.target, q.from, q.to);
    };
    sq.fixes_since = [&](std::string_view station, std::int64_t since, std::size_t limit) {
      return queries->fixes_since(std::string(station), since, limit);
    };
    sq.events = [&](std::string_view station, std::size_t limit) {
      return queries->events(std::string(station), limit);
    };
    sq.setups = [&](const std::optional<std::string>& station) {
      return queries->setups(station);
    };
    sq.store_control_points = [url = config.database.url](
                                  const service::store::list_version& v,
                                  const std::vector<service::store::control_point_row>& rows) {
      return service::store::store_list_version(url, v, rows);
    };
    sq.store_targets = [url = config.database.url](
                           const service::store::list_version& v,
                           const std::vector<service::store::target_row>& rows) {
      return service::store::store_list_version(url, v, rows);
    };
    sq.list_versions = [url = config.database.url, site = config.site.id](const std::string& kind) {
      return service::store::list_versions(url, site, kind);
    };
  }
  if (mqtt) {
    sq.mqtt = [&] {
      return mqtt->stats();
    };
  }
  app::service_backend backend(blocking.get_executor(), nodes, hub, sq);
  api::server server(io, server_config_of(config, listen), backend);
  try {
    server.start();
  } catch (const std::exception& e) {
    std::cerr << "gyrorts serve: cannot listen on " << config.api.listen << ": " << e.what()
              << "\n";
    return 1;
  }
  if (mqtt) mqtt->start();
  fusion.start(io.get_executor(), std::chrono::milliseconds(100));
  nodes.start();
  // The signals are caught before the line that says the service is up: a supervisor may stop it
  // as soon as it reads that line.
  asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int) {
    if (ec) return;
    std::cout << "gyrorts serve: shutting down" << std::endl;
    asio::co_spawn(
        io,
        [&]() -> asio::awaitable<void> {
          co_await server.shutdown();
          co_await nodes.shutdown();
          fusion.stop();
          if (mqtt) co_await mqtt->shutdown(std::chrono::seconds(3));
          hub.close();
          station_work.reset();
          station_io.stop();
          io.stop();
        },
        drivers::log_exception("gyrorts serve: shutdown"));
  });
  std::cout << "gyrorts serve: listening on http://" << server.local_endpoint() << " with "
            << config.stations.size() << " station(s)" << std::endl;

  std::vector<std::thread> threads;
  if (own_station_thread) threads.emplace_back([&] { station_io.run(); });
  for (int i = own_station_thread ? 2 : 1; i < options.threads; ++i)
    threads.emplace_back([&] { io.run(); });
  io.run();
  for (auto& t : threads) t.join();
  blocking.join();
  writer.stop();
  const auto st = writer.stats();
  std::cout << "gyrorts serve: stopped; " << st.rows_committed + st.rows_replayed
            << " fixes committed, " << st.journal_records << " in the journal" << std::endl;
  return 0;
}

}  // namespace gyrorts::cli
