// report_command.cpp: `gyrorts report`: the paper's Tables 2-4, passes and SVG plots of stored
// tracks.
#include "app/cli/command.hpp"
#include "drivers/cli/options.hpp"
#include "service/analysis/advances.hpp"
#include "service/analysis/availability_report.hpp"
#include "service/analysis/passes.hpp"
#include "service/analysis/report_plots.hpp"
#include "service/analysis/report_tables.hpp"
#include "service/analysis/track_analysis.hpp"
#include "service/config/config.hpp"
#include "service/hub/fix_json.hpp"
#include "service/station/station.hpp"
#include "service/store/queries.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gyrorts::cli {

namespace {

constexpr const char* usage_text =
    "usage: gyrorts report [--db URL] --target ID --truth N,E,H [options]\n"
    "       gyrorts report [--db URL] --truth-file FILE [--target ID]... [options]\n"
    "       gyrorts report [--db URL] --target ID --passes [options]\n"
    "       gyrorts report [--db URL] --advances [--station ID] [--from T] [--to T] [options]\n"
    "       gyrorts report [--db URL] --availability --target ID [--from T] [--to T] [options]\n"
    "  --control-point N,E,H|ID  the control point distances refer to (an ID needs --config)\n"
    "  --config FILE             service config: the measuring station's first control point,\n"
    "                            the targets' corridors (the face direction for --passes)\n"
    "  --from T, --to T          ISO 8601 bounds on the measurement epoch (inclusive)\n"
    "  --format json|table|markdown (default json)   --paper FILE  paper-tables.csv beside\n"
    "  --svg DIR                 write errors.svg, scatter.svg and plan.svg there\n"
    "  --passes                  split the tracks into passes; --min-pass-length M (default 10)\n"
    "  --advances                the face advance per set-up and per day (of --station ID)\n"
    "  --availability            the time a fix with sigma_h <= --sigma-h M (0.01) was there, per\n"
    "                            station and fused; fixes --max-interval S (0.5) apart or less\n"
    "  --pretty                  indent the JSON (--format json prints one compact document)\n"
    "  -h, --help                this text     --version  the version and git commit\n"
    "  Exit: 0 done, 1 failed (no fixes in the range, the database), 2 bad usage or input.\n";

// Bad usage of the command line (the usage line follows the message).
using usage_error = cli::usage_error;

// Bad input beyond the command line (files, the config): the message only.
struct input_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct options {
  std::string db;
  std::vector<std::string> targets;
  std::optional<geo::grid_point> truth;
  std::string truth_file;
  std::string control_point;  // N,E,H or an id
  std::string config_path;
  std::optional<service::clock::time_point> from, to;
  service::report_format format = service::report_format::json;
  std::string paper_path;
  std::string svg_dir;
  bool passes = false;
  bool advances = false;
  bool availability = false;
  service::availability_options availability_options;
  std::string station;
  double min_pass_length = 10.0;
  bool pretty = false;
  bool help = false;
};

std::optional<geo::grid_point> parse_point(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    char* end = nullptr;
    const double x = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0' || !std::isfinite(x)) return std::nullopt;
    v.push_back(x);
  }
  if (v.size() != 3 || text.back() == ',') return std::nullopt;
  return geo::grid_point{v[0], v[1], v[2]};
}

