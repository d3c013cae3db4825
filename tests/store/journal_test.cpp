// journal_test.cpp: CRC-32, the record codec, torn tails, segments, rotation and the directory
// lock.
#include "service/store/journal.hpp"
#include "service/store/journal_codec.hpp"
#include "tests/store/record_equality.hpp"
#include "tests/store/test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace gyrorts::store_test {
namespace {

namespace fs = std::filesystem;
using service::store::journal;
using service::store::journal_entry;

std::vector<fs::path> segments_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".jnl") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

TEST(Crc32, PublishedCheckValue) {
  // CRC-32/ISO-HDLC check value from the CRC catalogue (reveng): 0xCBF43926.
  EXPECT_EQ(service::store::crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(service::store::crc32(""), 0u);
  EXPECT_EQ(service::store::crc32("6789", service::store::crc32("12345")),
            service::store::crc32("123456789"));
}

TEST(JournalCodec, RoundTripsEveryKind) {
  auto f = make_fix("st-1", 42);
  f.measured_at += std::chrono::nanoseconds(789);  // the journal keeps nanoseconds
  f.position.height = -0.0;
  f.velocity[2] = std::numeric_limits<double>::infinity();
  const auto e = make_event("st-1", 4);
  const auto s = make_setup("st-1", 3);
  std::string bytes;
  service::store::encode_record(f, bytes);
  service::store::encode_record(e, bytes);
  service::store::encode_record(s, bytes);

  std::string_view rest = bytes;
  auto r1 = service::store::decode_record(rest);
  ASSERT_TRUE(r1);
  expect_same(std::get<service::fix>(r1->entry), f);
  EXPECT_TRUE(std::signbit(std::get<service::fix>(r1->entry).position.height));
  rest.remove_prefix(r1->size);
  auto r2 = service::store::decode_record(rest);
  ASSERT_TRUE(r2);
  expect_same(std::get<service::station_event>(r2->entry), e);
  rest.remove_prefix(r2->size);
  auto r3 = service::store::decode_record(rest);
  ASSERT_TRUE(r3);
  const auto& s2 = std::get<service::setup_record>(r3->entry);
  expect_same_but_residuals(s2, s);
  EXPECT_EQ(s2.residuals_json, s.residuals_json);
  EXPECT_EQ(s2.face_json, s.face_json);
  rest.remove_prefix(r3->size);
  EXPECT_TRUE(rest.empty());
}

TEST(JournalCodec, FixesOfEarlierReleasesAreReadWithoutGeodeticPosition) {
  // An earlier release wrote type 1: this release's type 4 body without the last three doubles.
  const auto f = make_fix("st-1", 9);
  std::string current;
  service::store::encode_record(f, current);
  EXPECT_EQ(static_cast<std::uint8_t>(current[8]),
            static_cast<std::uint8_t>(service::store::record_type::fix_geodetic));
  std::string body = current.substr(8, current.size() - 8 - 24);
  body[0] = static_cast<char>(service::store::record_type::fix);
  std::string old(8, '\0');
  const auto put = [&old](std::size_t at, std::uint32_t v) {
    for (std::size_t i = 0; i < 4; ++i) old[at + i] = static_cast<char>((v >> (8 * i)) & 0xFFu);
  };
  put(0, static_cast<std::uint32_t>(body.size()));
  put(4, service::store::crc32(body));
  old += body;
  const auto decoded = service::store::decode_record(old);
  ASSERT_TRUE(decoded);
  EXPECT_EQ(decoded->size, old.size());
  auto expected = f;
  expected.geodetic = {};  // unknown: NaN, for the writer to compute
  const auto& got = std::get<service::fix>(decoded->entry);
  expect_same(got, expected);
  EXPECT_TRUE(std::isnan(got.geodetic.latitude));
  // A type 4 body cut to type 1's length is no longer a valid type 4 record.
  std::string cut = current.substr(8, current.size() - 8 - 24);
  std::string bad(8, '\0');
  for (std::size_t i = 0; i < 4; ++i) {
    bad[i] = static_cast<char>((cut.size() >> (8 * i)) & 0xFFu);
    bad[4 + i] = static_cast<char>((service::store::crc32(cut) >> (8 * i)) & 0xFFu);
  }
  EXPECT_FALSE(service::store::decode_record(bad + cut));
}

// A record of `type` around `body` (the type byte is set here): length, CRC-32, body.
std::string framed(service::store::record_type type, std::string body) {
  body[0] = static_cast<char>(type);
  std::string out(8, '\0');
  const auto put = [&out](std::size_t at, std::uint32_t v) {
    for (std::size_t i = 0; i < 4; ++i) out[at + i] = static_cast<char>((v >> (8 * i)) & 0xFFu);
  };
  put(0, static_cast<std::uint32_t>(body.size()));
  put(4, service::store::crc32(body));
  return out + body;
}

TEST(JournalCodec, SetUpsOfEarlierReleasesAreRead) {
  // This release writes type 5: type 3's payload through `quality`, the face (u32 length and
  // bytes), then the control point version and the gyro calibration (i64 each). Earlier releases
  // wrote type 3 without the face: first without the two numbers, later with them.
  const auto s = make_setup("st-1", 3);
  std::string current;
  service::store::encode_record(s, current);
  ASSERT_EQ(static_cast<std::uint8_t>(current[8]),
            static_cast<std::uint8_t>(service::store::record_type::setup_face));
  const std::string body = current.substr(8);
  const std::size_t numbers = 16;
  const std::size_t face = 4 + s.face_json.size();
  const std::string through_quality = body.substr(0, body.size() - numbers - face);
  const std::string two_numbers = body.substr(body.size() - numbers);

  const auto oldest = framed(service::store::record_type::setup, through_quality);
  const auto a = service::store::decode_record(oldest);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->size, oldest.size());
  auto expected = s;
  expected.face_json = "{}";
  expected.control_points_version = 0;  // not known
  expected.gyro_calibration = 0;        // the configured constant
  const auto& got_a = std::get<service::setup_record>(a->entry);
  expect_same_but_residuals(got_a, expected);
  EXPECT_EQ(got_a.residuals_json, s.residuals_json);
  EXPECT_EQ(got_a.face_json, "{}");

  const auto later = framed(service::store::record_type::setup, through_quality + two_numbers);
  const auto b = service::store::decode_record(later);
  ASSERT_TRUE(b);
  expected.control_points_version = s.control_points_version;
  expected.gyro_calibration = s.gyro_calibration;
  expect_same_but_residuals(std::get<service::setup_record>(b->entry), expected);
  EXPECT_EQ(std::get<service::setup_record>(b->entry).face_json, "{}");

  // A type 5 record is always whole: without its two numbers it is refused.
  EXPECT_FALSE(service::store::decode_record(
      framed(service::store::record_type::setup_face, body.substr(0, body.size() - numbers))));
  // A type 3 record with one of the two numbers only is refused.
  EXPECT_FALSE(service::store::decode_record(
      framed(service::store::record_type::setup, through_quality + two_numbers.substr(0, 8))));
}

