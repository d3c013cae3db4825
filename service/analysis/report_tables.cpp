// report_tables.cpp: Tables 2-4 and the pass table as text or Markdown; paper-tables.csv reader.
#include "service/analysis/report_tables.hpp"

#include "service/hub/fix_json.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gyrorts::service {

namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double number(const std::string& text, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw std::runtime_error(where + ": not a number: " + text);
  return v;
}

const paper_row* paper_of(std::span<const paper_row> paper, const std::string& target) {
  for (const auto& p : paper)
    if (p.target == target) return &p;
  return nullptr;
}

}  // namespace

std::optional<report_format> report_format_from(std::string_view name) {
  if (name == "json") return report_format::json;
  if (name == "table") return report_format::table;
  if (name == "markdown") return report_format::markdown;
  return std::nullopt;
}

std::vector<paper_row> read_paper_tables(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<paper_row> rows;
  std::string line;
  bool header = true;
  for (int number_of_line = 1; std::getline(in, line); ++number_of_line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    const std::string where = path + ":" + std::to_string(number_of_line);
    const auto c = split_csv(line);
    if (c.size() != 11) throw std::runtime_error(where + ": expected 11 columns");
    rows.push_back({c[0], number(c[1], where), number(c[2], where), number(c[3], where),
                    number(c[4], where), number(c[5], where), number(c[6], where),
                    number(c[7], where), number(c[8], where), number(c[9], where),
                    number(c[10], where)});
  }
  return rows;
}

std::string render_table(const std::vector<std::vector<std::string>>& rows, report_format format) {
  if (rows.empty()) return {};
  std::size_t columns = 0;
  for (const auto& r : rows) columns = std::max(columns, r.size());
  std::ostringstream out;
  if (format == report_format::markdown) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      out << "|";
      for (std::size_t c = 0; c < columns; ++c)
        out << " " << (c < rows[i].size() ? rows[i][c] : "") << " |";
      out << "\n";
      if (i == 0) {
        out << "|";
        for (std::size_t c = 0; c < columns; ++c) out << (c == 0 ? " --- |" : " ---: |");
        out << "\n";
      }
    }
    return out.str();
  }
  std::vector<std::size_t> width(columns, 0);
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::string line;
    for (std::size_t c = 0; c < columns; ++c) {
      const std::string cell = c < rows[i].size() ? rows[i][c] : "";
      const std::string pad(width[c] - cell.size(), ' ');
      if (c > 0) line += "  ";
      line += c == 0 ? cell + pad : pad + cell;
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
    if (i == 0) {
      std::size_t total = 0;
      for (const auto w : width) total += w;
      out << std::string(total + 2 * (columns - 1), '-') << "\n";
    }
  }
  return out.str();
}

std::string format_tables(std::span<const track_analysis> rows, report_format format,
                          std::span<const paper_row> paper) {
  const bool md = format == report_format::markdown;
  std::vector<std::vector<std::string>> t2{{"Target", "n", "Distance from control point (m)",
                                            "RMSE east (cm)", "RMSE north (cm)", "RMSE height (cm)",
                                            "RMSE 3D (cm)", "Relative RMSE (1e-4)"}};
  std::vector<std::vector<std::string>> t3{{"Target", "E (m)", "F (m)", "phi (rad)"}};
  std::vector<std::vector<std::string>> t4{
      {"Target", "E (m)", "Distance from control point (m)", "Gyro error (arcsec)"}};
  for (const auto& a : rows) {
    t2.push_back({a.target, std::to_string(a.n), fixed(a.distance_from_control_point, 3),
                  fixed(100.0 * a.rmse_east, 4), fixed(100.0 * a.rmse_north, 4),
                  fixed(100.0 * a.rmse_height, 4), fixed(100.0 * a.rmse_3d, 4),
                  fixed(1e4 * a.relative_rmse, 4)});
    t3.push_back(
        {a.target, fixed(a.ellipse_major, 5), fixed(a.ellipse_minor, 7), fixed(a.ellipse_phi, 5)});
    t4.push_back({a.target, fixed(a.ellipse_major, 5), fixed(a.distance_from_control_point, 3),
                  fixed(a.gyro_error_arcsec, 4)});
    if (const auto* p = paper_of(paper, a.target)) {
      const std::string id = a.target + " (paper)";
      t2.push_back({id, "~1500", fixed(p->distance_m, 3), fixed(p->rmse_east_cm, 4),
                    fixed(p->rmse_north_cm, 4), fixed(p->rmse_height_cm, 4),
                    fixed(p->rmse_3d_cm, 4), fixed(p->relative_rmse_1e4, 4)});
      t3.push_back(
          {id, fixed(p->ellipse_major_m, 5), fixed(p->ellipse_minor_m, 7), fixed(p->phi_rad, 5)});
      t4.push_back({id, fixed(p->ellipse_major_m, 5), fixed(p->distance_m, 3),
                    fixed(p->gyro_error_arcsec, 4)});
    }
  }
  const auto heading = [md](const char* text) {
    return md ? std::string("**") + text + "**\n\n" : std::string(text) + "\n";
  };
  std::string out;
  out += heading("Table 2: distances from the control point and RMSEs (Eq. 21, 22)");
  out += render_table(t2, format) + "\n";
  out += heading("Table 3: error ellipses of the horizontal coordinates (Eq. 23, 24)");
  out += render_table(t3, format) + "\n";
  out += heading("Table 4: gyro error estimate atan(E / distance)");
  out += render_table(t4, format);
  return out;
}

std::string format_passes(std::string_view target, std::span<const shearer_pass> passes,
                          report_format format) {
  std::vector<std::vector<std::string>> t{{"Pass", "Start", "End", "Duration (s)", "Direction",
                                           "Length (m)", "Mean speed (m/s)", "Line azimuth (deg)",
                                           "Max deviation (mm)", "RMS deviation (mm)"}};
  for (const auto& p : passes) {
    t.push_back({std::to_string(p.index), format_utc(p.start), format_utc(p.end),
                 fixed(p.duration_s, 1), p.direction > 0 ? "+" : "-", fixed(p.length, 2),
                 fixed(p.mean_speed, 3), fixed(p.line.azimuth * 57.29577951308232, 3),
                 fixed(1000.0 * p.max_deviation, 1), fixed(1000.0 * p.rms_deviation, 1)});
  }
  const std::string title = "Passes of " + std::string(target) +
                            " (straightness: deviation from the pass's best-fit line per metre "
                            "of face)";
  std::string out = format == report_format::markdown ? "**" + title + "**\n\n" : title + "\n";
  if (passes.empty()) return out + "no passes\n";
  return out + render_table(t, format);
}

}  // namespace gyrorts::service