options parse_args(std::span<char* const> args) {
  static constexpr std::array<cli::option, 19> known{{
      {"--db", "URL"},
      {"--target", "ID", true},
      {"--truth", "N,E,H"},
      {"--truth-file", "FILE"},
      {"--control-point", "N,E,H|ID"},
      {"--config", "FILE"},
      {"--from", "T"},
      {"--to", "T"},
      {"--format", "json|table|markdown"},
      {"--paper", "FILE"},
      {"--svg", "DIR"},
      {"--passes", ""},
      {"--min-pass-length", "M"},
      {"--pretty", ""},
      {"--advances", ""},
      {"--station", "ID"},
      {"--availability", ""},
      {"--sigma-h", "M"},
      {"--max-interval", "S"},
  }};
  options o;
  const auto parsed = cli::parse(args, known);
  o.help = parsed.help || parsed.version;
  if (o.help) return o;
  if (const char* env = std::getenv("GYRORTS_DB_URL"); env && *env) o.db = env;
  for (const auto& value : parsed.values) {
    const std::string& a = value.first;  // named, not bound: a lambda below captures it
    const std::string& v = value.second;
    const auto time = [&](const std::string& text) {
      const auto t = service::parse_utc(text);
      if (!t) throw usage_error("option '" + a + "': not an ISO 8601 time: '" + text + "'");
      return *t;
    };
    if (a == "--db") {
      o.db = v;
    } else if (a == "--target") {
      o.targets.push_back(v);
      if (o.targets.back().empty()) throw usage_error("option '--target' needs an id");
    } else if (a == "--truth") {
      o.truth = parse_point(v);
      if (!o.truth)
        throw usage_error("option '--truth': expected N,E,H (three numbers), got '" + v + "'");
    } else if (a == "--truth-file") {
      o.truth_file = v;
    } else if (a == "--control-point") {
      o.control_point = v;
    } else if (a == "--config") {
      o.config_path = v;
    } else if (a == "--from") {
      o.from = time(v);
    } else if (a == "--to") {
      o.to = time(v);
    } else if (a == "--format") {
      const auto parsed_format = service::report_format_from(v);
      if (!parsed_format)
        throw usage_error("option '--format': expected json, table or markdown, got '" + v + "'");
      o.format = *parsed_format;
    } else if (a == "--paper") {
      o.paper_path = v;
    } else if (a == "--svg") {
      o.svg_dir = v;
    } else if (a == "--passes") {
      o.passes = true;
    } else if (a == "--advances") {
      o.advances = true;
    } else if (a == "--availability") {
      o.availability = true;
    } else if (a == "--sigma-h") {
      o.availability_options.sigma_h_max = cli::to_double(a, v);
      if (!(o.availability_options.sigma_h_max > 0.0))
        throw usage_error("option '--sigma-h': must be a positive number of metres");
    } else if (a == "--max-interval") {
      const double s = cli::to_double(a, v);
      if (!(s > 0.0) || s > 86400.0)
        throw usage_error("option '--max-interval': must be a positive number of seconds");
      o.availability_options.max_interval =
          std::chrono::microseconds(static_cast<std::int64_t>(std::llround(s * 1e6)));
    } else if (a == "--station") {
      o.station = v;
      if (o.station.empty()) throw usage_error("option '--station' needs an id");
    } else if (a == "--pretty") {
      o.pretty = true;
    } else if (a == "--min-pass-length") {
      o.min_pass_length = cli::to_double(a, v);
      if (!(o.min_pass_length > 0.0))
        throw usage_error("option '--min-pass-length': must be a positive number of metres");
    }
  }
  if (o.db.empty()) throw usage_error("no database: give --db URL or set GYRORTS_DB_URL");
  if (o.from && o.to && *o.from > *o.to) throw usage_error("--from is after --to");
  if (o.advances) {
    if (o.truth || !o.truth_file.empty() || o.passes || !o.targets.empty())
      throw usage_error("--advances takes no --target, --truth, --truth-file or --passes");
    return o;
  }
  if (!o.station.empty()) throw usage_error("--station goes with --advances");
  if (o.availability) {
    if (o.truth || !o.truth_file.empty() || o.passes)
      throw usage_error("--availability takes no --truth, --truth-file or --passes");
    if (o.targets.empty()) throw usage_error("--target ID is required");
    return o;
  }
  if (o.truth && !o.truth_file.empty()) throw usage_error("give --truth or --truth-file, not both");
  if (o.truth && o.targets.size() != 1) throw usage_error("--truth needs exactly one --target");
  if (o.truth_file.empty() && o.targets.empty()) throw usage_error("--target ID is required");
  if (!o.truth && o.truth_file.empty() && !o.passes)
    throw usage_error("give --truth N,E,H, --truth-file FILE or --passes");
  return o;
}

