// plots.cpp: frames, ticks and thinning shared by the three plots; the plots themselves.
#include "service/analysis/plots.hpp"

#include "geo/statistics.hpp"
#include "service/analysis/svg_writer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>
#include <utility>

namespace gyrorts::service {

namespace {

constexpr std::array<const char*, 8> palette{"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                             "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};
const char* colour(std::size_t i) {
  return palette[i % palette.size()];
}

struct range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
  // Widens by `pad` of the span on each side; a single value gets +-`unit`.
  range padded(double pad, double unit) const {
    if (empty()) return {-unit, unit};
    if (hi - lo < 1e-12) return {lo - unit, hi + unit};
    const double d = (hi - lo) * pad;
    return {lo - d, hi + d};
  }
  double span() const { return hi - lo; }
};

// A plotting area in pixels and the data range it shows.
struct frame {
  double left, top, width, height;
  range x, y;
  svg::point at(double vx, double vy) const {
    return {left + (vx - x.lo) / x.span() * width, top + height - (vy - y.lo) / y.span() * height};
  }
  double scale_x() const { return width / x.span(); }
};

// Widens the narrower range so that one data unit is as many pixels in x as in y.
void equal_aspect(frame& f) {
  const double sx = f.width / f.x.span(), sy = f.height / f.y.span();
  if (sx > sy) {
    const double want = f.width / sy, mid = (f.x.lo + f.x.hi) / 2.0;
    f.x = {mid - want / 2.0, mid + want / 2.0};
  } else {
    const double want = f.height / sx, mid = (f.y.lo + f.y.hi) / 2.0;
    f.y = {mid - want / 2.0, mid + want / 2.0};
  }
}

std::string tick_label(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 9),
                std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

void draw_axes(svg::document& doc, const frame& f, std::string_view x_label,
               std::string_view y_label) {
  const svg::style grid = svg::stroke("#ddd");
  const svg::style border = svg::stroke("#444");
  const auto xt = nice_ticks(f.x.lo, f.x.hi, 6);
  const auto yt = nice_ticks(f.y.lo, f.y.hi, 5);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (const double v : xt) {
    const auto p = f.at(v, f.y.lo);
    doc.line({p.x, f.top}, {p.x, f.top + f.height}, grid);
    doc.text({p.x, f.top + f.height + 14.0}, tick_label(v, xs), 10.0, svg::anchor::middle);
  }
  for (const double v : yt) {
    const auto p = f.at(f.x.lo, v);
    doc.line({f.left, p.y}, {f.left + f.width, p.y}, grid);
    doc.text({f.left - 4.0, p.y + 3.5}, tick_label(v, ys), 10.0, svg::anchor::end);
  }
  doc.rect(f.left, f.top, f.width, f.height, border);
  doc.text({f.left + f.width / 2.0, f.top + f.height + 30.0}, x_label, 11.0, svg::anchor::middle);
  doc.text({f.left - 52.0, f.top + f.height / 2.0}, y_label, 11.0, svg::anchor::middle, "#222",
           -90.0);
}

// At most a minimum and a maximum per pixel column, in their order: the line's envelope.
std::vector<svg::point> thin_columns(const std::vector<svg::point>& in) {
  if (in.size() < 4) return in;
  std::vector<svg::point> out;
  std::size_t i = 0;
  while (i < in.size()) {
    const double column = std::floor(in[i].x);
    std::size_t lo = i, hi = i, j = i;
    for (; j < in.size() && std::floor(in[j].x) == column; ++j) {
      if (in[j].y < in[lo].y) lo = j;
      if (in[j].y > in[hi].y) hi = j;
    }
    out.push_back(in[std::min(lo, hi)]);
    if (lo != hi) out.push_back(in[std::max(lo, hi)]);
    i = j;
  }
  return out;
}

// Drops points closer than half a pixel to the last one kept.
std::vector<svg::point> thin_distance(const std::vector<svg::point>& in) {
  std::vector<svg::point> out;
  for (const auto& p : in)
    if (out.empty() || std::hypot(p.x - out.back().x, p.y - out.back().y) >= 0.5) out.push_back(p);
  if (!in.empty() && out.size() > 1) out.back() = in.back();
  return out;
}

void legend(svg::document& doc, double x, double y, const std::vector<std::string>& labels) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double lx = x + static_cast<double>(i) * 120.0;
    doc.rect(lx, y - 9.0, 12.0, 12.0, svg::filled(colour(i)));
    doc.text({lx + 16.0, y + 1.0}, labels[i], 11.0);
  }
}

