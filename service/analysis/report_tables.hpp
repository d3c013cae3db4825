// report_tables.hpp: the paper's Tables 2-4 and the pass table as plain text or Markdown, and the
// paper's printed values (tests/data/paper-tables.csv) to show beside them.
#pragma once

#include "service/analysis/passes.hpp"
#include "service/analysis/track_analysis.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gyrorts::service {

enum class report_format { json, table, markdown };
// "json", "table", "markdown"; nullopt otherwise.
std::optional<report_format> report_format_from(std::string_view name);

// One row of paper-tables.csv, in its units (cm for the RMSEs, 1e-4 for the relative RMSE).
struct paper_row {
  std::string target;
  double distance_m = 0.0;
  double rmse_east_cm = 0.0, rmse_north_cm = 0.0, rmse_height_cm = 0.0, rmse_3d_cm = 0.0;
  double relative_rmse_1e4 = 0.0;
  double ellipse_major_m = 0.0, ellipse_minor_m = 0.0, phi_rad = 0.0;
  double gyro_error_arcsec = 0.0;
};

// Reads paper-tables.csv (a header row, '#' comment lines). Throws std::runtime_error naming the
// file and line on a bad row or an unreadable file.
std::vector<paper_row> read_paper_tables(const std::string& path);

// Table 2 (RMSE per axis, 3D, relative), Table 3 (ellipse E, F, phi) and Table 4 (gyro error
// estimate) of the analyses, in the paper's units. With `paper`, each target that the paper has
// gets the paper's row beneath its own, marked "(paper)". `format` is table or markdown.
std::string format_tables(std::span<const track_analysis> rows, report_format format,
                          std::span<const paper_row> paper = {});

// One row per pass: start, end, duration, direction, length, mean speed, line azimuth, max and RMS
// deviation per metre of face (mm).
std::string format_passes(std::string_view target, std::span<const shearer_pass> passes,
                          report_format format);

// A table of strings as Markdown (`| a | b |`) or as aligned plain text; the first row is the
// header. Columns after the first are right-aligned in plain text.
std::string render_table(const std::vector<std::vector<std::string>>& rows, report_format format);

}  // namespace gyrorts::service