TEST(JournalCodec, AFusedTracksFixRoundTrips) {
  for (const std::int64_t seq : {1, 2, 3}) {
    const auto f = make_target_fix("shearer-1", seq);
    std::string bytes;
    service::store::encode_record(f, bytes);
    EXPECT_EQ(static_cast<std::uint8_t>(bytes[8]),
              static_cast<std::uint8_t>(service::store::record_type::target_fix));
    const auto decoded = service::store::decode_record(bytes);
    ASSERT_TRUE(decoded);
    EXPECT_EQ(decoded->size, bytes.size());
    expect_same(std::get<service::target_fix>(decoded->entry), f);
    // Every cut is refused.
    for (std::size_t n = 0; n < bytes.size(); ++n)
      EXPECT_FALSE(service::store::decode_record(std::string_view(bytes).substr(0, n))) << n;
  }
}

TEST(JournalCodec, EveryTruncationAndEveryFlippedByteIsRejected) {
  std::string rec;
  service::store::encode_record(make_fix("st-1", 7), rec);
  ASSERT_TRUE(service::store::decode_record(rec));
  for (std::size_t n = 0; n < rec.size(); ++n)
    EXPECT_FALSE(service::store::decode_record(std::string_view(rec).substr(0, n))) << n;
  for (std::size_t i = 0; i < rec.size(); ++i) {
    std::string bad = rec;
    bad[i] = static_cast<char>(bad[i] ^ 0x5A);
    EXPECT_FALSE(service::store::decode_record(bad)) << "byte " << i;
  }
}

TEST(JournalCodec, HugeStringsAreCutSoTheRecordStaysReadable) {
  auto e = make_event("st-1", 1);
  e.reason.assign(5u << 20, 'x');  // a 5 MiB reason (a runaway instrument reply)
  e.from_state = e.state = e.role = e.reason;
  std::string bytes;
  service::store::encode_record(e, bytes);
  const auto rec = service::store::decode_record(bytes);
  ASSERT_TRUE(rec);
  const auto& back = std::get<service::station_event>(rec->entry);
  EXPECT_EQ(back.reason, std::string(service::store::max_journal_string, 'x'));
  EXPECT_EQ(back.station, "st-1");
}

TEST(Journal, AppendsAreReadBackInOrderAfterReopen) {
  temp_dir dir;
  std::vector<service::fix> fixes;
  for (int i = 1; i <= 10; ++i) fixes.push_back(make_fix("st-1", i));
  const std::vector events{make_event("st-1", 0), make_event("st-1", 1)};
  const std::vector setups{make_setup("st-1", 1)};
  {
    journal j(dir.path());
    j.append(fixes, events, setups);
    EXPECT_TRUE(j.dirty());
    j.sync();
    EXPECT_FALSE(j.dirty());
    EXPECT_EQ(j.stats().records, 13u);
    EXPECT_EQ(j.stats().synced, 13u);
  }
  const auto segs = segments_in(dir.path());
  ASSERT_EQ(segs.size(), 1u);
  const auto c = service::store::read_segment(segs[0]);
  ASSERT_EQ(c.entries.size(), 13u);
  EXPECT_EQ(c.ignored_bytes, 0u);
  for (std::size_t i = 0; i < 10; ++i) expect_same(std::get<service::fix>(c.entries[i]), fixes[i]);
  expect_same(std::get<service::station_event>(c.entries[11]), events[1]);
  journal reopened(dir.path());
  EXPECT_EQ(reopened.stats().records, 13u);
  EXPECT_EQ(reopened.stats().segments, 1u);
}

