// passes.cpp: TLS line, reversal detection with a minimum length, per-metre straightness profile.
#include "service/analysis/passes.hpp"

#include "service/hub/fix_json.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

namespace gyrorts::service {

line_2d fit_line_tls(std::span<const geo::grid_point> points) {
  if (points.size() < 2) throw std::invalid_argument("a line needs at least two points");
  double n0 = 0.0, e0 = 0.0;
  for (const auto& p : points) {
    n0 += p.northing;
    e0 += p.easting;
  }
  n0 /= static_cast<double>(points.size());
  e0 /= static_cast<double>(points.size());
  double snn = 0.0, see = 0.0, sne = 0.0;
  for (const auto& p : points) {
    const double dn = p.northing - n0, de = p.easting - e0;
    snn += dn * dn;
    see += de * de;
    sne += dn * de;
  }
  if (snn + see == 0.0) throw std::invalid_argument("a line needs two distinct points");
  // The principal axis of the scatter, measured from north towards east (as phi of docs/method.md,
  // Eq. 24).
  double azimuth = 0.5 * std::atan2(2.0 * sne, snn - see);
  if (azimuth < 0.0) azimuth += std::numbers::pi;
  if (azimuth >= std::numbers::pi) azimuth -= std::numbers::pi;
  return {n0, e0, azimuth};
}

double offset_from(const line_2d& line, const geo::grid_point& p) {
  return -(p.northing - line.northing) * std::sin(line.azimuth) +
         (p.easting - line.easting) * std::cos(line.azimuth);
}

double chainage_on(const line_2d& line, const geo::grid_point& p) {
  return (p.northing - line.northing) * std::cos(line.azimuth) +
         (p.easting - line.easting) * std::sin(line.azimuth);
}

namespace {

bool usable(const fix& f, std::uint32_t skip) {
  return (f.quality & skip) == 0 && std::isfinite(f.position.northing) &&
         std::isfinite(f.position.easting) && std::isfinite(f.position.height);
}

// Indices (into `s`) of the turning points: the extremes between which the along-face position
// moved at least `threshold` one way (a zigzag filter). Empty when it never did.
std::vector<std::size_t> turning_points(const std::vector<double>& s, double threshold) {
  std::vector<std::size_t> tp;
  if (s.empty()) return tp;
  std::size_t hi = 0, lo = 0, ext = 0;
  int dir = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (dir == 0) {
      if (s[i] > s[hi]) hi = i;
      if (s[i] < s[lo]) lo = i;
      if (s[hi] - s[lo] >= threshold) {
        // Whichever extreme came first is where the first pass starts.
        dir = hi > lo ? 1 : -1;
        tp.push_back(dir > 0 ? lo : hi);
        ext = dir > 0 ? hi : lo;
      }
      continue;
    }
    if ((dir > 0 && s[i] > s[ext]) || (dir < 0 && s[i] < s[ext])) {
      ext = i;
    } else if (std::abs(s[ext] - s[i]) >= threshold) {
      tp.push_back(ext);
      dir = -dir;
      ext = i;
    }
  }
  if (dir != 0) tp.push_back(ext);
  return tp;
}

void fit_straightness(shearer_pass& pass, const std::vector<geo::grid_point>& pts,
                      const line_2d& face, const pass_options& o) {
  // First a line through the fixes, to bin them per metre along it; then the line through the
  // per-metre means (so that a stop does not weigh more than a metre of face), and their offsets.
  const line_2d rough = fit_line_tls(pts);
  std::map<long long, std::pair<geo::grid_point, std::size_t>> bins;
  for (const auto& p : pts) {
    const auto key = static_cast<long long>(std::floor(chainage_on(rough, p) / o.bin_length));
    auto& [sum, count] = bins[key];
    sum.northing += p.northing;
    sum.easting += p.easting;
    ++count;
  }
  std::vector<geo::grid_point> means;
  std::vector<std::size_t> counts;
  for (const auto& [key, bin] : bins) {
    const auto n = static_cast<double>(bin.second);
    means.push_back({bin.first.northing / n, bin.first.easting / n, 0.0});
    counts.push_back(bin.second);
  }
  line_2d line = means.size() >= 2 ? fit_line_tls(means) : rough;
  // Head the line in the direction of travel.
  const geo::grid_point a = pass.start_position, b = pass.end_position;
  const double heading_n = b.northing - a.northing, heading_e = b.easting - a.easting;
  if (heading_n * std::cos(line.azimuth) + heading_e * std::sin(line.azimuth) < 0.0)
    line.azimuth += std::numbers::pi;
  pass.line = line;
  double sum_sq = 0.0;
  pass.max_deviation = 0.0;
  for (std::size_t i = 0; i < means.size(); ++i) {
    const double off = offset_from(line, means[i]);
    pass.profile.push_back({chainage_on(face, means[i]), off, counts[i]});
    pass.max_deviation = std::max(pass.max_deviation, std::abs(off));
    sum_sq += off * off;
  }
  // Profiles in increasing chainage, whichever way the shearer went.
  std::sort(pass.profile.begin(), pass.profile.end(),
            [](const auto& x, const auto& y) { return x.chainage < y.chainage; });
  pass.rms_deviation = std::sqrt(sum_sq / static_cast<double>(means.size()));
}

}  // namespace

