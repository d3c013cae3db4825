// svg_test.cpp: the SVG writer and the three plots give well-formed SVG (parsed here) whose
// elements carry what they should: one line per series and axis, the ellipse of Eq. 24, markers.
#include "service/analysis/plots.hpp"
#include "service/analysis/report_plots.hpp"
#include "service/analysis/svg_writer.hpp"
#include "tests/analysis/synthetic_tracks.hpp"
#include "tests/analysis/xml_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace gyrorts::testing {
namespace {

namespace svg = service::svg;

std::size_t count(const xml_result& r, const std::string& name) {
  std::size_t n = 0;
  for (const auto& e : r.elements) n += e.name == name ? 1u : 0u;
  return n;
}

xml_result parse_svg(const std::string& doc) {
  auto r = check_xml(doc);
  EXPECT_TRUE(r.ok) << r.error << "\n" << doc.substr(0, 400);
  if (r.ok) {
    EXPECT_EQ(r.elements.front().name, "svg");
    EXPECT_EQ(r.elements.front().attributes.at("xmlns"), "http://www.w3.org/2000/svg");
  }
  return r;
}

TEST(XmlCheck, RejectsWhatIsNotWellFormed) {
  EXPECT_TRUE(check_xml("<a><b x=\"1\"/>t &amp; u</a>").ok);
  for (const char* bad : {"<a><b></a>", "<a x=1/>", "<a>&nope;</a>", "<a/><b/>", "<a", "<a>",
                          "<a x=\"1\" x=\"2\"/>", "<a>1 < 2</a>", "text<a/>"})
    EXPECT_FALSE(check_xml(bad).ok) << bad;
}

TEST(SvgWriter, EscapesTextAndAttributes) {
  svg::document doc(100, 50);
  const std::string nasty = "a < b & c > \"d\" 'e'\x01";
  doc.title(nasty);
  doc.text({10, 20}, nasty);
  svg::style s = svg::stroke("#123\"x");
  doc.line({0, 0}, {1, 1}, s);
  doc.begin_group("class=\"g\"");
  doc.circle({5, 5}, 2, svg::filled("red", 0.5));
  doc.end_group();
  const auto r = parse_svg(doc.str());
  ASSERT_TRUE(r.ok);
  for (const auto& e : r.elements)
    if (e.name == "text" || e.name == "title") {
      EXPECT_EQ(e.text, "a < b & c > \"d\" 'e'");
    }
  EXPECT_EQ(r.elements[3].attributes.at("stroke"), "#123\"x");
  EXPECT_EQ(r.elements.front().attributes.at("viewBox"), "0 0 100 50");
}

TEST(SvgWriter, UnbalancedGroupsAreRefused) {
  svg::document doc(10, 10);
  EXPECT_THROW(doc.end_group(), std::logic_error);
  doc.begin_group();
  EXPECT_THROW((void)doc.str(), std::logic_error);
}

TEST(Plots, NiceTicks) {
  EXPECT_EQ(service::nice_ticks(0.0, 10.0, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const auto t = service::nice_ticks(-0.37, 0.81, 5);
  ASSERT_EQ(t.size(), 6u);  // step 0.2 (1.18 / 5 = 0.236)
  EXPECT_NEAR(t.front(), -0.2, 1e-12);
  EXPECT_NEAR(t.back(), 0.8, 1e-12);
  EXPECT_TRUE(service::nice_ticks(1.0, 1.0, 5).empty());
}

std::vector<service::target_track> static_tracks() {
  std::vector<service::target_track> out;
  for (int k = 0; k < 2; ++k) {
    const auto s = make_static_track(400, 40.0 + 10.0 * k, static_cast<std::uint32_t>(k + 1));
    service::target_track t{"508-" + std::to_string(k + 1), {}, s.truth, std::nullopt};
    auto when = service::clock::time_point(std::chrono::seconds(1'700'000'000));
    for (const auto& p : s.positions) {
      service::fix f;
      f.target = t.target;
      f.measured_at = when;
      f.position = p;
      when += std::chrono::milliseconds(333);
      t.fixes.push_back(f);
    }
    out.push_back(std::move(t));
  }
  return out;
}

TEST(Plots, ErrorTimeSeriesHasOneLinePerSeriesAndAxis) {
  const auto tracks = static_tracks();
  const auto r = parse_svg(service::render_plot(service::plot_kind::errors, tracks));
  EXPECT_EQ(count(r, "polyline"), 6u);
  EXPECT_EQ(count(r, "title"), 1u);
}

TEST(Plots, ScatterDrawsTheErrorEllipseOfEq24) {
  const auto tracks = static_tracks();
  const auto r = parse_svg(service::render_plot(service::plot_kind::scatter, tracks));
  ASSERT_EQ(count(r, "ellipse"), 2u);
  std::size_t k = 0;
  for (const auto& e : r.elements) {
    if (e.name != "ellipse") continue;
    // Eq. 24 written out from the errors about the truth.
    double qnn = 0, qee = 0, qne = 0;
    for (const auto& f : tracks[k].fixes) {
      const double dn = f.position.northing - tracks[k].truth->northing;
      const double de = f.position.easting - tracks[k].truth->easting;
      qnn += dn * dn;
      qee += de * de;
      qne += dn * de;
    }
    const double n = static_cast<double>(tracks[k].fixes.size());
    qnn /= n, qee /= n, qne /= n;
    const double kk = std::sqrt((qnn - qee) * (qnn - qee) + 4 * qne * qne);
    const double major = std::sqrt((qnn + qee + kk) / 2), minor = std::sqrt((qnn + qee - kk) / 2);
    const double phi = 0.5 * std::atan2(2 * qne, qnn - qee);
    const double rx = std::stod(e.attributes.at("rx")), ry = std::stod(e.attributes.at("ry"));
    EXPECT_NEAR(rx / ry, major / minor, (major / minor) * 0.006 / ry + 1e-9);
    const std::string& tr = e.attributes.at("transform");
    const double rotate = std::stod(tr.substr(tr.find("rotate(") + 7));
    EXPECT_NEAR(rotate, phi * 180.0 / std::numbers::pi - 90.0, 0.006);
    ++k;
  }
}

TEST(Plots, PlanViewShowsTracksMarkersAndPassLines) {
  track_builder b;
  b.run(0.05, 99.95, 0.1);
  b.run(99.85, 0.05, 0.1);
  std::vector<service::target_track> tracks{{"shearer-1", b.fixes, std::nullopt, std::nullopt}};
  const std::vector<service::plan_marker> marks{{"CP <1>", b.face.at(-5.0, 2.0)}};
  service::pass_options o;
  const auto r = parse_svg(service::render_plot(service::plot_kind::plan, tracks, marks, &o));
  EXPECT_EQ(count(r, "polyline"), 1u);
  std::size_t dashed = 0;
  for (const auto& e : r.elements) dashed += e.attributes.count("stroke-dasharray");
  EXPECT_EQ(dashed, 2u);  // two passes, two best-fit lines
  bool label = false;
  for (const auto& e : r.elements) label = label || (e.name == "text" && e.text == "CP <1>");
  EXPECT_TRUE(label);
}

TEST(Plots, EmptyInputStillGivesAValidDocument) {
  const std::vector<service::target_track> none;
  for (const auto kind :
       {service::plot_kind::errors, service::plot_kind::scatter, service::plot_kind::plan})
    parse_svg(service::render_plot(kind, none));
  std::vector<service::target_track> empty{{"t", {}, std::nullopt, std::nullopt}};
  for (const auto kind :
       {service::plot_kind::errors, service::plot_kind::scatter, service::plot_kind::plan})
    parse_svg(service::render_plot(kind, empty));
}

TEST(Plots, WithoutATruthErrorsAreAboutTheMean) {
  auto tracks = static_tracks();
  tracks[0].truth.reset();
  const auto s = service::errors_of(tracks[0]);
  double sum = 0.0;
  for (const auto& e : s.error) sum += e.northing;
  EXPECT_NEAR(sum / static_cast<double>(s.error.size()), 0.0, 1e-9);
  EXPECT_NE(s.label.find("about the mean"), std::string::npos);
  EXPECT_DOUBLE_EQ(s.t.back(), 399 * 0.333);
}

}  // namespace
}  // namespace gyrorts::testing
