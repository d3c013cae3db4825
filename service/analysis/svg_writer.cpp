// svg_writer.cpp: SVG elements as text, numbers to 0.01 px, XML escaping.
#include "service/analysis/svg_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gyrorts::service::svg {

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // XML 1.0 allows tab, newline and carriage return below 0x20, nothing else.
        if (u < 0x20 && c != '\t' && c != '\n' && c != '\r') break;
        out += c;
    }
  }
  return out;
}

document::document(double width, double height) : width_(width), height_(height) {}

void document::number(double v) {
  if (!std::isfinite(v)) v = 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  // 12.50 -> 12.5, 3.00 -> 3, -0.00 -> 0
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0" || s.empty()) s = "0";
  body_ += s;
}

void document::style_attributes(const style& s) {
  body_ += " stroke=\"" + xml_escape(s.stroke) + "\"";
  if (s.stroke != "none") {
    body_ += " stroke-width=\"";
    number(s.stroke_width);
    body_ += "\"";
  }
  body_ += " fill=\"" + xml_escape(s.fill) + "\"";
  if (!s.dash.empty()) body_ += " stroke-dasharray=\"" + xml_escape(s.dash) + "\"";
  if (s.opacity < 1.0) {
    body_ += " opacity=\"";
    number(s.opacity);
    body_ += "\"";
  }
  if (!s.extra.empty()) body_ += " " + s.extra;
}

void document::title(std::string_view text) {
  body_ += "<title>" + xml_escape(text) + "</title>\n";
}

void document::rect(double x, double y, double w, double h, const style& s) {
  body_ += "<rect x=\"";
  number(x);
  body_ += "\" y=\"";
  number(y);
  body_ += "\" width=\"";
  number(std::max(0.0, w));
  body_ += "\" height=\"";
  number(std::max(0.0, h));
  body_ += "\"";
  style_attributes(s);
  body_ += "/>\n";
}

void document::line(point a, point b, const style& s) {
  body_ += "<line x1=\"";
  number(a.x);
  body_ += "\" y1=\"";
  number(a.y);
  body_ += "\" x2=\"";
  number(b.x);
  body_ += "\" y2=\"";
  number(b.y);
  body_ += "\"";
  style_attributes(s);
  body_ += "/>\n";
}

void document::polyline(std::span<const point> points, const style& s) {
  if (points.empty()) return;
  body_ += "<polyline points=\"";
  bool first = true;
  for (const auto& p : points) {
    if (!first) body_ += ' ';
    first = false;
    number(p.x);
    body_ += ',';
    number(p.y);
  }
  body_ += "\"";
  style_attributes(s);
  body_ += "/>\n";
}

void document::polygon(std::span<const point> points, const style& s) {
  if (points.empty()) return;
  body_ += "<polygon points=\"";
  bool first = true;
  for (const auto& p : points) {
    if (!first) body_ += ' ';
    first = false;
    number(p.x);
    body_ += ',';
    number(p.y);
  }
  body_ += "\"";
  style_attributes(s);
  body_ += "/>\n";
}

void document::circle(point centre, double r, const style& s) {
  body_ += "<circle cx=\"";
  number(centre.x);
  body_ += "\" cy=\"";
  number(centre.y);
  body_ += "\" r=\"";
  number(std::max(0.0, r));
  body_ += "\"";
  style_attributes(s);
  body_ += "/>\n";
}

void document::ellipse(point centre, double rx, double ry, double rotate_deg, const style& s) {
  body_ += "<ellipse cx=\"0\" cy=\"0\" rx=\"";
  number(std::max(0.0, rx));
  body_ += "\" ry=\"";
  number(std::max(0.0, ry));
  body_ += "\" transform=\"translate(";
  number(centre.x);
  body_ += ' ';
  number(centre.y);
  body_ += ") rotate(";
  number(rotate_deg);
  body_ += ")\"";
  style_attributes(s);
  body_ += "/>\n";
}

void document::text(point at, std::string_view text, double size, anchor a, std::string_view fill,
                    double rotate_deg) {
  body_ += "<text x=\"";
  number(at.x);
  body_ += "\" y=\"";
  number(at.y);
  body_ += "\" font-size=\"";
  number(size);
  body_ += "\" fill=\"" + xml_escape(fill) + "\"";
  if (a == anchor::middle) body_ += " text-anchor=\"middle\"";
  if (a == anchor::end) body_ += " text-anchor=\"end\"";
  if (rotate_deg != 0.0) {
    body_ += " transform=\"rotate(";
    number(rotate_deg);
    body_ += ' ';
    number(at.x);
    body_ += ' ';
    number(at.y);
    body_ += ")\"";
  }
  body_ += ">" + xml_escape(text) + "</text>\n";
}

void document::begin_group(std::string_view attributes) {
  body_ += "<g";
  if (!attributes.empty()) {
    body_ += ' ';
    body_ += attributes;
  }
  body_ += ">\n";
  ++open_groups_;
}

void document::end_group() {
  if (open_groups_ == 0) throw std::logic_error("svg: end_group() without begin_group()");
  body_ += "</g>\n";
  --open_groups_;
}

std::string document::str() const {
  if (open_groups_ != 0) throw std::logic_error("svg: a group is still open");
  char head[256];
  std::snprintf(head, sizeof head,
                "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%.0f\" "
                "height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\">\n",
                width_, height_, width_, height_);
  return std::string(head) + body_ + "</svg>\n";
}

}  // namespace gyrorts::service::svg