std::string no_data(std::string_view title) {
  svg::document doc(600, 120);
  doc.title(title);
  doc.text({300, 50}, title, 14.0, svg::anchor::middle);
  doc.text({300, 80}, "no fixes", 12.0, svg::anchor::middle, "#888");
  return doc.str();
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> out;
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo || count < 1) return out;
  const double raw = (hi - lo) / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0) * mag;
  for (double k = std::ceil(lo / step); k * step <= hi + step * 1e-9; k += 1.0)
    out.push_back(k * step);
  return out;
}

std::string error_time_series_svg(std::span<const error_series> series, std::string_view title) {
  range t;
  for (const auto& s : series)
    for (const double v : s.t) t.add(v);
  if (t.empty()) return no_data(title);
  const double width = 900, panel_h = 170, gap = 50, top = 60;
  svg::document doc(width, top + 3 * (panel_h + gap) + 10);
  doc.title(title);
  doc.text({width / 2, 22}, title, 15.0, svg::anchor::middle);
  std::vector<std::string> labels;
  for (const auto& s : series) labels.push_back(s.label);
  legend(doc, 80, 44, labels);
  const std::array<const char*, 3> names{"east error (cm)", "north error (cm)",
                                         "height error (cm)"};
  const auto component = [](const geo::grid_point& e, int axis) {
    return 100.0 * (axis == 0 ? e.easting : axis == 1 ? e.northing : e.height);
  };
  for (int axis = 0; axis < 3; ++axis) {
    range y;
    for (const auto& s : series)
      for (const auto& e : s.error) y.add(component(e, axis));
    frame f{80,      top + axis * (panel_h + gap), width - 110,
            panel_h, t.padded(0.02, 1.0),          y.padded(0.08, 0.5)};
    draw_axes(doc, f, axis == 2 ? "time since the target's first fix (s)" : "",
              names[static_cast<std::size_t>(axis)]);
    for (std::size_t i = 0; i < series.size(); ++i) {
      std::vector<svg::point> pts;
      const auto& s = series[i];
      for (std::size_t k = 0; k < s.error.size() && k < s.t.size(); ++k) {
        const double v = component(s.error[k], axis);
        if (std::isfinite(v) && std::isfinite(s.t[k])) pts.push_back(f.at(s.t[k], v));
      }
      doc.polyline(thin_columns(pts), svg::stroke(colour(i), 1.0, {}, 0.85));
    }
  }
  return doc.str();
}

std::string error_scatter_svg(std::span<const error_series> series, std::string_view title) {
  if (series.empty()) return no_data(title);
  const double panel = 380, gap = 90;
  const std::size_t columns = series.size() == 1 ? 1 : 2;
  const std::size_t rows = (series.size() + columns - 1) / columns;
  const double width = 70 + static_cast<double>(columns) * (panel + gap);
  svg::document doc(width, 50 + static_cast<double>(rows) * (panel + gap + 20));
  doc.title(title);
  doc.text({width / 2, 24}, title, 15.0, svg::anchor::middle);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const auto& s = series[i];
    const double left = 80 + static_cast<double>(i % columns) * (panel + gap);
    const double top = 60 + static_cast<double>(i / columns) * (panel + gap + 20);
    if (s.error.empty()) {
      doc.text({left + panel / 2, top + panel / 2}, s.label + ": no fixes", 12.0,
               svg::anchor::middle, "#888");
      continue;
    }
    const geo::grid_point origin{};
    const auto q = geo::covariance_about_truth(s.error, origin);
    const auto el = geo::error_ellipse_of(q);
    double cn = 0.0, ce = 0.0;
    range x, y;
    for (const auto& e : s.error) {
      cn += e.northing;
      ce += e.easting;
      x.add(100.0 * e.easting);
      y.add(100.0 * e.northing);
    }
    cn /= static_cast<double>(s.error.size());
    ce /= static_cast<double>(s.error.size());
    for (const double r : {-el.major, el.major}) {
      x.add(100.0 * r);
      y.add(100.0 * r);
    }
    x.add(0.0);
    y.add(0.0);
    frame f{left, top, panel, panel, x.padded(0.08, 0.5), y.padded(0.08, 0.5)};
    equal_aspect(f);
    draw_axes(doc, f, "east error (cm)", "north error (cm)");
    // Points at 1 mm resolution repeat: draw each pixel once.
    std::set<std::pair<long, long>> drawn;
    for (const auto& e : s.error) {
      const auto p = f.at(100.0 * e.easting, 100.0 * e.northing);
      if (drawn.emplace(std::lround(p.x * 2), std::lround(p.y * 2)).second)
        doc.circle(p, 1.6, svg::filled(colour(i), 0.5));
    }
    const auto o = f.at(0.0, 0.0);
    // Screen angle of the major axis: azimuth phi from north (up) towards east (right).
    const double rotate = el.phi * 180.0 / std::numbers::pi - 90.0;
    doc.ellipse(o, 100.0 * el.major * f.scale_x(), 100.0 * el.minor * f.scale_x(), rotate,
                svg::stroke("#000", 1.5));
    const auto c = f.at(100.0 * ce, 100.0 * cn);
    doc.line(o, c, svg::stroke("#000", 1.5));
    const double ang = std::atan2(c.y - o.y, c.x - o.x);
    if (std::hypot(c.x - o.x, c.y - o.y) > 8.0) {
      const std::array<svg::point, 3> head{
          c, svg::point{c.x - 8 * std::cos(ang - 0.4), c.y - 8 * std::sin(ang - 0.4)},
          svg::point{c.x - 8 * std::cos(ang + 0.4), c.y - 8 * std::sin(ang + 0.4)}};
      doc.polygon(head, svg::filled("#000"));
    }
    doc.line({o.x - 5, o.y}, {o.x + 5, o.y}, svg::stroke("#000"));
    doc.line({o.x, o.y - 5}, {o.x, o.y + 5}, svg::stroke("#000"));
    doc.text({left + panel / 2, top - 8}, s.label, 13.0, svg::anchor::middle, colour(i));
    doc.text(
        {left + 6, top + 16},
        format("E %.2f cm, F %.3f cm, phi %.4f rad", 100.0 * el.major, 100.0 * el.minor, el.phi),
        10.0);
  }
  return doc.str();
}

