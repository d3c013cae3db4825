// writer_test.cpp: the fix writer against a real PostgreSQL: every column round trip, the PostGIS
// point, duplicates ignored, queue overflow and journal-only operation, torn journal tails,
// max_seq across database, journal and ceiling, and an SRID that does not match.
#include "service/store/fix_writer.hpp"
#include "service/store/journal.hpp"
#include "service/store/queries.hpp"
#include "tests/store/record_equality.hpp"
#include "tests/store/test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace gyrorts::store_test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using service::store::fix_writer;
using service::store::writer_options;

constexpr int srid = 4549;  // CGCS2000 / 3-degree Gauss-Kruger CM 120E

class Writer : public ::testing::Test {
 protected:
  void SetUp() override { migrate(db.url()); }
  writer_options options(std::string url) const {
    writer_options o;
    o.db_url = std::move(url);
    o.journal_dir = journal.path();
    o.srid = srid;
    o.batch_interval = 20ms;
    o.reconnect_interval = 100ms;
    return o;
  }
  writer_options options() const { return options(db.url()); }
  std::string count_summary() const {  // count, distinct seqs, min, max
    return query_value(
        db.url(),
        "SELECT count(*) || ' ' || count(DISTINCT seq) || ' ' || coalesce(min(seq), 0)"
        " || ' ' || coalesce(max(seq), 0) FROM fixes");
  }
  scratch_db db;
  temp_dir journal;
};

TEST_F(Writer, EveryColumnRoundTrips) {
  std::vector<service::fix> fixes{make_fix("st-1", 1), make_fix("st-1", 2), make_fix("st-2", 3)};
  fixes[1].quality = 0xFFFFFFFFu;      // every flag bit survives
  fixes[2].station = "st-\xC3\xA9-2";  // UTF-8 ids survive
  std::vector events{make_event("st-1", 0), make_event("st-1", 1), make_event("st-1", 2)};
  std::vector setups{make_setup("st-1", 1), make_setup("st-1", 2)};
  {
    fix_writer w(options());
    for (const auto& f : fixes) w.submit(f);
    for (const auto& e : events) w.submit(e);
    for (const auto& s : setups) w.submit(s);
    ASSERT_TRUE(w.wait_idle(10s));
    const auto st = w.stats();
    EXPECT_EQ(st.rows_committed, 3u);
    EXPECT_EQ(st.events_committed, 3u);
    EXPECT_EQ(st.setups_committed, 2u);
    EXPECT_TRUE(st.db_up);
    EXPECT_EQ(st.journal_appended, 0u);
  }
  service::store::query_client q(db.url());
  for (const auto& f : fixes) {
    const auto got = q.fixes_since(f.station, f.seq - 1, 1);
    ASSERT_EQ(got.size(), 1u);
    expect_same(got[0], f);
    // The point: x = easting, y = northing, z = height, in the configured SRID.
    EXPECT_EQ(query_value(db.url(),
                          "SELECT (ST_X(geom) = easting AND ST_Y(geom) = northing AND"
                          " ST_Z(geom) = height AND ST_SRID(geom) = " +
                              std::to_string(srid) +
                              ")::text FROM fixes WHERE seq = " + std::to_string(f.seq)),
              "true");
  }
  const auto got_events = q.events("st-1", 10);
  ASSERT_EQ(got_events.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) expect_same(got_events[i], events[i]);
  const auto got_setups = q.setups(std::string("st-1"));
  ASSERT_EQ(got_setups.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    expect_same_but_residuals(got_setups[i], setups[i]);
    EXPECT_EQ(nlohmann::json::parse(got_setups[i].residuals_json),
              nlohmann::json::parse(setups[i].residuals_json));
  }
  EXPECT_EQ(query_value(db.url(), "SELECT srid FROM geometry_columns WHERE f_table_name='fixes'"),
            std::to_string(srid));
}

TEST_F(Writer, TimesAreFlooredToMicroseconds) {
  auto f = make_fix("st-1", 1);
  const auto exact = f.measured_at;
  f.measured_at = exact + 999ns;
  f.received_at = exact - 1ns;  // floors to the microsecond before
  {
    fix_writer w(options());
    w.submit(f);
    ASSERT_TRUE(w.wait_idle(10s));
  }
  const auto got = service::store::query_client(db.url()).fixes_since("st-1", 0, 10);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].measured_at, exact);
  EXPECT_EQ(got[0].received_at, exact - 1us);
}

