// svg_writer.hpp: a small SVG 1.1 writer (shapes, text, groups) with XML escaping; no plotting.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace gyrorts::service::svg {

// A point in the drawing, pixels, y downwards.
struct point {
  double x = 0.0;
  double y = 0.0;
};

// Presentation attributes; empty strings are left out.
struct style {
  std::string stroke = "none";
  double stroke_width = 1.0;
  std::string fill = "none";
  std::string dash;      // stroke-dasharray, e.g. "4 3"
  double opacity = 1.0;  // applied to fill and stroke
  std::string extra;     // further raw attributes, already escaped (e.g. class="x")
};

// A line of `colour`; a shape filled with `colour` (outlined in `outline`).
inline style stroke(std::string colour, double width = 1.0, std::string dash = {},
                    double opacity = 1.0) {
  style s;
  s.stroke = std::move(colour);
  s.stroke_width = width;
  s.dash = std::move(dash);
  s.opacity = opacity;
  return s;
}
inline style filled(std::string colour, double opacity = 1.0, std::string outline = "none") {
  style s;
  s.fill = std::move(colour);
  s.opacity = opacity;
  s.stroke = std::move(outline);
  return s;
}

enum class anchor { start, middle, end };

// Escapes &, <, >, " and ' for text and attribute values; drops characters XML 1.0 forbids.
std::string xml_escape(std::string_view text);

// Builds one <svg> document. Coordinates are written with 2 decimals (0.01 px).
class document {
 public:
  document(double width, double height);

  double width() const { return width_; }
  double height() const { return height_; }

  void title(std::string_view text);  // <title>: what the plot shows (read by screen readers)
  void rect(double x, double y, double w, double h, const style& s);
  void line(point a, point b, const style& s);
  void polyline(std::span<const point> points, const style& s);
  void polygon(std::span<const point> points, const style& s);
  void circle(point centre, double r, const style& s);
  // An ellipse with semi-axes rx, ry, turned by `rotate_deg` clockwise on screen about its centre.
  void ellipse(point centre, double rx, double ry, double rotate_deg, const style& s);
  void text(point at, std::string_view text, double size = 12.0, anchor a = anchor::start,
            std::string_view fill = "#222", double rotate_deg = 0.0);
  // A group; every begin_group() needs its end_group() before str().
  void begin_group(std::string_view attributes = {});
  void end_group();

  // The finished document (throws std::logic_error if a group is still open).
  std::string str() const;

 private:
  void style_attributes(const style& s);
  void number(double v);

  double width_, height_;
  std::string body_;
  int open_groups_ = 0;
};

}  // namespace gyrorts::service::svg
