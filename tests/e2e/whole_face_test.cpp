// whole_face_test.cpp: the 300 m face with a station near each end (one gyrorts-sim, one
// `gyrorts serve` with both stations on the same target): both stations set up by free station on
// their own gate road's control points, find the shearer and track it, each within 1 cm of the
// truth seen from its own station; the fused track of the shearer follows the truth, and a support
// that slips under one station raises the consistency alert.
#include "tests/e2e/e2e_harness.hpp"

#include <thread>

namespace gyrorts::e2e {
namespace {

using std::chrono::seconds;

// The prism's true mark over time, from every observation of it in the truth log (each gives the
// mark at its angle epoch and, with a distance, at its distance epoch), any station's.
class true_path {
 public:
  true_path(const std::filesystem::path& truth_log, const std::string& prism) {
    std::ifstream in(truth_log);
    std::string line;
    while (std::getline(in, line)) {
      const auto j = json::parse(line, nullptr, false);
      if (j.is_discarded() || j.value("kind", "") != "observation" || j["prism"] != prism) continue;
      add(j["t"], j["true"]);
      if (j["t_distance"].is_string()) add(j["t_distance"], j["true_at_distance"]);
    }
    std::sort(samples_.begin(), samples_.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  // The mark at t (linear between the samples around it, at most 0.2 s apart), or none.
  std::optional<std::array<double, 3>> at(std::int64_t t_us) const {
    const auto it = std::lower_bound(samples_.begin(), samples_.end(), t_us,
                                     [](const auto& s, std::int64_t t) { return s.first < t; });
    if (it == samples_.begin() || it == samples_.end()) return std::nullopt;
    const auto& [t1, p1] = *it;
    const auto& [t0, p0] = *std::prev(it);
    if (t1 - t0 > 200000) return std::nullopt;
    const double w = t1 == t0 ? 0.0 : static_cast<double>(t_us - t0) / static_cast<double>(t1 - t0);
    return std::array<double, 3>{p0[0] + w * (p1[0] - p0[0]), p0[1] + w * (p1[1] - p0[1]),
                                 p0[2] + w * (p1[2] - p0[2])};
  }

 private:
  void add(const json& t, const json& mark) {
    if (!t.is_string() || !mark.is_object()) return;
    samples_.push_back({iso_to_us(t.get<std::string>()),
                        {mark["northing"].get<double>(), mark["easting"].get<double>(),
                         mark["height"].get<double>()}});
  }
  std::vector<std::pair<std::int64_t, std::array<double, 3>>> samples_;
};

// The consistency alerts among a station's stream messages.
std::vector<json> alerts_in(const std::vector<json>& messages) {
  std::vector<json> out;
  for (const auto& m : messages)
    if (m.value("type", "") == "state" && m.value("reason", "").rfind("consistency:", 0) == 0)
      out.push_back(m);
  return out;
}

TEST(E2EWholeFace, BothStationsReachTracking) {
  site_options o;
  // The gyro run (300 s of scene time) and the levelling in well under a second each.
  o.scene = {{"time_scale", 1000.0}};
  face_site site(o);
  ASSERT_EQ(site.stations.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(site.flowing(k, 20, seconds(240)))
        << site.scene_stations[k] << " (" << site.stations[k] << ") never tracked";
  }
  if (::testing::Test::HasFailure()) return;

  // One target, tracked by both.
  for (std::size_t k = 0; k < 2; ++k) {
    const auto one =
        http_get(site.serve->port, "/api/v1/stations/" + site.stations[k], viewer_token);
    ASSERT_EQ(one.status, 200) << one.body;
    EXPECT_EQ(one.doc()["state"], "tracking") << site.stations[k];
    EXPECT_EQ(one.doc()["target"], site.target) << site.stations[k];
  }
  ASSERT_EQ(site.serve->stop(), 0);

  // Each station's stored fixes against the truth log's lines of its own instrument.
  for (std::size_t k = 0; k < 2; ++k) {
    const auto rows = db_fixes(site.options.url, site.stations[k]);
    ASSERT_FALSE(rows.empty()) << site.stations[k];
    const auto [error, joined] = median_error(site.sim.truth_log, rows, 0, site.scene_stations[k]);
    EXPECT_GE(joined, 10u) << site.scene_stations[k];
    EXPECT_LT(error, 0.01) << site.scene_stations[k] << ": median error " << error << " m";
  }
}

TEST(E2EWholeFace, FusedTrackFollowsTheTruthAndASlipRaisesTheAlert) {
  site_options o;
  o.scene = {{"time_scale", 1000.0}};
  face_site site(o);
  ASSERT_EQ(site.stations.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
    ASSERT_TRUE(site.flowing(k, 20, seconds(240))) << site.scene_stations[k] << " never tracked";

  // 40 s of both stations on the shearer (it moves 10 m at 0.25 m/s): no alert.
  std::this_thread::sleep_for(seconds(40));
  for (std::size_t k = 0; k < 2; ++k)
    EXPECT_TRUE(alerts_in(site.streams[k]->messages()).empty())
        << site.stations[k] << ": " << alerts_in(site.streams[k]->messages()).front().dump();

  // face-2's support slips 6 cm across the face and 4 cm along it: its instrument shows nothing.
  const auto shift = http_post(
      site.sim.control_port, "/fault/shift",
      json{{"station", site.scene_stations[1]}, {"north_m", 0.06}, {"east_m", -0.04}}.dump());
  ASSERT_EQ(shift.status, 200) << shift.body;
  const std::int64_t shifted_us = iso_to_us(shift.doc()["t"]);
  const auto raised = [&](const std::vector<json>& messages) {
    for (const auto& a : alerts_in(messages)) {
      const std::string reason = a["reason"];
      if (reason.find("disagree") != std::string::npos &&
          reason.find(site.stations[0]) != std::string::npos &&
          reason.find(site.stations[1]) != std::string::npos)
        return true;
    }
    return false;
  };
  EXPECT_TRUE(site.streams[1]->wait_for(raised, std::chrono::milliseconds(30000)))
      << "no consistency alert on " << site.stations[1] << " within 30 s of the slip";
  EXPECT_TRUE(raised(site.streams[0]->messages())) << "the alert names both stations to both";
  for (const auto& a : alerts_in(site.streams[1]->messages()))
    std::cout << "alert " << static_cast<double>(iso_to_us(a["t"]) - shifted_us) / 1e6
              << " s after the slip: " << a["reason"].get<std::string>() << "\n";
  ASSERT_EQ(site.serve->stop(), 0);

  // The fused track before the slip against the truth (interpolated at each update's epoch).
  const true_path truth(site.sim.truth_log, site.scene.at("targets").at(0).at("id"));
  const auto track = db_target_track(site.options.url, site.target);
  ASSERT_FALSE(track.empty());
  double sum_sq = 0.0, sum_sq_h = 0.0, sum_sq_both = 0.0, worst = 0.0;
  std::size_t n = 0, both = 0;
  std::set<std::string> updaters;
  for (const auto& f : track) {
    if (f.t_us >= shifted_us) break;
    const auto p = truth.at(f.t_us);
    if (!p) continue;
    const double dn = f.northing - (*p)[0], de = f.easting - (*p)[1], dh = f.height - (*p)[2];
    sum_sq_h += dn * dn + de * de;
    sum_sq += dn * dn + de * de + dh * dh;
    worst = std::max(worst, std::sqrt(dn * dn + de * de + dh * dh));
    updaters.insert(f.updated_by);
    if (f.stations == 2) {
      ++both;
      sum_sq_both += dn * dn + de * de + dh * dh;
    }
    ++n;
  }
  ASSERT_GE(n, 400u) << "fused updates before the slip joined to the truth";
  const double rmse = std::sqrt(sum_sq / static_cast<double>(n));
  const double rmse_h = std::sqrt(sum_sq_h / static_cast<double>(n));
  ASSERT_GE(both, 200u) << "updates holding both stations (10 s of both at 20 Hz)";
  const double rmse_both = std::sqrt(sum_sq_both / static_cast<double>(both));
  std::cout << "fused track: " << n << " updates before the slip: RMSE " << rmse * 1000
            << " mm (horizontal " << rmse_h * 1000 << " mm), worst " << worst * 1000 << " mm; "
            << both << " holding both stations: RMSE " << rmse_both * 1000 << " mm\n";
  // Each station's own fixes before the slip, joined to the truth by epoch and by the served
  // distance (free of any epoch error), with the error split along and across the path.
  for (std::size_t k = 0; k < 2; ++k) {
    const auto rows = db_fixes(site.options.url, site.stations[k]);
    std::vector<double> along, across, up;
    for (const auto& r : rows) {
      if (r.measured_us >= shifted_us) break;
      const auto p = truth.at(r.measured_us);
      const auto q = truth.at(r.measured_us + 100000);
      if (!p || !q) continue;
      const double vn = (*q)[0] - (*p)[0], ve = (*q)[1] - (*p)[1];
      const double v = std::hypot(vn, ve);
      if (v < 1e-4) continue;
      const double dn = r.northing - (*p)[0], de = r.easting - (*p)[1];
      along.push_back((dn * vn + de * ve) / v);
      across.push_back((-dn * ve + de * vn) / v);
      up.push_back(r.height - (*p)[2]);
    }
    const auto median_of = [](std::vector<double> x) {
      if (x.empty()) return 0.0;
      std::sort(x.begin(), x.end());
      return x[x.size() / 2];
    };
    const auto [by_distance, joined] =
        median_error(site.sim.truth_log, rows, 0, site.scene_stations[k]);
    std::cout << site.scene_stations[k] << ": " << along.size()
              << " fixes by epoch: median along the path " << median_of(along) * 1000
              << " mm, across " << median_of(across) * 1000 << " mm, height "
              << median_of(up) * 1000 << " mm; by distance (" << joined << "): median "
              << by_distance * 1000 << " mm\n";
  }
  EXPECT_LT(rmse, 0.01);
  EXPECT_LT(rmse_both, 0.01);
  EXPECT_EQ(updaters.size(), 2u) << "both stations' fixes update the fused track";
}

}  // namespace
}  // namespace gyrorts::e2e