std::string plan_view_svg(std::span<const plan_track> tracks, std::span<const plan_marker> markers,
                          std::span<const plan_segment> segments, std::string_view title) {
  range x, y;
  for (const auto& t : tracks)
    for (const auto& p : t.positions) {
      x.add(p.easting);
      y.add(p.northing);
    }
  for (const auto& m : markers) {
    x.add(m.position.easting);
    y.add(m.position.northing);
  }
  for (const auto& s : segments)
    for (const auto& p : {s.from, s.to}) {
      x.add(p.easting);
      y.add(p.northing);
    }
  if (x.empty()) return no_data(title);
  const double width = 900, height = 620;
  svg::document doc(width, height);
  doc.title(title);
  doc.text({width / 2, 22}, title, 15.0, svg::anchor::middle);
  std::vector<std::string> labels;
  for (const auto& t : tracks) labels.push_back(t.label);
  legend(doc, 90, 44, labels);
  frame f{90, 60, width - 120, height - 110, x.padded(0.06, 1.0), y.padded(0.06, 1.0)};
  equal_aspect(f);
  draw_axes(doc, f, "easting (m)", "northing (m)");
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    std::vector<svg::point> pts;
    for (const auto& p : tracks[i].positions)
      if (std::isfinite(p.northing) && std::isfinite(p.easting))
        pts.push_back(f.at(p.easting, p.northing));
    const auto thin = thin_distance(pts);
    if (thin.size() <= 2) {
      for (const auto& p : thin) doc.circle(p, 3.0, svg::filled(colour(i)));
    } else {
      doc.polyline(thin, svg::stroke(colour(i), 1.2, {}, 0.9));
    }
  }
  for (const auto& s : segments) {
    const auto a = f.at(s.from.easting, s.from.northing), b = f.at(s.to.easting, s.to.northing);
    doc.line(a, b, svg::stroke("#000", 1.0, "5 3"));
    if (!s.label.empty()) doc.text({(a.x + b.x) / 2, (a.y + b.y) / 2 - 4}, s.label, 9.0);
  }
  for (const auto& m : markers) {
    const auto p = f.at(m.position.easting, m.position.northing);
    const std::array<svg::point, 3> tri{svg::point{p.x, p.y - 6}, svg::point{p.x - 5, p.y + 4},
                                        svg::point{p.x + 5, p.y + 4}};
    doc.polygon(tri, svg::stroke("#000", 1.2));  // open: a static track's dot shows
    doc.text({p.x + 7, p.y - 6}, m.label, 10.0);
  }
  return doc.str();
}

}  // namespace gyrorts::service
