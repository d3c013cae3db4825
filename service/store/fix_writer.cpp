// fix_writer.cpp: the writer thread: batching, (re)connection, journal replay and fallback.
#include "service/store/fix_writer.hpp"

#include "service/store/db_sink.hpp"
#include "service/store/pg_util.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gyrorts::service::store {

namespace {

writer_options checked(writer_options o) {
  if (o.journal_dir.empty()) throw std::invalid_argument("fix_writer: journal_dir is required");
  if (o.batch_rows == 0 || o.queue_capacity == 0 || o.replay_rows == 0)
    throw std::invalid_argument("fix_writer: batch_rows, queue_capacity, replay_rows must be > 0");
  return o;
}

// Makes `file` (created empty, or removed) and its directory entry durable; best effort.
void sync_path(const std::filesystem::path& file, bool create) {
  if (create) {
    std::ofstream(file).put('\n');
    if (const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC); fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  } else {
    std::error_code ec;
    std::filesystem::remove(file, ec);
  }
  if (const int dfd = ::open(file.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

class fix_writer::connection_state {
 public:
  connection_state(const std::string& url, int srid, int geographic_srid)
      : conn_(connect(url, "gyrorts-writer")) {
    ensure_fixes_layout(*conn_, srid, geographic_srid);
    sink_ = std::make_unique<db_sink>(*conn_, srid);
  }
  db_sink& sink() { return *sink_; }
  pqxx::connection& connection() { return *conn_; }
  bool dropped() { return connection_dropped(*conn_); }

 private:
  std::unique_ptr<pqxx::connection> conn_;
  std::unique_ptr<db_sink> sink_;
};

fix_writer::fix_writer(writer_options options)
    : opt_(checked(std::move(options))),
      journal_(opt_.journal_dir, opt_.journal_segment_bytes),
      ceiling_(opt_.journal_dir / "seq-ceiling", opt_.seq_reserve) {
  // Both halves of the double buffer hold a full queue without reallocating: push_back is O(1)
  // (untouched pages of the reservation cost no memory).
  queue_.fixes.reserve(opt_.queue_capacity);
  // A run that ended without stop() (SIGKILL, crash) may have published seqs it never stored; so
  // until this run stops cleanly, max_seq() answers at least the durable ceiling and a restarted
  // station never gives such a seq to another fix (a gap instead of a reuse).
  const auto marker = opt_.journal_dir / "clean-stop";
  unclean_start_ =
      std::filesystem::exists(opt_.journal_dir / "seq-ceiling") && !std::filesystem::exists(marker);
  sync_path(marker, false);
  thread_ = std::thread([this] { run(); });
}

fix_writer::~fix_writer() {
  stop();
}

bool fix_writer::full_locked() const {
  return queue_.size() >= opt_.queue_capacity;
}

void fix_writer::overflow(const journal_entry& entry) {
  try {
    journal_.append(std::span<const journal_entry>(&entry, 1));
  } catch (const std::exception& e) {
    lost_.fetch_add(1);
    set_error(std::string("journal write failed, record lost: ") + e.what());
  }
}

void fix_writer::submit(service::fix f) {
  submitted_.fetch_add(1, std::memory_order_relaxed);
  std::unique_lock lk(m_);
  auto [it, inserted] = submitted_max_.try_emplace(f.station, f.seq);
  if (!inserted) it->second = std::max(it->second, f.seq);
  if (stopping_ || full_locked()) {
    lk.unlock();
    overflowed_.fetch_add(1, std::memory_order_relaxed);
    overflow(journal_entry(std::move(f)));
    return;
  }
  queue_.fixes.push_back(std::move(f));
  const bool wake = queue_.fixes.size() == opt_.batch_rows;
  lk.unlock();
  if (wake) cv_.notify_one();
}

void fix_writer::submit(service::station_event e) {
  std::unique_lock lk(m_);
  if (stopping_ || full_locked()) {
    lk.unlock();
    overflow(journal_entry(std::move(e)));
    return;
  }
  queue_.events.push_back(std::move(e));
}

void fix_writer::submit(service::setup_record s) {
  std::unique_lock lk(m_);
  if (stopping_ || full_locked()) {
    lk.unlock();
    overflow(journal_entry(std::move(s)));
    return;
  }
  queue_.setups.push_back(std::move(s));
}

void fix_writer::submit(service::target_fix t) {
  std::unique_lock lk(m_);
  if (stopping_ || full_locked()) {
    lk.unlock();
    overflow(journal_entry(std::move(t)));
    return;
  }
  queue_.tracks.push_back(std::move(t));
}

void fix_writer::stop() {
  {
    const std::lock_guard lk(m_);
    stopping_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) {
    thread_.join();
    sync_path(opt_.journal_dir / "clean-stop", true);
  }
}

void fix_writer::set_error(const std::string& what) {
  const std::lock_guard lk(error_m_);
  last_error_ = what;
  last_error_at_ = std::chrono::system_clock::now();
}

void fix_writer::fail(const std::string& what) {
  conn_.reset();
  db_up_ = false;
  next_connect_ = std::chrono::steady_clock::now() + opt_.reconnect_interval;
  set_error(what);
}

bool fix_writer::connect_if_due() {
  if (conn_ && conn_->dropped()) {  // the server went away while we were idle: try again now
    conn_.reset();
    db_up_ = false;
    set_error("PostgreSQL closed the connection");
    next_connect_ = std::chrono::steady_clock::now();
  }
  if (conn_) return true;
  if (opt_.db_url.empty() || std::chrono::steady_clock::now() < next_connect_) return false;
  try {
    conn_ = std::make_unique<connection_state>(opt_.db_url, opt_.srid, opt_.geographic_srid);
    db_up_ = true;
    backfilled_ = !opt_.geodetic;
    return true;
  } catch (const std::exception& e) {
    fail(e.what());
    return false;
  }
}

bool fix_writer::write_to_db(const batch& b, bool replayed) {
  try {
    ceiling_.cover(b.fixes);
  } catch (const std::exception& e) {
    set_error(std::string("cannot save the seq ceiling: ") + e.what());
  }
  try {
    const batch_result r = conn_->sink().write(b.fixes, b.events, b.setups, b.tracks);
    (replayed ? rows_replayed_ : rows_committed_).fetch_add(r.fixes_inserted);
    rows_duplicate_.fetch_add(r.fixes_ignored);
    events_committed_.fetch_add(r.events_inserted);
    setups_committed_.fetch_add(r.setups_inserted);
    batches_committed_.fetch_add(1);
    const std::lock_guard lk(error_m_);
    last_commit_at_ = std::chrono::system_clock::now();
    return true;
  } catch (const std::exception& e) {
    fail(std::string("writing to PostgreSQL failed: ") + e.what());
    return false;
  }
}

void fix_writer::write_to_journal(const batch& b) {
  try {
    ceiling_.cover(b.fixes);
  } catch (const std::exception& e) {
    set_error(std::string("cannot save the seq ceiling: ") + e.what());
  }
  try {
    journal_.append(b.fixes, b.events, b.setups, b.tracks);
  } catch (const std::exception& e) {
    lost_.fetch_add(b.size());
    set_error(std::string("journal write failed, records lost: ") + e.what());
  }
}

bool fix_writer::replay_journal() {
  std::vector<std::filesystem::path> segments;
  try {
    segments = journal_.rotate();
  } catch (const std::exception& e) {
    set_error(std::string("journal rotation failed: ") + e.what());
    return false;
  }
  batch chunk;
  for (const auto& seg : segments) {
    segment_contents contents;
    try {
      contents = read_segment(seg);
    } catch (const std::exception& e) {
      set_error(e.what());
      return false;
    }
    for (std::size_t i = 0; i < contents.entries.size(); ++i) {
      auto& entry = contents.entries[i];
      if (auto* f = std::get_if<service::fix>(&entry)) {
        complete(*f);
        chunk.fixes.push_back(std::move(*f));
      }
      if (auto* e = std::get_if<service::station_event>(&entry))
        chunk.events.push_back(std::move(*e));
      if (auto* s = std::get_if<service::setup_record>(&entry))
        chunk.setups.push_back(std::move(*s));
      const bool last = i + 1 == contents.entries.size();
      if (auto* t = std::get_if<service::target_fix>(&entry)) chunk.tracks.push_back(std::move(*t));
      const std::size_t n = chunk.size();
      if (n >= opt_.replay_rows || (last && n > 0)) {
        if (!write_to_db(chunk, true)) return false;
        chunk.clear();
      }
    }
    try {
      journal_.remove(seg);  // only after everything in it is committed
    } catch (const std::exception& e) {
      set_error(e.what());
      return false;
    }
  }
  return true;
}

void fix_writer::complete(service::fix& f) const {
  if (opt_.geodetic && std::isnan(f.geodetic.latitude)) f.geodetic = opt_.geodetic(f.position);
}

// Fills the geodetic columns of stored fixes that have none, a few thousand rows per round so
// that new batches are not kept waiting.
void fix_writer::backfill_geodetic() {
  constexpr std::size_t chunk = 1000;
  for (int i = 0; i < 5; ++i) {
    try {
      auto rows = fixes_without_geodetic(conn_->connection(), chunk);
      for (auto& r : rows) r.geodetic = opt_.geodetic(r.position);
      if (!rows.empty()) store_geodetic(conn_->connection(), rows);
      if (rows.size() < chunk) {
        backfilled_ = true;
        return;
      }
    } catch (const std::exception& e) {
      fail(std::string("filling in geodetic coordinates failed: ") + e.what());
      return;
    }
  }
}

void fix_writer::run() {
  batch b;
  b.fixes.reserve(opt_.queue_capacity);
  bool replayed_once = false;
  for (;;) {
    bool stop_now = false;
    {
      std::unique_lock lk(m_);
      cv_.wait_for(lk, opt_.batch_interval,
                   [&] { return stopping_ || queue_.fixes.size() >= opt_.batch_rows; });
      std::swap(b, queue_);
      writing_ = !b.empty();
      stop_now = stopping_;
    }
    try {
      if (connect_if_due() && (!replayed_once || journal_.stats().records > 0))
        replayed_once = replay_journal();
      if (!b.empty() && !(conn_ && write_to_db(b, false))) write_to_journal(b);
      if (conn_ && !backfilled_) backfill_geodetic();
      // A last chance for what submit() sent to the journal while this batch was written.
      if (stop_now && conn_ && journal_.stats().records > 0) replay_journal();
      if (journal_.dirty()) journal_.sync();
    } catch (const std::exception& e) {
      set_error(std::string("writer: ") + e.what());
    }
    b.clear();
    {
      const std::lock_guard lk(m_);
      writing_ = false;
      ++rounds_;
    }
    round_done_.notify_all();
    if (stop_now) {
      const std::lock_guard lk(m_);
      if (queue_.empty()) break;
    }
  }
}

bool fix_writer::wait_idle(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lk(m_);
  for (;;) {
    const bool idle = queue_.empty() && !writing_;
    const auto seen = rounds_;
    lk.unlock();
    if (idle && journal_.stats().records == 0) return true;
    lk.lock();
    // Whatever changes the answer happens in a round of the writer thread: wait for the next.
    if (!round_done_.wait_until(lk, deadline, [&] { return rounds_ != seen; })) return false;
  }
}

writer_stats fix_writer::stats() const {
  writer_stats s;
  s.db_up = db_up_.load();
  {
    const std::lock_guard lk(m_);
    s.queue_depth = queue_.size();
  }
  s.queue_capacity = opt_.queue_capacity;
  s.submitted = submitted_.load();
  s.overflowed = overflowed_.load();
  s.rows_committed = rows_committed_.load();
  s.rows_replayed = rows_replayed_.load();
  s.rows_duplicate = rows_duplicate_.load();
  s.events_committed = events_committed_.load();
  s.setups_committed = setups_committed_.load();
  s.batches_committed = batches_committed_.load();
  const journal_stats j = journal_.stats();
  s.journal_bytes = j.bytes;
  s.journal_records = j.records;
  s.journal_appended = j.appended;
  s.journal_synced = j.synced;
  s.journal_ignored_bytes = j.ignored_bytes;
  s.lost = lost_.load();
  const std::lock_guard lk(error_m_);
  s.last_error = last_error_;
  s.last_error_at = last_error_at_;
  s.last_commit_at = last_commit_at_;
  return s;
}

std::int64_t fix_writer::max_seq(const std::string& station) const {
  std::int64_t best = 0;
  {
    const std::lock_guard lk(m_);
    if (const auto it = submitted_max_.find(station); it != submitted_max_.end()) best = it->second;
  }
  if (const auto j = journal_.max_seq(station)) best = std::max(best, *j);
  bool from_db = false;
  if (!opt_.db_url.empty()) {
    try {
      auto c = connect(opt_.db_url, "gyrorts-max-seq");
      pqxx::nontransaction tx(*c);
      const auto r =
          tx.exec_params1("SELECT coalesce(max(seq), 0) FROM fixes WHERE station = $1", station);
      best = std::max(best, r[0].as<std::int64_t>());
      from_db = true;
    } catch (const std::exception&) {  // the database is down: the ceiling stands in for it
    }
  }
  if (const auto c = ceiling_.get(station); c && (!from_db || unclean_start_))
    best = std::max(best, *c);
  return best;
}

std::int64_t fix_writer::max_setup_id(const std::string& station) const {
  // Set-up ids restart from here after a restart: reusing one would make the new set-up row a
  // conflict (ignored) while its fixes refer to the old set-up.
  std::int64_t best = 0;
  {
    const std::lock_guard lk(m_);
    for (const auto& s : queue_.setups)
      if (s.station == station) best = std::max(best, s.id);
  }
  if (const auto j = journal_.max_setup_id(station)) best = std::max(best, *j);
  if (!opt_.db_url.empty()) {
    try {
      auto c = connect(opt_.db_url, "gyrorts-max-setup");
      pqxx::nontransaction tx(*c);
      const auto r =
          tx.exec_params1("SELECT coalesce(max(id), 0) FROM setups WHERE station = $1", station);
      best = std::max(best, r[0].as<std::int64_t>());
    } catch (const std::exception&) {  // the database is down: the journal's ids are all we know
    }
  }
  return best;
}

std::optional<service::setup_record> fix_writer::pending_setup(const std::string& station) const {
  auto best = journal_.last_setup(station);
  const std::lock_guard lk(m_);
  for (const auto& s : queue_.setups)
    if (s.station == station && (!best || s.id >= best->id)) best = s;  // queued after journalled
  return best;
}

std::string metrics_text(const writer_stats& s) {
  std::ostringstream o;
  const auto metric = [&](const char* name, const char* type, const char* help, auto value) {
    o << "# HELP gyrorts_store_" << name << " " << help << "\n# TYPE gyrorts_store_" << name << " "
      << type << "\ngyrorts_store_" << name << " " << value << "\n";
  };
  metric("db_up", "gauge", "1 when the writer is connected to PostgreSQL", s.db_up ? 1 : 0);
  metric("queue_depth", "gauge", "records in memory waiting for the writer", s.queue_depth);
  metric("queue_capacity", "gauge", "records the queue holds before the journal", s.queue_capacity);
  metric("fixes_submitted_total", "counter", "fixes submitted", s.submitted);
  metric("fixes_overflowed_total", "counter", "fixes sent to the journal, queue full",
         s.overflowed);
  metric("fixes_committed_total", "counter", "new fixes committed from the queue",
         s.rows_committed);
  metric("fixes_replayed_total", "counter", "new fixes committed from the journal",
         s.rows_replayed);
  metric("fixes_duplicate_total", "counter", "fixes already stored, ignored", s.rows_duplicate);
  metric("events_committed_total", "counter", "station events committed", s.events_committed);
  metric("setups_committed_total", "counter", "set-ups committed", s.setups_committed);
  metric("batches_committed_total", "counter", "transactions committed", s.batches_committed);
  metric("journal_bytes", "gauge", "bytes in the journal waiting for the database",
         s.journal_bytes);
  metric("journal_records", "gauge", "records in the journal waiting for the database",
         s.journal_records);
  metric("journal_appended_total", "counter", "records appended to the journal",
         s.journal_appended);
  metric("records_lost_total", "counter", "records the journal could not take", s.lost);
  const auto commit_s = std::chrono::duration<double>(s.last_commit_at.time_since_epoch()).count();
  metric("last_commit_timestamp_seconds", "gauge", "time of the last commit", commit_s);
  return o.str();
}

}  // namespace gyrorts::service::store
