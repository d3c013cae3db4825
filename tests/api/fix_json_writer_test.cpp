// fix_json_writer_test.cpp: the direct writer of the fix frame against the nlohmann::json form,
// byte for byte, over generated fixes: every quality flag set, extreme and special coordinates,
// long and escaped ids, times across the clock's range.
#include "service/hub/fix_json_writer.hpp"
#include "service/hub/fix_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace gyrorts::service {
namespace {

fix typical_fix() {
  fix f;
  f.station = "TS-07";
  f.target = "shearer";
  f.setup_id = 12;
  f.seq = 123456;
  f.measured_at = clock::time_point{std::chrono::microseconds(1797724800123456LL)};
  f.position = {4012345.678912, 501234.567891, -432.123456};
  f.geodetic = {36.1302929123, 120.1234567891, -412.5123};
  f.covariance = {1.2e-5, 1e-7, 0, 1e-7, 3.4e-5, 0, 0, 0, 5.6e-6};
  f.velocity = {0.012, 0.21, -0.001};
  return f;
}

void expect_same(const fix& f) {
  const std::string reference = fix_to_json(f).dump();
  EXPECT_EQ(fix_json(f), reference);
  EXPECT_EQ(fix_json(frame_values_of(f), f.station, f.target), reference);
}

TEST(fix_json_writer, typical_fix_is_byte_identical) {
  const fix f = typical_fix();
  expect_same(f);
  // What it looks like: keys in byte order, as nlohmann::json's std::map keeps them.
  EXPECT_EQ(fix_json(f).substr(0, 22), R"({"easting":501234.5678)");
}

TEST(fix_json_writer, every_quality_flag_combination) {
  fix f = typical_fix();
  for (std::uint32_t q = 0; q < 32; ++q) {  // bit 4 is not a flag: not written, by either
    f.quality = q;
    expect_same(f);
  }
}

TEST(fix_json_writer, extreme_and_special_numbers) {
  const double values[] = {
      0.0,
      -0.0,
      1.0,
      -1.0,
      1e15,
      1e16,
      123456789012345.0,
      1234567890123456.0,
      1e-4,
      1e-5,
      0.00012345,
      4012345.678912345,
      -4012345.678912345,
      99999999.99999999,
      1e300,
      -1e300,
      1e-300,
      std::numeric_limits<double>::max(),
      std::numeric_limits<double>::lowest(),
      std::numeric_limits<double>::min(),
      std::numeric_limits<double>::denorm_min(),
      -std::numeric_limits<double>::denorm_min(),
      2.2250738585072009e-308,  // the largest subnormal
      0.1,
      1.0 / 3.0,
      2654545.0867630998,  // Grisu2 is not the shortest here (std::to_chars is)
      -141380.81252924819,
      9007199254740993.0,
      5e-324};
  fix f = typical_fix();
  for (const double v : values) {
    f.position = {v, -v, v / 7.0};
    f.geodetic = {v, v * 0.5, -v};
    f.covariance = {v, 0, 0, 0, v * v, 0, 0, 0, std::fabs(v)};
    f.velocity = {v, -v, v * 3.0};
    expect_same(f);
  }
}

// Not finite: both write null (a sigma of NaN is 0.0: sigma_of's variance > 0 is false; of +inf
// it is +inf, so null).
TEST(fix_json_writer, non_finite_values_are_null_in_both) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  fix f = typical_fix();
  f.position = {nan, inf, -inf};
  f.geodetic = {nan, nan, nan};
  f.covariance = {nan, 0, 0, 0, inf, 0, 0, 0, -inf};
  f.velocity = {-nan, inf, nan};
  expect_same(f);
  const std::string text = fix_json(f);
  EXPECT_NE(text.find(R"("northing":null)"), std::string::npos);
  EXPECT_NE(text.find(R"("latitude":null)"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
}

TEST(fix_json_writer, ids_that_need_escaping_and_long_ids) {
  std::vector<std::string> ids = {"",
                                  "\"quoted\"",
                                  "back\\slash",
                                  "/slash/",
                                  "tab\there",
                                  "line\nfeed\r\n",
                                  "\b\f",
                                  std::string("nul\0inside", 10),
                                  "\x01\x02\x1f\x7f",
                                  "Ümlaut-站点-🛰",
                                  "\xe2\x80\xa8\xe2\x80\xa9",  // U+2028, U+2029: as they are
                                  "\xef\xbf\xbf",              // U+FFFF
                                  "\xf4\x8f\xbf\xbf",          // U+10FFFF
                                  std::string(5000, 'x'),
                                  std::string(700, '"')};
  std::string all_controls;
  for (int c = 0; c < 0x20; ++c) all_controls += static_cast<char>(c);
  ids.push_back(all_controls);
  ids.push_back(all_controls + std::string(3000, '\\'));
  fix f = typical_fix();
  for (const auto& station : ids) {
    for (const auto& target : ids) {
      f.station = station;
      f.target = target;
      expect_same(f);
    }
  }
}

TEST(fix_json_writer, invalid_utf8_throws_what_dump_throws) {
  fix f = typical_fix();
  for (const std::string bad : {"\x80", "a\xc0\xaf", "\xc3", "\xe0\x80\xaf", "\xed\xa0\x80",
                                "\xf4\x90\x80\x80", "ok\xff", "\xf0\x9f\x9b"}) {
    f.station = "s";
    f.target = bad;
    std::string expected;
    try {
      (void)fix_to_json(f).dump();
      ADD_FAILURE() << "dump accepted it";
    } catch (const nlohmann::json::type_error& e) {
      expected = e.what();
    }
    try {
      (void)fix_json(f);
      ADD_FAILURE() << "the writer accepted it";
    } catch (const nlohmann::json::type_error& e) {
      EXPECT_EQ(std::string(e.what()), expected);
      EXPECT_EQ(e.id, 316);
    }
  }
  // The station is written first, so its error is the one reported when both are bad.
  f.station = "\xfe";
  f.target = "\xff";
  try {
    (void)fix_json(f);
    ADD_FAILURE();
  } catch (const nlohmann::json::type_error& e) {
    EXPECT_NE(std::string(e.what()).find("0xFE"), std::string::npos) << e.what();
  }
}

TEST(fix_json_writer, times_across_the_clock_range) {
  fix f = typical_fix();
  for (const long long us :
       {0LL, 1LL, 999999LL, -1LL, -1000000LL, 951782400000000LL /* 2000-02-29 */,
        4102444799999999LL /* 2099-12-31T23:59:59.999999 */, -2208988800000000LL /* 1900 */,
        9223372036854775LL /* the last microsecond of system_clock's range */}) {
    f.measured_at = clock::time_point{std::chrono::microseconds(us)};
    expect_same(f);
  }
  f.measured_at = clock::time_point{clock::duration{-1}};  // before the epoch by one tick
  expect_same(f);
  f.measured_at = clock::time_point::min();
  expect_same(f);
  f.measured_at = clock::time_point::max();
  expect_same(f);
}

// A generated sample: random bit patterns (subnormals and huge values among them), coordinates of
// a face in a Gauss-Krüger zone, small sigmas and velocities, random times and flags.
TEST(fix_json_writer, generated_sample_of_fixes_is_byte_identical) {
  std::mt19937_64 rng(20261220);
  const auto any_double = [&] {
    for (;;) {
      const std::uint64_t bits = rng();
      double v;
      std::memcpy(&v, &bits, sizeof v);
      if (std::isfinite(v)) return v;
    }
  };
  std::uniform_real_distribution<double> northing(3.0e6, 5.0e6), easting(3.0e5, 7.0e5),
      height(-1500.0, 500.0), lat(20.0, 50.0), lon(73.0, 135.0), var(0.0, 1e-3), vel(-1.0, 1.0);
  const std::string names[] = {"TS-01", "\xe7\xab\x99-2", "a\"b\\c",
                               "x\ty",  "shearer-117",    std::string(300, 'k')};
  int mismatches = 0;
  for (int i = 0; i < 8000; ++i) {
    fix f;
    f.station = names[rng() % std::size(names)];
    f.target = names[rng() % std::size(names)];
    f.seq = static_cast<std::int64_t>(rng() >> (rng() % 64));
    f.setup_id = static_cast<std::int64_t>(rng() % 100000) - 50;
    f.measured_at =
        clock::time_point{clock::duration{static_cast<std::int64_t>(rng() >> 1) - (1LL << 62)}};
    f.quality = static_cast<std::uint32_t>(rng() & 0xF);
    if (i % 4 == 0) {
      f.position = {any_double(), any_double(), any_double()};
      f.geodetic = {any_double(), any_double(), any_double()};
      for (auto& c : f.covariance) c = any_double();
      f.velocity = {any_double(), any_double(), any_double()};
    } else {
      f.position = {northing(rng), easting(rng), height(rng)};
      if (i % 7 != 0) f.geodetic = {lat(rng), lon(rng), height(rng)};  // else unknown (NaN)
      f.covariance = {var(rng), 0, 0, 0, var(rng), 0, 0, 0, var(rng) * 1e-3};
      f.velocity = {vel(rng), vel(rng) * 1e-3, vel(rng) * 1e-6};
    }
    const std::string reference = fix_to_json(f).dump();
    if (fix_json(f) != reference && ++mismatches <= 3) {
      ADD_FAILURE() << "writer: " << fix_json(f) << "\nnlohmann: " << reference;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace gyrorts::service
