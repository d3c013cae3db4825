// codec_test.cpp: byte-exact tests of GeoCOM messages, value encodings, CRC-16/ARC and the framer.
#include "drivers/geocom/codec.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace gyrorts::geocom {
namespace {

// A table-driven CRC-16/ARC, written independently of the codec's bitwise loop.
std::uint16_t reference_crc(std::string_view bytes) {
  std::array<std::uint16_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xA001u : c >> 1;
    table[i] = static_cast<std::uint16_t>(c);
  }
  unsigned crc = 0;
  for (char ch : bytes) crc = (crc >> 8) ^ table[(crc ^ static_cast<unsigned char>(ch)) & 0xFFu];
  return static_cast<std::uint16_t>(crc);
}

TEST(Crc16Arc, PublishedExampleAndCheckValue) {
  EXPECT_EQ(crc16_arc("%R1P,0,11:0"), 22896);  // the GeoCOM manual's example (issue 4)
  EXPECT_EQ(crc16_arc("123456789"), 0xBB3D);   // the catalogued check value of CRC-16/ARC
  EXPECT_EQ(crc16_arc(""), 0);
}

TEST(Crc16Arc, MatchesTableDrivenReference) {
  for (std::string_view s : {"%R1Q,2167,7:1000,1", "%R1P,0,32767:1285,0.5,1.5", "x", "\r\n"}) {
    EXPECT_EQ(crc16_arc(s), reference_crc(s)) << s;
  }
}

TEST(Messages, EncodeRequestWithAndWithoutTrid) {
  EXPECT_EQ(encode_request({2167, std::nullopt, {"1000", "1"}}), "%R1Q,2167:1000,1\r\n");
  EXPECT_EQ(encode_request({0, std::nullopt, {}}), "%R1Q,0:\r\n");
  EXPECT_EQ(encode_request({9013, 42, {}}), "%R1Q,9013,42:\r\n");
}

TEST(Messages, EncodeReply) {
  EXPECT_EQ(encode_reply({0, std::nullopt, 0, {}}), "%R1P,0,0:0\r\n");
  EXPECT_EQ(encode_reply({0, 11, 1285, {"0.5", "1.25"}}), "%R1P,0,11:1285,0.5,1.25\r\n");
}

TEST(Messages, CrcFieldPlacedAfterTridAndCoveringTheRest) {
  EXPECT_EQ(encode_reply({0, 11, 0, {}}, true), "%R1P,0,11,22896:0\r\n");
  const std::string req = encode_request({2167, 7, {"1000", "1"}}, true);
  const std::string expected_crc = std::to_string(reference_crc("%R1Q,2167,7:1000,1"));
  EXPECT_EQ(req, "%R1Q,2167,7," + expected_crc + ":1000,1\r\n");
  // No trid given: the CRC needs one in front of it, so trid 0 is written.
  EXPECT_EQ(encode_reply({0, std::nullopt, 0, {}}, true),
            "%R1P,0,0," + std::to_string(reference_crc("%R1P,0,0:0")) + ":0\r\n");
}

TEST(Messages, ParseReplyWithCrcOnAndOff) {
  auto plain = parse_reply("%R1P,0,11:0");
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->trid, 11);
  auto with_crc = parse_reply("%R1P,0,11,22896:0\r\n");
  ASSERT_TRUE(with_crc);
  EXPECT_EQ(*with_crc, *plain);
  auto bad = parse_reply("%R1P,0,11,22897:0");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error(), client_errc::crc_mismatch);
  // One byte of the covered text changed: the CRC no longer matches.
  EXPECT_EQ(parse_reply("%R1P,0,12,22896:0").error(), client_errc::crc_mismatch);
}

TEST(Messages, ParseRequestRoundTrip) {
  const request original{9027, 123, {"1.5", "0.25", "1", "0", "0"}};
  for (bool crc : {false, true}) {
    auto parsed = parse_request(encode_request(original, crc));
    ASSERT_TRUE(parsed) << parsed.error().message();
    EXPECT_EQ(*parsed, original);
  }
  auto no_params = parse_request("\n%R1Q,5004:\r\n");  // a leading LF is allowed
  ASSERT_TRUE(no_params);
  EXPECT_EQ(no_params->rpc, 5004u);
  EXPECT_FALSE(no_params->trid);
  EXPECT_TRUE(no_params->params.empty());
}

