// advances.cpp: advance and creep per set-up and per day.
#include "service/analysis/advances.hpp"

#include "service/hub/fix_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

namespace gyrorts::service {

std::vector<advance_row> advance_rows(const std::vector<setup_record>& setups,
                                      std::optional<clock::time_point> from,
                                      std::optional<clock::time_point> to) {
  std::vector<advance_row> out;
  for (const auto& s : setups) {
    if ((from && s.t < *from) || (to && s.t > *to)) continue;
    const auto figures = advance_of(s);
    if (!figures) continue;
    out.push_back({s.station, s.id, s.t, s.northing, s.easting, *figures});
  }
  std::sort(out.begin(), out.end(), [](const advance_row& a, const advance_row& b) {
    return a.station != b.station ? a.station < b.station : a.setup < b.setup;
  });
  return out;
}

std::vector<advance_day> advance_days(const std::vector<advance_row>& rows) {
  std::vector<advance_day> out;
  std::map<std::string, double> total;  // per station
  for (const auto& r : rows) {
    const std::string date = format_utc(r.t).substr(0, 10);
    if (out.empty() || out.back().station != r.station || out.back().date != date) {
      out.push_back({});
      out.back().station = r.station;
      out.back().date = date;
    }
    auto& d = out.back();
    ++d.setups;
    if (r.figures.moved) ++d.moves;
    d.advance += r.figures.advance;
    d.creep += r.figures.creep;
    d.sigma_advance = std::hypot(d.sigma_advance, r.figures.sigma_advance);
    d.sigma_creep = std::hypot(d.sigma_creep, r.figures.sigma_creep);
    d.total_advance = (total[r.station] += r.figures.advance);
    d.northing = r.northing;
    d.easting = r.easting;
  }
  return out;
}

nlohmann::json advances_to_json(const std::vector<advance_row>& rows,
                                const std::vector<advance_day>& days) {
  nlohmann::json setups = nlohmann::json::array();
  for (const auto& r : rows) {
    auto j = advance_to_json(r.figures);
    j["station"] = r.station;
    j["setup"] = r.setup;
    j["t"] = format_utc(r.t);
    j["northing"] = r.northing;
    j["easting"] = r.easting;
    setups.push_back(std::move(j));
  }
  nlohmann::json per_day = nlohmann::json::array();
  for (const auto& d : days)
    per_day.push_back({{"station", d.station},
                       {"date", d.date},
                       {"setups", d.setups},
                       {"moves", d.moves},
                       {"advance", d.advance},
                       {"creep", d.creep},
                       {"sigma_advance", d.sigma_advance},
                       {"sigma_creep", d.sigma_creep},
                       {"total_advance", d.total_advance},
                       {"northing", d.northing},
                       {"easting", d.easting}});
  return {{"setups", std::move(setups)}, {"days", std::move(per_day)}};
}

namespace {

std::string cells(const std::vector<std::string>& v, bool markdown) {
  std::string out = markdown ? "|" : "";
  for (const auto& c : v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, markdown ? " %s |" : "%-22s", c.c_str());
    out += buffer;
  }
  while (!markdown && !out.empty() && out.back() == ' ') out.pop_back();
  return out + "\n";
}

std::string mm(double m) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", m);
  return buffer;
}

std::string table(const std::vector<std::string>& head,
                  const std::vector<std::vector<std::string>>& body, bool markdown) {
  std::string out = cells(head, markdown);
  if (markdown) out += cells(std::vector<std::string>(head.size(), "---"), true);
  for (const auto& r : body) out += cells(r, markdown);
  return out;
}

}  // namespace

std::string format_advances(const std::vector<advance_row>& rows,
                            const std::vector<advance_day>& days, bool markdown) {
  std::vector<std::vector<std::string>> a, b;
  for (const auto& r : rows)
    a.push_back({r.station, format_utc(r.t), std::to_string(r.setup),
                 r.figures.moved ? "moved" : "-", mm(r.figures.advance),
                 mm(r.figures.sigma_advance), mm(r.figures.creep), mm(r.figures.sigma_creep)});
  for (const auto& d : days)
    b.push_back({d.station, d.date, std::to_string(d.setups), std::to_string(d.moves),
                 mm(d.advance), mm(d.sigma_advance), mm(d.creep), mm(d.total_advance)});
  return "Advance per set-up (m)\n\n" +
         table({"station", "t", "setup", "move", "advance", "sigma", "creep", "sigma"}, a,
               markdown) +
         "\nAdvance per day (m, UTC)\n\n" +
         table({"station", "date", "setups", "moves", "advance", "sigma", "creep", "total"}, b,
               markdown);
}

}  // namespace gyrorts::service