// CSV lines "ID,N,E,H" (a header and '#' lines are skipped), or the simulator's GET /truth JSON
// ({"targets": [{"id","northing","easting","height"}]}); in the file's order.
std::vector<std::pair<std::string, geo::grid_point>> read_truth_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw input_error("cannot read the truth file " + path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  std::vector<std::pair<std::string, geo::grid_point>> out;
  const auto first = content.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && content[first] == '{') {
    try {
      const auto doc = nlohmann::json::parse(content);
      for (const auto& t : doc.at("targets"))
        out.emplace_back(
            t.at("id").get<std::string>(),
            geo::grid_point{t.at("northing").get<double>(), t.at("easting").get<double>(),
                            t.at("height").get<double>()});
    } catch (const nlohmann::json::exception& e) {
      throw input_error(path + ": not a truth document: " + e.what());
    }
  } else {
    std::stringstream lines(content);
    std::string line;
    for (int n = 1; std::getline(lines, line); ++n) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line.front() == '#') continue;
      const auto comma = line.find(',');
      const auto point =
          comma == std::string::npos ? std::nullopt : parse_point(line.substr(comma + 1));
      if (!point) {
        if (out.empty() && n == 1) continue;  // a header
        throw input_error(path + ":" + std::to_string(n) + ": expected ID,N,E,H");
      }
      out.emplace_back(line.substr(0, comma), *point);
    }
  }
  if (out.empty()) throw input_error(path + ": no targets");
  return out;
}

// The control point of a target: given, named, or the measuring station's first one; labelled by
// its id when it has one.
std::optional<service::plan_marker> control_point_of(const options& o,
                                                     const service::service_config* config,
                                                     const std::vector<service::fix>& fixes) {
  const auto marker = [](const service::control_point_config& cp) {
    return service::plan_marker{cp.id, {cp.northing, cp.easting, cp.height}};
  };
  if (!o.control_point.empty()) {
    if (const auto p = parse_point(o.control_point))
      return service::plan_marker{"control point", *p};
    if (!config) throw input_error("--control-point " + o.control_point + " needs --config FILE");
    const auto* cp = config->find_control_point(o.control_point);
    if (!cp) throw input_error("unknown control point " + o.control_point + " in " + o.config_path);
    return marker(*cp);
  }
  if (!config || fixes.empty()) return std::nullopt;
  for (const auto& s : config->stations)
    if (s.id == fixes.front().station && !s.control_points.empty())
      if (const auto* cp = config->find_control_point(s.control_points.front())) return marker(*cp);
  return std::nullopt;
}

// The face's direction from the target's configured corridor (from -> to), if it has a length.
std::optional<service::line_2d> face_of(const service::service_config* config,
                                        const std::string& target) {
  if (!config) return std::nullopt;
  const auto* tc = config->find_target(target);
  if (!tc) return std::nullopt;
  const auto& r = tc->region;
  const double dn = r.to_northing - r.from_northing, de = r.to_easting - r.from_easting;
  if (std::hypot(dn, de) == 0.0) return std::nullopt;
  return service::line_2d{r.from_northing, r.from_easting, std::atan2(de, dn)};
}

