// advances.hpp: the face's advance per set-up and per day, from the stored set-ups.
#pragma once

#include "service/fix.hpp"
#include "service/setup_record.hpp"
#include "service/station/face.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gyrorts::service {

// One set-up with its displacement from the station's previous set-up.
struct advance_row {
  std::string station;
  std::int64_t setup = 0;
  clock::time_point t;
  double northing = 0.0, easting = 0.0;  // the station at this set-up
  advance_figures figures;
};

// One UTC day of one station: the sums of its set-ups' advance and creep, their sigmas (root sum
// of squares), and the station where the day's last set-up found it.
struct advance_day {
  std::string station;
  std::string date;  // YYYY-MM-DD, UTC
  std::size_t setups = 0, moves = 0;
  double advance = 0.0, creep = 0.0, sigma_advance = 0.0, sigma_creep = 0.0;
  double total_advance = 0.0;  // since the first set-up in the range, at the day's end
  double northing = 0.0, easting = 0.0;
};

// The set-ups with a displacement and from <= t <= to, oldest first.
std::vector<advance_row> advance_rows(const std::vector<setup_record>& setups,
                                      std::optional<clock::time_point> from = std::nullopt,
                                      std::optional<clock::time_point> to = std::nullopt);
std::vector<advance_day> advance_days(const std::vector<advance_row>& rows);
// {"setups": [...], "days": [...]} (the body of GET /api/v1/advances).
nlohmann::json advances_to_json(const std::vector<advance_row>& rows,
                                const std::vector<advance_day>& days);
// The two tables as text: aligned columns, or Markdown.
std::string format_advances(const std::vector<advance_row>& rows,
                            const std::vector<advance_day>& days, bool markdown);

}  // namespace gyrorts::service