TEST_F(Writer, RowsSentAgainAreIgnored) {
  fix_writer w(options());
  for (int i = 1; i <= 100; ++i) w.submit(make_fix("st-1", i));
  ASSERT_TRUE(w.wait_idle(10s));
  for (int i = 1; i <= 150; ++i) w.submit(make_fix("st-1", i));
  ASSERT_TRUE(w.wait_idle(10s));
  const auto st = w.stats();
  EXPECT_EQ(st.rows_committed, 150u);
  EXPECT_EQ(st.rows_duplicate, 100u);
  EXPECT_EQ(count_summary(), "150 150 1 150");
}

TEST_F(Writer, AFullQueueSpillsToTheJournalAndNothingIsLost) {
  auto o = options();
  o.queue_capacity = 16;
  o.batch_rows = 8;
  fix_writer w(o);
  for (int i = 1; i <= 5000; ++i) w.submit(make_fix("st-1", i));
  ASSERT_TRUE(w.wait_idle(60s));
  const auto st = w.stats();
  EXPECT_GT(st.overflowed, 0u);
  EXPECT_EQ(st.rows_committed + st.rows_replayed, 5000u);
  EXPECT_EQ(st.lost, 0u);
  EXPECT_EQ(count_summary(), "5000 5000 1 5000");
}

TEST_F(Writer, WithoutADatabaseEverythingWaitsInTheJournal) {
  {
    fix_writer w(options(""));
    for (int i = 1; i <= 300; ++i) w.submit(make_fix("st-1", i));
    w.submit(make_event("st-1", 1));
    w.submit(make_setup("st-1", 1));
    w.stop();
    EXPECT_EQ(w.stats().journal_records, 302u);
    EXPECT_EQ(w.stats().journal_synced, 302u);
  }
  EXPECT_EQ(count_summary(), "0 0 0 0");
  fix_writer w(options());
  ASSERT_TRUE(w.wait_idle(20s));
  EXPECT_EQ(w.stats().rows_replayed, 300u);
  EXPECT_EQ(count_summary(), "300 300 1 300");
  EXPECT_EQ(query_value(db.url(), "SELECT count(*) FROM events"), "1");
  EXPECT_EQ(query_value(db.url(), "SELECT count(*) FROM setups"), "1");
  EXPECT_EQ(w.stats().journal_bytes, 0u);
}

TEST_F(Writer, FusedTracksFixesReachTheirTableThroughTheJournal) {
  {
    fix_writer w(options(""));  // no database: into the journal
    for (int i = 1; i <= 30; ++i) w.submit(make_target_fix("shearer-1", i));
    w.stop();
    EXPECT_EQ(w.stats().journal_records, 30u);
  }
  EXPECT_EQ(query_value(db.url(), "SELECT count(*) FROM target_track"), "0");
  fix_writer w(options());
  for (int i = 31; i <= 40; ++i) w.submit(make_target_fix("shearer-1", i));
  w.submit(make_target_fix("shearer-1", 40));  // sent again: ignored
  ASSERT_TRUE(w.wait_idle(20s));
  EXPECT_EQ(query_value(db.url(), "SELECT count(*) FROM target_track"), "40");
  // The geometry is the grid position in the configured SRID; the stations array keeps its
  // quotes, backslashes and commas.
  EXPECT_EQ(query_value(db.url(),
                        "SELECT ST_SRID(geom) || ' ' || round(ST_X(geom)::numeric, 3) || ' ' ||"
                        " round(ST_Y(geom)::numeric, 3) FROM target_track WHERE seq = 1"),
            "4549 500400.125 3800100.251");
  EXPECT_EQ(query_value(db.url(), "SELECT stations[2] FROM target_track WHERE seq = 1"),
            "st \"2\", with \\ and ,");
  EXPECT_EQ(w.stats().journal_bytes, 0u);
}