nlohmann::json point_json(const geo::grid_point& p) {
  return {{"northing", p.northing}, {"easting", p.easting}, {"height", p.height}};
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// --advances: the stored set-ups' advance and creep, per set-up and per day.
int run_advances(const options& o) {
  service::store::query_client db(o.db);
  const auto setups =
      db.setups(o.station.empty() ? std::nullopt : std::optional<std::string>(o.station));
  const auto rows = service::advance_rows(setups, o.from, o.to);
  if (rows.empty()) {
    std::cerr << "gyrorts report: no set-up with an advance in the range\n";
    return 1;
  }
  const auto days = service::advance_days(rows);
  if (o.format == service::report_format::json) {
    const auto out = service::advances_to_json(rows, days);
    std::cout << (o.pretty ? out.dump(2) : out.dump()) << "\n";
  } else {
    std::cout << service::format_advances(rows, days, o.format == service::report_format::markdown);
  }
  return 0;
}

// --availability: per target, the time a qualifying fix was there, per station and fused.
int run_availability(const options& o) {
  service::store::query_client db(o.db);
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& id : o.targets) {
    const auto report = service::availability_report(id, db.availability_inputs(id, o.from, o.to),
                                                     o.from, o.to, o.availability_options);
    if (!report) {
      std::cerr << "gyrorts report: no fixes of target " << id << " in the range\n";
      return 1;
    }
    objects.push_back(*report);
  }
  if (o.format == service::report_format::json) {
    const nlohmann::json out =
        o.targets.size() == 1 ? objects.front() : nlohmann::json{{"targets", objects}};
    std::cout << (o.pretty ? out.dump(2) : out.dump()) << "\n";
  } else {
    for (std::size_t k = 0; k < objects.size(); ++k)
      std::cout << (k ? "\n" : "") << service::format_availability(objects[k], o.format);
  }
  return 0;
}