TEST(Messages, ParseReplyKeepsParamsRaw) {
  auto r = parse_reply("%R1P,0,0:0,\"TS30, \\\"R1000\\\"\",'0AFF',-1.5e-3");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->params.size(), 3u);
  EXPECT_EQ(r->params[0], "\"TS30, \\\"R1000\\\"\"");
  EXPECT_EQ(r->params[1], "'0AFF'");
  EXPECT_EQ(r->params[2], "-1.5e-3");
}

TEST(Messages, RejectsMalformedLines) {
  struct bad_case {
    std::string_view line;
    client_errc expected;
  };
  const bad_case cases[] = {
      {"", client_errc::not_geocom},
      {"%R1Q,0:", client_errc::not_geocom},  // a request is not a reply
      {"R1P,0,0:0", client_errc::not_geocom},
      {"%R1P,0,0", client_errc::malformed},        // no colon
      {"%R1P,0,0:", client_errc::malformed},       // no rc
      {"%R1P,x,0:0", client_errc::malformed},      // rc_com not a number
      {"%R1P,0,32768:0", client_errc::malformed},  // trid beyond 0..32767
      {"%R1P,0,1,2,3:0", client_errc::malformed},  // too many header fields
      {"%R1P,0,0:0,,1", client_errc::malformed},   // empty parameter
      {"%R1P,0,0:0,1,", client_errc::malformed},   // trailing comma
      {"%R1P,0,0:0,\"open", client_errc::malformed},
      {"%R1P,0,0:-1", client_errc::malformed},
      {"%R1P,0,,0:0", client_errc::malformed},
  };
  for (const auto& c : cases) {
    auto r = parse_reply(c.line);
    ASSERT_FALSE(r) << c.line;
    EXPECT_EQ(r.error(), c.expected) << c.line;
  }
}