TEST_F(Writer, ATornJournalTailIsIgnoredAndTheRestReplayed) {
  {
    service::store::journal j(journal.path());
    std::vector<service::fix> fixes;
    for (int i = 1; i <= 100; ++i) fixes.push_back(make_fix("st-1", i));
    j.append(fixes);
  }
  fs::path seg;
  for (const auto& e : fs::directory_iterator(journal.path()))
    if (e.path().extension() == ".jnl") seg = e.path();
  std::string last;
  service::store::encode_record(make_fix("st-1", 100), last);
  fs::resize_file(seg, fs::file_size(seg) - last.size() / 2);  // crash mid-write of record 100
  fix_writer w(options());
  ASSERT_TRUE(w.wait_idle(20s));
  EXPECT_EQ(count_summary(), "99 99 1 99");
  EXPECT_EQ(w.stats().journal_ignored_bytes, last.size() - last.size() / 2);
  EXPECT_FALSE(fs::exists(seg));
}

TEST_F(Writer, MaxSeqConsidersDatabaseJournalAndCeiling) {
  auto o = options();
  o.seq_reserve = 1000;
  {
    fix_writer w(o);
    for (int i = 1; i <= 50; ++i) w.submit(make_fix("st-1", i));
    ASSERT_TRUE(w.wait_idle(10s));
    EXPECT_EQ(w.max_seq("st-1"), 50);
    EXPECT_EQ(w.max_seq("st-9"), 0);
  }
  std::int64_t ceiling = 0;
  auto down = o;
  down.db_url = "postgresql://postgres@127.0.0.1:1/unreachable";
  {
    fix_writer w(down);
    // The database is down: the ceiling, made durable before each commit, stands in for it: at
    // least the highest committed seq, at most one reserve above it.
    ceiling = w.max_seq("st-1");
    EXPECT_GE(ceiling, 50);
    EXPECT_LE(ceiling, 1050);
    for (std::int64_t i = ceiling + 1; i <= ceiling + 10; ++i) w.submit(make_fix("st-1", i));
    EXPECT_EQ(w.max_seq("st-1"), ceiling + 10);
  }
  fix_writer w(o);  // the journal still holds the ten until the replay
  EXPECT_EQ(w.max_seq("st-1"), ceiling + 10);
  ASSERT_TRUE(w.wait_idle(10s));
  EXPECT_EQ(w.max_seq("st-1"), ceiling + 10);
  EXPECT_EQ(count_summary(), "60 60 1 " + std::to_string(ceiling + 10));
}

TEST_F(Writer, AnSridThatDoesNotMatchStoredFixesKeepsThemInTheJournal) {
  {
    fix_writer w(options());
    w.submit(make_fix("st-1", 1));
    ASSERT_TRUE(w.wait_idle(10s));
  }
  auto other = options();
  other.srid = 4547;
  {
    fix_writer w(other);
    w.submit(make_fix("st-1", 2));
    EXPECT_FALSE(w.wait_idle(500ms));
    const auto st = w.stats();
    EXPECT_FALSE(st.db_up);
    EXPECT_NE(st.last_error.find("SRID 4549"), std::string::npos) << st.last_error;
    EXPECT_NE(st.last_error.find("SRID 4547"), std::string::npos) << st.last_error;
  }
  fix_writer w(options());
  ASSERT_TRUE(w.wait_idle(10s));
  EXPECT_EQ(count_summary(), "2 2 1 2");
}

TEST_F(Writer, BadBytesInTextDoNotBlockTheBatch) {
  auto e = make_event("st-1", 1);
  e.reason = std::string("instrument said \xFF\xFE") + " and a NUL " + '\0' + " here";
  {
    fix_writer w(options());
    w.submit(e);
    w.submit(make_fix("st-1", 1));
    ASSERT_TRUE(w.wait_idle(10s));
  }
  EXPECT_EQ(count_summary(), "1 1 1 1");
  EXPECT_EQ(query_value(db.url(), "SELECT reason FROM events"),
            "instrument said \xEF\xBF\xBD\xEF\xBF\xBD and a NUL \xEF\xBF\xBD here");
}

TEST_F(Writer, MetricsNameTheFigures) {
  fix_writer w(options());
  w.submit(make_fix("st-1", 1));
  ASSERT_TRUE(w.wait_idle(10s));
  const std::string text = service::store::metrics_text(w.stats());
  EXPECT_NE(text.find("gyrorts_store_db_up 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("gyrorts_store_fixes_committed_total 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("gyrorts_store_journal_records 0\n"), std::string::npos) << text;
}

}  // namespace
}  // namespace gyrorts::store_test