int run(const options& o) {
  if (o.advances) return run_advances(o);
  if (o.availability) return run_availability(o);
  std::optional<service::service_config> config;
  if (!o.config_path.empty()) {
    try {
      config = service::load_config(o.config_path);
    } catch (const service::config_error& e) {
      throw input_error(o.config_path + ": " + e.what());
    }
  }
  if (o.truth && o.control_point.empty() && !config)
    throw input_error("the relative RMSE needs --control-point N,E,H or --config FILE");
  std::vector<std::pair<std::string, std::optional<geo::grid_point>>> wanted;
  if (o.truth) {
    wanted.emplace_back(o.targets.front(), *o.truth);
  } else if (!o.truth_file.empty()) {
    if (o.control_point.empty() && !config)
      throw input_error("the relative RMSE needs --control-point N,E,H or --config FILE");
    const auto truths = read_truth_file(o.truth_file);
    if (o.targets.empty())
      for (const auto& [id, p] : truths) wanted.emplace_back(id, p);
    for (const auto& id : o.targets) {
      const auto it =
          std::find_if(truths.begin(), truths.end(), [&](const auto& t) { return t.first == id; });
      if (it == truths.end())
        throw input_error("no truth for target " + id + " in " + o.truth_file);
      wanted.emplace_back(id, it->second);
    }
  } else {
    for (const auto& id : o.targets) wanted.emplace_back(id, std::nullopt);
  }
  std::vector<service::paper_row> paper;
  if (!o.paper_path.empty()) {
    try {
      paper = service::read_paper_tables(o.paper_path);
    } catch (const std::runtime_error& e) {
      throw input_error(e.what());
    }
  }

  // With the config, fixes stored before the geodetic columns existed get theirs here too.
  std::optional<service::site_model> site;
  if (config) {
    try {
      site = service::site_model{
          geo::crs::of_site(config->site.crs, config->site.lat_deg, config->site.lon_deg),
          {},
          0.0,
          config->site.geoid_separation};
    } catch (const std::invalid_argument& e) {
      throw input_error(o.config_path + ": /site/crs: " + e.what());
    }
  }
  service::store::query_client db(o.db);
  std::vector<service::target_track> tracks;
  for (const auto& [id, truth] : wanted) {
    auto fixes = db.analysis_fixes(id, o.from, o.to);
    if (fixes.empty()) {
      std::cerr << "gyrorts report: no fixes of target " << id << " in the range\n";
      return 1;
    }
    if (site)
      for (auto& f : fixes)
        if (std::isnan(f.geodetic.latitude)) f.geodetic = site->geodetic_of(f.position);
    tracks.push_back({id, std::move(fixes), truth, face_of(config ? &*config : nullptr, id)});
  }

  std::vector<service::track_analysis> analyses;
  std::vector<service::plan_marker> markers;
  nlohmann::json objects = nlohmann::json::array();
  std::map<std::string, std::vector<service::shearer_pass>> passes;
  for (const auto& t : tracks) {
    nlohmann::json obj{{"target", t.target}, {"n", t.fixes.size()}};
    // The track's ends as the stream gives them (grid and geodetic coordinates, sigmas).
    const auto ends = [&t](nlohmann::json& j) {
      j["first_fix"] = service::fix_to_json(t.fixes.front());
      j["last_fix"] = service::fix_to_json(t.fixes.back());
    };
    ends(obj);
    if (t.truth) {
      const auto cp = control_point_of(o, config ? &*config : nullptr, t.fixes);
      if (!cp) throw input_error("no control point for " + t.target + ": give --control-point");
      std::vector<geo::grid_point> positions;
      for (const auto& f : t.fixes) positions.push_back(f.position);
      analyses.push_back(service::analyse_track(t.target, positions, *t.truth, cp->position));
      obj = service::to_json(analyses.back());
      ends(obj);
      obj["truth"] = point_json(*t.truth);
      obj["control_point"] = point_json(cp->position);
      if (std::none_of(markers.begin(), markers.end(),
                       [&](const auto& m) { return m.label == cp->label; }))
        markers.push_back(*cp);
    }
    if (o.passes) {
      service::pass_options po;
      po.min_length = o.min_pass_length;
      po.face = t.face;
      auto& list = passes[t.target] = service::split_passes(t.fixes, po);
      obj["passes"] = nlohmann::json::array();
      for (const auto& p : list) obj["passes"].push_back(service::to_json(p));
    }
    objects.push_back(std::move(obj));
  }

  if (o.format == service::report_format::json) {
    const bool single = o.targets.size() == 1;
    const nlohmann::json out = single ? objects.front() : nlohmann::json{{"targets", objects}};
    std::cout << (o.pretty ? out.dump(2) : out.dump()) << "\n";
  } else {
    if (!analyses.empty()) std::cout << service::format_tables(analyses, o.format, paper);
    for (const auto& [id, list] : passes)
      std::cout << "\n" << service::format_passes(id, list, o.format);
  }

  if (!o.svg_dir.empty()) {
    service::pass_options po;
    po.min_length = o.min_pass_length;
    std::filesystem::create_directories(o.svg_dir);
    for (const auto kind :
         {service::plot_kind::errors, service::plot_kind::scatter, service::plot_kind::plan}) {
      const auto path =
          std::filesystem::path(o.svg_dir) / (std::string(service::to_string(kind)) + ".svg");
      write_file(path, service::render_plot(kind, tracks, markers, o.passes ? &po : nullptr));
      std::cerr << "gyrorts report: wrote " << path.string() << "\n";
    }
  }
  return 0;
}

// Messages (libpq's among them) on one line.
std::string one_line(std::string text) {
  for (auto& c : text)
    if (c == '\n' || c == '\t' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  std::string out;
  for (const char c : text)
    if (c != ' ' || out.empty() || out.back() != ' ') out += c;
  return out;
}

}  // namespace

int report_command(std::span<char* const> args) {
  options o;
  try {
    o = parse_args(args);
  } catch (const usage_error& e) {
    return cli::report_usage_error(std::cerr, "gyrorts report", one_line(e.what()),
                                   cli::first_line(usage_text));
  }
  if (o.help) {
    std::cout << usage_text;
    return 0;
  }
  try {
    return run(o);
  } catch (const input_error& e) {
    std::cerr << "gyrorts report: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const service::store::db_unavailable& e) {
    std::cerr << "gyrorts report: database: " << one_line(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "gyrorts report: " << one_line(e.what()) << "\n";
    return 1;
  }
}

}  // namespace gyrorts::cli
