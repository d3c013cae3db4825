// transaction_test.cpp: byte-level tests of the GeoCOM client's protocol state (transaction_core).
#include "drivers/geocom/transaction.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace gyrorts::geocom {
namespace {

// Requests as the tests send them; the core gives them their trid.
request null_proc() {
  return request{0, std::nullopt, {}};
}
request instrument_name() {
  return request{5004, std::nullopt, {}};
}

// Expected replies, written out as the wire format defines them (docs/geocom.md).
reply answer(std::optional<std::uint16_t> trid, std::vector<std::string> params = {}, int rc = 0) {
  return reply{0, trid, rc, std::move(params)};
}

TEST(TransactionCore, RequestsAreNumberedFromZero) {
  transaction_core core;
  EXPECT_FALSE(core.in_call());
  EXPECT_EQ(core.start(instrument_name()), "%R1Q,5004,0:\r\n");
  EXPECT_TRUE(core.in_call());
  EXPECT_EQ(core.last_trid(), 0);
  ASSERT_EQ(core.feed("%R1P,0,0:0,\"TS60\"\r\n"), answer(0, {"\"TS60\""}));
  EXPECT_FALSE(core.in_call());
  // A trid the caller put in the request is replaced by the core's own.
  EXPECT_EQ(core.start(request{2167, 77, {"1000", "1"}}), "%R1Q,2167,1:1000,1\r\n");
  EXPECT_EQ(core.last_trid(), 1);
}

TEST(TransactionCore, CrcFieldWhenConfigured) {
  // CRC-16/ARC of "%R1Q,5004,0:" is 62302, of "%R1Q,2167,1:1000,1" 39494 (worked out apart from
  // the codec, with the published algorithm); the field follows the trid.
  transaction_core core(true);
  EXPECT_EQ(core.start(instrument_name()), "%R1Q,5004,0,62302:\r\n");
  // CRC of "%R1P,0,0:0,\"TS60\"" is 27450: a reply with the right one is accepted.
  ASSERT_EQ(core.feed("%R1P,0,0,27450:0,\"TS60\"\r\n"), answer(0, {"\"TS60\""}));
  EXPECT_EQ(core.start(request{2167, std::nullopt, {"1000", "1"}}), "%R1Q,2167,1,39494:1000,1\r\n");
  // A wrong CRC (the CRC of "%R1P,0,1:0,1000" is 40123) is rejected and the call goes on.
  EXPECT_EQ(core.feed("%R1P,0,1,40124:0,1000\r\n"), std::nullopt);
  EXPECT_EQ(core.lines_rejected(), 1u);
  EXPECT_TRUE(core.in_call());
  ASSERT_EQ(core.feed("%R1P,0,1,40123:0,1000\r\n"), answer(1, {"1000"}));
}

TEST(TransactionCore, NoCrcFieldByDefaultButReceivedOnesAreChecked) {
  transaction_core core;
  EXPECT_EQ(core.start(instrument_name()), "%R1Q,5004,0:\r\n");
  EXPECT_EQ(core.feed("%R1P,0,0,27451:0,\"TS60\"\r\n"), std::nullopt);
  EXPECT_EQ(core.lines_rejected(), 1u);
  ASSERT_EQ(core.feed("%R1P,0,0,27450:0,\"TS60\"\r\n"), answer(0, {"\"TS60\""}));
}

TEST(TransactionCore, ReplySplitAtEveryByteBoundary) {
  const std::string wire = "%R1P,0,0:0,1.25,1.5\r\n";
  const reply expected = answer(0, {"1.25", "1.5"});
  // Three pieces, cut at every pair of positions (empty pieces included).
  for (std::size_t i = 0; i <= wire.size(); ++i) {
    for (std::size_t j = i; j <= wire.size(); ++j) {
      transaction_core core;
      core.start(null_proc());
      const std::string first = wire.substr(0, i);
      const std::string second = wire.substr(i, j - i);
      const std::string third = wire.substr(j);
      auto a = core.feed(first);
      auto b = core.feed(second);
      auto c = core.feed(third);
      // The reply comes out with the piece that holds its LF (the last byte), and only then.
      const bool lf_in_first = i == wire.size();
      const bool lf_in_second = !lf_in_first && j == wire.size();
      EXPECT_EQ(a.has_value(), lf_in_first) << i << " " << j;
      EXPECT_EQ(b.has_value(), lf_in_second) << i << " " << j;
      EXPECT_EQ(c.has_value(), !lf_in_first && !lf_in_second) << i << " " << j;
      const auto& got = a ? a : b ? b : c;
      ASSERT_TRUE(got) << i << " " << j;
      EXPECT_EQ(*got, expected) << i << " " << j;
      EXPECT_EQ(core.stale_discarded(), 0u);
      EXPECT_EQ(core.lines_rejected(), 0u);
      EXPECT_FALSE(core.in_call());
    }
  }
}

TEST(TransactionCore, OneByteAtATime) {
  transaction_core core;
  core.start(null_proc());
  const std::string wire = "%R1P,0,0:1285,0.5,1.5\r\n";
  for (std::size_t i = 0; i + 1 < wire.size(); ++i) {
    EXPECT_EQ(core.feed(wire.substr(i, 1)), std::nullopt) << i;
    EXPECT_EQ(core.pending(), i + 1);
  }
  ASSERT_EQ(core.feed("\n"), answer(0, {"0.5", "1.5"}, 1285));
  EXPECT_EQ(core.pending(), 0u);
}

TEST(TransactionCore, SeveralRepliesInOneChunk) {
  transaction_core core;
  core.start(null_proc());
  ASSERT_EQ(core.feed("%R1P,0,0:0\r\n"), answer(0));
  EXPECT_EQ(core.start(instrument_name()), "%R1Q,5004,1:\r\n");
  // An unrelated reply, ours, and one more, in one read.
  auto got = core.feed("%R1P,0,0:0\r\n%R1P,0,1:0,\"TS60\"\r\n%R1P,0,9:0\r\n");
  ASSERT_EQ(got, answer(1, {"\"TS60\""}));
  EXPECT_EQ(core.stale_discarded(), 1u);  // the trid 0 line
  // The line after ours is still buffered; the next call discards it before sending.
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,2:\r\n");
  EXPECT_EQ(core.stale_discarded(), 2u);
  EXPECT_EQ(core.feed("%R1P,0,2:0\r\n"), answer(2));
  EXPECT_EQ(core.lines_rejected(), 0u);
}

TEST(TransactionCore, StaleReplyAfterTimeoutIsDiscardedAndCounted) {
  transaction_core core;
  EXPECT_EQ(core.start(request{2107, std::nullopt, {"1"}}), "%R1Q,2107,0:1\r\n");
  EXPECT_EQ(core.feed("%R1P,0,0:0,1.2"), std::nullopt);  // part of it, then the deadline
  core.timed_out();
  EXPECT_FALSE(core.in_call());
  EXPECT_EQ(core.stale_outstanding(), 1u);

  EXPECT_EQ(core.start(request{5039, std::nullopt, {}}), "%R1Q,5039,1:\r\n");
  // The late reply ends after the next request went out: it is not the new call's.
  EXPECT_EQ(core.feed("5,1.5\r\n"), std::nullopt);
  EXPECT_EQ(core.stale_discarded(), 1u);
  EXPECT_EQ(core.stale_outstanding(), 0u);
  EXPECT_TRUE(core.in_call());
  ASSERT_EQ(core.feed("%R1P,0,1:0,87,0,0\r\n"), answer(1, {"87", "0", "0"}));
  EXPECT_EQ(core.lines_rejected(), 0u);
}

TEST(TransactionCore, LateReplyBetweenCallsIsDiscardedAtTheNextStart) {
  transaction_core core;
  core.start(null_proc());
  core.timed_out();
  // Received while no call is in progress: buffered, not a reply to anything.
  EXPECT_EQ(core.feed("%R1P,0,0:0\r\n"), std::nullopt);
  EXPECT_EQ(core.stale_discarded(), 0u);
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,1:\r\n");
  EXPECT_EQ(core.stale_discarded(), 1u);
  EXPECT_EQ(core.stale_outstanding(), 0u);
  ASSERT_EQ(core.feed("%R1P,0,1:0\r\n"), answer(1));
}

TEST(TransactionCore, LinesBufferedBeforeASendAreDiscarded) {
  transaction_core core(false, 32);
  core.start(null_proc());
  ASSERT_EQ(core.feed("%R1P,0,0:0\r\n"), answer(0));
  // After the call: a reply, garbage without "%R1" (the framer skips it), a line that frames but
  // is no reply, a line over the 32-byte limit, and the start of another line.
  EXPECT_EQ(core.feed("%R1P,0,0:0\r\nnoise\r\n%R1Pxyz\r\n%R1P,0,0:0," + std::string(30, '1') +
                      "\r\n%R1P,0,1:"),
            std::nullopt);
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,1:\r\n");
  // Every complete line that framed counts as stale (it answers nothing of this call); the
  // overlong one as rejected. The partial line stays.
  EXPECT_EQ(core.stale_discarded(), 2u);
  EXPECT_EQ(core.lines_rejected(), 1u);
  EXPECT_EQ(core.pending(), std::string("%R1P,0,1:").size());
  ASSERT_EQ(core.feed("0\r\n"), answer(1));
}

TEST(TransactionCore, GarbageLinesAreRejectedAndSkipped) {
  transaction_core core;
  core.start(null_proc());
  // No rc; a letter for rc_com; a request instead of a reply; a trid above 32767; an unterminated
  // string; a CRC that does not match (the CRC of "%R1P,0,0:0" is 18235). Lines without "%R1"
  // are dropped by the framer and not counted.
  auto got = core.feed(
      "%R1P,0,0:\r\n"
      "%R1P,x,0:0\r\n"
      "%R1Q,0,0:\r\n"
      "%R1P,0,32768:0\r\n"
      "%R1P,0,0:0,\"open\r\n"
      "%R1P,0,0,18236:0\r\n"
      "hello\r\n"
      "\r\n");
  EXPECT_EQ(got, std::nullopt);
  EXPECT_EQ(core.lines_rejected(), 6u);
  EXPECT_EQ(core.stale_discarded(), 0u);
  EXPECT_TRUE(core.in_call());
  // Bytes before "%R1" on the reply's own line are skipped too.
  ASSERT_EQ(core.feed("\x13junk%R1P,0,0,18235:0\r\n"), answer(0));
  EXPECT_EQ(core.lines_rejected(), 6u);
}

TEST(TransactionCore, TridWrapsAt32767) {
  transaction_core core;
  core.set_next_trid(32766);
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,32766:\r\n");
  ASSERT_EQ(core.feed("%R1P,0,32766:0\r\n"), answer(32766));
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,32767:\r\n");
  EXPECT_EQ(core.last_trid(), 32767);
  ASSERT_EQ(core.feed("%R1P,0,32767:0\r\n"), answer(32767));
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,0:\r\n");
  EXPECT_EQ(core.last_trid(), 0);
  ASSERT_EQ(core.feed("%R1P,0,0:0\r\n"), answer(0));
}

TEST(TransactionCore, SetNextTrid) {
  transaction_core core;
  core.set_next_trid(0);
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,0:\r\n");
  core.set_next_trid(12);
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,12:\r\n");
  EXPECT_EQ(core.last_trid(), 12);
  core.set_next_trid(40000);  // above the range: the largest trid
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,32767:\r\n");
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,0:\r\n");
}

TEST(TransactionCore, ReplyWithoutTridIsOursWhenNothingIsOutstanding) {
  transaction_core core;
  core.set_next_trid(5);
  core.start(null_proc());
  ASSERT_EQ(core.feed("%R1P,0:0,1\r\n"), answer(std::nullopt, {"1"}));
  EXPECT_EQ(core.stale_discarded(), 0u);
}

TEST(TransactionCore, ReplyWithoutTridIsStaleWhileAStaleReplyIsOutstanding) {
  transaction_core core;
  core.start(null_proc());
  core.timed_out();
  core.start(null_proc());
  core.timed_out();
  EXPECT_EQ(core.stale_outstanding(), 2u);
  core.start(null_proc());
  // Two replies without a trid may be the two late ones; the third is this call's.
  EXPECT_EQ(core.feed("%R1P,0:0,7\r\n%R1P,0:0,8\r\n"), std::nullopt);
  EXPECT_EQ(core.stale_discarded(), 2u);
  EXPECT_EQ(core.stale_outstanding(), 0u);
  ASSERT_EQ(core.feed("%R1P,0:0,9\r\n"), answer(std::nullopt, {"9"}));
}

TEST(TransactionCore, OutstandingCountNeverGoesBelowZero) {
  transaction_core core;
  core.start(null_proc());
  core.timed_out();
  core.start(null_proc());
  EXPECT_EQ(core.feed("%R1P,0,0:0\r\n%R1P,0,7:0\r\n%R1P,0,8:0\r\n"), std::nullopt);
  EXPECT_EQ(core.stale_discarded(), 3u);
  EXPECT_EQ(core.stale_outstanding(), 0u);
  // So a reply without a trid is ours again.
  ASSERT_EQ(core.feed("%R1P,0:0\r\n"), answer(std::nullopt));
}

TEST(TransactionCore, TimedOutOutsideACallChangesNothing) {
  transaction_core core;
  core.timed_out();
  EXPECT_EQ(core.stale_outstanding(), 0u);
  core.start(null_proc());
  ASSERT_EQ(core.feed("%R1P,0,0:0\r\n"), answer(0));
  core.timed_out();  // the call already has its reply
  EXPECT_EQ(core.stale_outstanding(), 0u);
}

TEST(TransactionCore, LinkLostForgetsBufferedBytesAndOutstandingReplies) {
  transaction_core core;
  core.start(null_proc());
  core.timed_out();
  core.start(null_proc());
  EXPECT_EQ(core.feed("%R1P,0,1:0,1.2"), std::nullopt);
  EXPECT_GT(core.pending(), 0u);
  core.link_lost();
  EXPECT_FALSE(core.in_call());
  EXPECT_EQ(core.pending(), 0u);
  EXPECT_EQ(core.stale_outstanding(), 0u);
  EXPECT_EQ(core.last_trid(), 1);  // the count goes on over the new connection
  // A complete line buffered before the link went down is forgotten, not counted.
  core.feed("%R1P,0,1:0\r\n");
  core.link_lost();
  EXPECT_EQ(core.start(null_proc()), "%R1Q,0,2:\r\n");
  EXPECT_EQ(core.stale_discarded(), 0u);
  // Nothing is outstanding on the new link: a reply without a trid is the call's.
  ASSERT_EQ(core.feed("%R1P,0:0\r\n"), answer(std::nullopt));
}

TEST(TransactionCore, OverlongLinesAreRejectedOnce) {
  // With a 32-byte limit: a line counts its CR, not its LF.
  const std::string at_limit = "%R1P,0,0:0,\"" + std::string(18, 'x') + "\"\r\n";  // 32 + LF
  const std::string over = "%R1P,0,0:0,\"" + std::string(19, 'x') + "\"\r\n";      // 33 + LF
  ASSERT_EQ(at_limit.size(), 33u);

  transaction_core core(false, 32);
  core.start(null_proc());
  // The long line arrives in pieces; it is one rejection, and discarded up to its LF.
  EXPECT_EQ(core.feed(over.substr(0, 20)), std::nullopt);
  EXPECT_EQ(core.feed(over.substr(20)), std::nullopt);
  EXPECT_EQ(core.lines_rejected(), 1u);
  EXPECT_TRUE(core.in_call());
  // A far longer one, in one chunk: the bytes past the limit are not kept.
  EXPECT_EQ(core.feed("%R1P,0,0:0," + std::string(1000, '1')), std::nullopt);
  EXPECT_LE(core.pending(), 32u);
  EXPECT_EQ(core.feed(std::string(1000, '1') + "\r\n"), std::nullopt);
  EXPECT_EQ(core.lines_rejected(), 2u);
  ASSERT_EQ(core.feed(at_limit), answer(0, {"\"" + std::string(18, 'x') + "\""}));
  EXPECT_EQ(core.lines_rejected(), 2u);
}

}  // namespace
}  // namespace gyrorts::geocom