TEST(Values, DoublesRoundTripWithShortestDigits) {
  EXPECT_EQ(encode_double(0.1), "0.1");
  EXPECT_EQ(encode_double(-2.5), "-2.5");
  EXPECT_EQ(encode_double(100.0), "100");
  EXPECT_EQ(encode_double(1e-7), "0.0000001");
  // 0.2 arcsec = 9.7e-7 rad: six decimals would lose it; the codec keeps every digit.
  const double tiny = 0.2 / 206264.80624709636;
  EXPECT_EQ(*decode_double(encode_double(tiny)), tiny);
  for (double x : {3.141592653589793, 1.5707963267948966, 6.283185307179586, 123.456789012345,
                   std::nextafter(1.0, 2.0), 1e-300, std::numeric_limits<double>::max()}) {
    const std::string text = encode_double(x);
    EXPECT_EQ(text.find('e'), std::string::npos) << text;
    auto back = decode_double(text);
    ASSERT_TRUE(back) << text;
    EXPECT_EQ(*back, x) << text;
  }
  EXPECT_THROW((void)encode_double(std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
}

TEST(Values, DecodeDoubleAcceptsExponentRejectsJunk) {
  EXPECT_EQ(*decode_double("1.5e-3"), 0.0015);
  EXPECT_EQ(*decode_double("-0.25"), -0.25);
  EXPECT_EQ(*decode_double("42"), 42.0);
  for (std::string_view bad : {"", "nan", "inf", "-inf", "1.5x", " 1", "+1", "1,5", "\"1\""}) {
    EXPECT_FALSE(decode_double(bad)) << bad;
  }
}

TEST(Values, LongsAndBooleans) {
  EXPECT_EQ(encode_long(-17), "-17");
  EXPECT_EQ(*decode_long("2147483647"), 2147483647);
  EXPECT_EQ(*decode_long("-5"), -5);
  EXPECT_FALSE(decode_long("1.0"));
  EXPECT_FALSE(decode_long(""));
  EXPECT_EQ(encode_bool(true), "1");
  EXPECT_EQ(encode_bool(false), "0");
  EXPECT_TRUE(*decode_bool("1"));
  EXPECT_FALSE(*decode_bool("0"));
  EXPECT_FALSE(decode_bool("2"));
  EXPECT_FALSE(decode_bool("true"));
}

TEST(Values, StringsWithEscapes) {
  EXPECT_EQ(encode_string("TS30"), "\"TS30\"");
  EXPECT_EQ(encode_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(encode_string(std::string("x\ny\0", 4)), "\"x\\x0Ay\\x00\"");
  for (std::string s : {std::string("plain"), std::string("with, comma"), std::string("\"\\\""),
                        std::string("\x01\x7F\xC3\xA9", 4)}) {
    auto back = decode_string(encode_string(s));
    ASSERT_TRUE(back) << s;
    EXPECT_EQ(*back, s);
  }
  EXPECT_EQ(*decode_string("\"tab\\there\""), "tab\there");
  for (std::string_view bad : {"TS30", "\"", "\"a\"b\"", "\"bad\\q\"", "\"\\x4\"", "\"end\\\""}) {
    EXPECT_FALSE(decode_string(bad)) << bad;
  }
}

TEST(Values, HexBytes) {
  const std::vector<std::uint8_t> bytes{0x0A, 0xFF, 0x00, 0x7B};
  EXPECT_EQ(encode_hex(bytes), "'0AFF007B'");
  EXPECT_EQ(*decode_hex("'0aff007b'"), bytes);
  EXPECT_TRUE(decode_hex("''")->empty());
  for (std::string_view bad : {"0A", "'0'", "'0G'", "'0A", "\"0A\""}) {
    EXPECT_FALSE(decode_hex(bad)) << bad;
  }
}

std::vector<result<std::string>> drain(line_framer& framer) {
  std::vector<result<std::string>> out;
  while (auto line = framer.next()) out.push_back(std::move(*line));
  return out;
}

TEST(Framer, OneByteAtATime) {
  const std::string stream = "%R1P,0,3:0,1.5\r\n%R1P,0,4:1285,2\r\n";
  line_framer framer;
  std::vector<result<std::string>> lines;
  for (char c : stream) {
    framer.feed(std::string_view(&c, 1));
    for (auto& l : drain(framer)) lines.push_back(std::move(l));
  }
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(*lines[0], "%R1P,0,3:0,1.5");
  EXPECT_EQ(*lines[1], "%R1P,0,4:1285,2");
  EXPECT_EQ(framer.pending(), 0u);
}

TEST(Framer, TwoRepliesInOneRead) {
  line_framer framer;
  framer.feed("%R1P,0,1:0\r\n%R1P,0,2:0,7\r\n%R1P,0,3");
  auto lines = drain(framer);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(*lines[0], "%R1P,0,1:0");
  EXPECT_EQ(*lines[1], "%R1P,0,2:0,7");
  EXPECT_EQ(framer.pending(), std::string_view("%R1P,0,3").size());
}

TEST(Framer, SkipsGarbageLeadingLfAndBareLf) {
  line_framer framer;
  framer.feed("\n\x00\xFF noise\r\n");
  framer.feed("junk%R1P,0,0:0\r\n\n%R1Q,0:\n");  // a line may end with LF alone
  auto lines = drain(framer);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(*lines[0], "%R1P,0,0:0");
  EXPECT_EQ(*lines[1], "%R1Q,0:");
}

TEST(Framer, OverLongLineIsOneErrorAndMemoryStaysBounded) {
  constexpr std::size_t limit = 64 * 1024;
  line_framer framer;
  const std::string chunk(4096, 'x');
  std::size_t worst = 0;
  for (int i = 0; i < 64; ++i) {  // 256 KiB without a line end
    framer.feed(chunk);
    worst = std::max(worst, framer.pending());
  }
  EXPECT_LE(worst, limit);
  framer.feed("still junk\r\n%R1P,0,0:0\r\n");
  auto lines = drain(framer);
  ASSERT_EQ(lines.size(), 2u);
  ASSERT_FALSE(lines[0]);
  EXPECT_EQ(lines[0].error(), client_errc::line_too_long);
  ASSERT_TRUE(lines[1]);
  EXPECT_EQ(*lines[1], "%R1P,0,0:0");
}

TEST(Framer, LineAtTheLimitPasses) {
  line_framer framer(32);
  const std::string ok = "%R1P,0,0:0," + std::string(32 - 11, '1');  // exactly 32 bytes
  framer.feed(ok + "\n");
  framer.feed(ok + "1\n");  // 33 bytes
  auto lines = drain(framer);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(*lines[0], ok);
  EXPECT_EQ(lines[1].error(), client_errc::line_too_long);
}

}  // namespace
}  // namespace gyrorts::geocom