std::vector<shearer_pass> split_passes(std::span<const fix> track, const pass_options& o) {
  if (!(o.min_length > 0.0)) throw std::invalid_argument("min_length must be positive");
  if (!(o.bin_length > 0.0)) throw std::invalid_argument("bin_length must be positive");
  for (std::size_t i = 1; i < track.size(); ++i)
    if (track[i].measured_at < track[i - 1].measured_at)
      throw std::invalid_argument("the track must be oldest first");
  std::vector<std::size_t> used;
  std::vector<geo::grid_point> positions;
  for (std::size_t i = 0; i < track.size(); ++i) {
    if (!usable(track[i], o.skip_quality)) continue;
    used.push_back(i);
    positions.push_back(track[i].position);
  }
  std::vector<shearer_pass> out;
  if (positions.size() < 2) return out;
  line_2d face;
  if (o.face) {
    face = *o.face;
  } else {
    try {
      face = fit_line_tls(positions);
    } catch (const std::invalid_argument&) {
      return out;  // a static target: no passes
    }
  }
  std::vector<double> s;
  s.reserve(positions.size());
  for (const auto& p : positions) s.push_back(chainage_on(face, p));
  const auto tp = turning_points(s, o.min_length);
  for (std::size_t k = 0; k + 1 < tp.size(); ++k) {
    const std::size_t a = tp[k], b = tp[k + 1];
    if (std::abs(s[b] - s[a]) < o.min_length) continue;  // the partial pass at the end
    shearer_pass p;
    p.index = out.size();
    p.first = used[a];
    p.last = used[b];
    p.n = b - a + 1;
    p.start = track[p.first].measured_at;
    p.end = track[p.last].measured_at;
    p.duration_s = std::chrono::duration<double>(p.end - p.start).count();
    p.start_position = positions[a];
    p.end_position = positions[b];
    p.start_geodetic = track[p.first].geodetic;
    p.end_geodetic = track[p.last].geodetic;
    p.direction = s[b] > s[a] ? 1 : -1;
    p.length = std::abs(s[b] - s[a]);
    p.mean_speed = p.duration_s > 0.0 ? p.length / p.duration_s : 0.0;
    const std::vector<geo::grid_point> pts(positions.begin() + static_cast<std::ptrdiff_t>(a),
                                           positions.begin() + static_cast<std::ptrdiff_t>(b) + 1);
    fit_straightness(p, pts, face, o);
    out.push_back(std::move(p));
  }
  return out;
}

nlohmann::json to_json(const shearer_pass& p, bool with_profile) {
  const auto point = [](const geo::grid_point& g, const geodetic_position& d) {
    return nlohmann::json{{"northing", g.northing},
                          {"easting", g.easting},
                          {"height", g.height},
                          {"latitude", number_or_null(d.latitude)},
                          {"longitude", number_or_null(d.longitude)},
                          {"ellipsoidal_height", number_or_null(d.ellipsoidal_height)}};
  };
  nlohmann::json j{
      {"index", p.index},
      {"n", p.n},
      {"start", format_utc(p.start)},
      {"end", format_utc(p.end)},
      {"duration_s", p.duration_s},
      {"direction", p.direction},
      {"start_position", point(p.start_position, p.start_geodetic)},
      {"end_position", point(p.end_position, p.end_geodetic)},
      {"length", p.length},
      {"mean_speed", p.mean_speed},
      {"line",
       {{"northing", p.line.northing},
        {"easting", p.line.easting},
        {"azimuth_deg", p.line.azimuth * 180.0 / std::numbers::pi}}},
      {"max_deviation", p.max_deviation},
      {"rms_deviation", p.rms_deviation},
  };
  if (with_profile) {
    nlohmann::json profile = nlohmann::json::array();
    for (const auto& b : p.profile)
      profile.push_back({{"chainage", b.chainage}, {"offset", b.offset}, {"n", b.n}});
    j["profile"] = std::move(profile);
  }
  return j;
}

}  // namespace gyrorts::service