TEST(Journal, TornTailIsIgnoredAtEveryCut) {
  temp_dir dir;
  std::vector<service::fix> fixes;
  for (int i = 1; i <= 5; ++i) fixes.push_back(make_fix("st-1", i));
  {
    journal j(dir.path());
    j.append(fixes);
  }
  const fs::path seg = segments_in(dir.path()).at(0);
  const std::string whole = read_all(seg);
  std::string last;
  service::store::encode_record(fixes.back(), last);
  const std::size_t four = whole.size() - last.size();
  for (std::size_t cut = four; cut < whole.size(); ++cut) {
    write_all(seg, whole.substr(0, cut));
    const auto c = service::store::read_segment(seg);
    ASSERT_EQ(c.entries.size(), 4u) << cut;
    EXPECT_EQ(c.valid_bytes, four);
    EXPECT_EQ(c.ignored_bytes, cut - four);
  }
  write_all(seg, whole + std::string("\x13\x00\x00\x00garbage after the records", 29));
  EXPECT_EQ(service::store::read_segment(seg).entries.size(), 5u);
  write_all(seg, whole.substr(0, 5));  // even the header torn
  EXPECT_EQ(service::store::read_segment(seg).entries.size(), 0u);
}

TEST(Journal, NeverAppendsToASegmentOfAnEarlierRun) {
  temp_dir dir;
  { journal(dir.path()).append(std::vector{make_fix("st-1", 1)}); }
  const std::string before = read_all(segments_in(dir.path()).at(0));
  { journal(dir.path()).append(std::vector{make_fix("st-1", 2)}); }
  const auto segs = segments_in(dir.path());
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_EQ(read_all(segs[0]), before);
}

TEST(Journal, RotateReturnsClosedSegmentsAndRemoveCutsThem) {
  temp_dir dir;
  journal j(dir.path());
  j.append(std::vector{make_fix("st-1", 1), make_fix("st-1", 2)});
  const auto first = j.rotate();
  ASSERT_EQ(first.size(), 1u);
  j.append(std::vector{make_fix("st-1", 3)});
  const auto both = j.rotate();
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0], first[0]);
  j.remove(both[0]);
  EXPECT_EQ(j.stats().records, 1u);
  EXPECT_EQ(j.stats().segments, 1u);
  EXPECT_FALSE(fs::exists(both[0]));
  j.remove(both[1]);
  EXPECT_EQ(j.stats().records, 0u);
  EXPECT_TRUE(segments_in(dir.path()).empty());
}

TEST(Journal, LargeAppendsRollOverToNewSegments) {
  temp_dir dir;
  journal j(dir.path(), 2000);
  for (int i = 1; i <= 40; ++i) j.append(std::vector{make_fix("st-1", i)});
  j.sync();
  const auto segs = segments_in(dir.path());
  EXPECT_GT(segs.size(), 2u);
  std::size_t n = 0;
  std::int64_t expect = 1;
  for (const auto& s : segs)
    for (const auto& e : service::store::read_segment(s).entries) {
      EXPECT_EQ(std::get<service::fix>(e).seq, expect++);
      ++n;
    }
  EXPECT_EQ(n, 40u);
}

TEST(Journal, SecondUserOfTheDirectoryIsRefused) {
  temp_dir dir;
  journal j(dir.path());
  EXPECT_THROW(journal(dir.path()), std::runtime_error);
}

// The open descriptors of this process.
std::size_t open_fds() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

// A directory the journal cannot read (here a segment that is a symbolic link to itself) is
// refused, and the refusal closes what it opened: the lock is free again once the segment is
// gone, and no descriptor is left behind.
TEST(Journal, ARefusedDirectoryClosesEverythingItOpened) {
  temp_dir dir;
  const auto loop = dir.path() / "segment-0000000000000001.jnl";
  fs::create_symlink(loop, loop);
  const auto before = open_fds();
  EXPECT_THROW(journal(dir.path()), std::exception);
  EXPECT_EQ(open_fds(), before);
  fs::remove(loop);
  EXPECT_NO_THROW(journal(dir.path())) << "the failed open kept the directory's lock";
}

TEST(Journal, MaxSeqPerStationSurvivesReopen) {
  temp_dir dir;
  {
    journal j(dir.path());
    j.append(std::vector{make_fix("A", 5), make_fix("A", 9), make_fix("A", 7), make_fix("B", 2)});
  }
  journal j(dir.path());
  EXPECT_EQ(j.max_seq("A"), 9);
  EXPECT_EQ(j.max_seq("B"), 2);
  EXPECT_FALSE(j.max_seq("C"));
}

}  // namespace
}  // namespace gyrorts::store_test
