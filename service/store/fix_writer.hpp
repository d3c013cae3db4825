// fix_writer.hpp: the store's writer: a bounded in-memory queue drained by its own thread into
// PostgreSQL (batched COPY), and a local journal for whatever cannot be written now.
#pragma once

#include "service/fix.hpp"
#include "service/setup_record.hpp"
#include "service/station_event.hpp"
#include "service/store/journal.hpp"
#include "service/store/seq_ceiling.hpp"
#include "service/target_fix.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

namespace gyrorts::service::store {

struct writer_options {
  std::string db_url;                 // empty: no database, every record stays in the journal
  std::filesystem::path journal_dir;  // required
  int srid = 0;                       // SRID of fixes.geom (EPSG code of the CRS); 0: none
  int geographic_srid = 0;            // SRID of fixes_geographic.geom (its geographic CRS)
  // A grid point's geodetic position (the site's): fills in fixes that have none (journalled by an
  // earlier release, or stored before the columns existed). Empty: they stay NULL.
  std::function<service::geodetic_position(const geo::grid_point&)> geodetic;
  std::size_t batch_rows = 500;                   // a batch is written when this many fixes wait...
  std::chrono::milliseconds batch_interval{100};  // ...or this long after the last batch
  std::size_t queue_capacity = 100000;            // fixes in memory; beyond, straight to journal
  std::chrono::milliseconds reconnect_interval{1000};
  std::size_t replay_rows = 5000;  // records per transaction when replaying the journal
  std::uint64_t journal_segment_bytes = 64u << 20;
  std::int64_t seq_reserve = 100000;  // see seq_ceiling
};

struct writer_stats {
  bool db_up = false;
  std::size_t queue_depth = 0;  // fixes, events and set-ups in memory
  std::size_t queue_capacity = 0;
  std::uint64_t submitted = 0;       // fixes given to submit()
  std::uint64_t overflowed = 0;      // of those, written to the journal because the queue was full
  std::uint64_t rows_committed = 0;  // new fixes committed from the queue
  std::uint64_t rows_replayed = 0;   // new fixes committed from the journal
  std::uint64_t rows_duplicate = 0;  // fixes the database already had (ignored)
  std::uint64_t events_committed = 0;
  std::uint64_t setups_committed = 0;
  std::uint64_t batches_committed = 0;
  std::uint64_t journal_bytes = 0;          // in the journal now (waiting for the database)
  std::uint64_t journal_records = 0;        // records in the journal now
  std::uint64_t journal_appended = 0;       // records this process appended to the journal
  std::uint64_t journal_synced = 0;         // of those, covered by an fsync
  std::uint64_t journal_ignored_bytes = 0;  // torn or corrupt tails found at start
  std::uint64_t lost = 0;  // records neither queued nor journaled (the journal write failed)
  std::string last_error;  // empty when none since start
  std::chrono::system_clock::time_point last_error_at, last_commit_at;
};

// Prometheus text exposition of the stats (gyrorts_store_* metrics).
std::string metrics_text(const writer_stats& s);

// Thread-safety: submit(), stats(), max_seq() from any thread.
class fix_writer {
 public:
  // Opens the journal (throws if the directory cannot be used or another process holds it) and
  // starts the writer thread; records left in the journal by an earlier run are replayed first.
  explicit fix_writer(writer_options options);
  ~fix_writer();  // stop()
  fix_writer(const fix_writer&) = delete;
  fix_writer& operator=(const fix_writer&) = delete;

  // Never blocks on I/O and never drops: O(1) under a mutex held for a push_back. When the queue is
  // full the record is appended to the journal (one write() to the page cache; the writer thread
  // fsyncs). Only a failing journal write (disk full) loses a record, counted in stats().lost.
  void submit(service::fix f);
  void submit(service::station_event e);
  void submit(service::setup_record s);
  void submit(service::target_fix t);  // a fused track's fix

  // Writes what is queued (to the database, or to the journal when it is down), fsyncs the
  // journal and joins the thread. Records submitted afterwards go straight to the journal.
  void stop();

  // Waits until nothing is queued and the journal is empty (all committed); false on timeout.
  bool wait_idle(std::chrono::milliseconds timeout) const;

  writer_stats stats() const;

  // The highest seq of `station` anywhere: submitted to this writer, in the journal, or in the
  // database; while the database is down, and after a previous run that did not stop() (a crash
  // may have published seqs it never stored), also the durable seq ceiling. 0 if none.
  std::int64_t max_seq(const std::string& station) const;
  // The highest set-up id of `station` queued, in the journal or in the database (0 if none; the
  // journal and the queue only while the database is down).
  std::int64_t max_setup_id(const std::string& station) const;
  // The set-up of `station` with the highest id queued or in the journal (what the database may
  // not have yet); the caller compares it with the database's last.
  std::optional<service::setup_record> pending_setup(const std::string& station) const;

 private:
  struct batch {
    std::vector<service::fix> fixes;
    std::vector<service::station_event> events;
    std::vector<service::setup_record> setups;
    std::vector<service::target_fix> tracks;
    std::size_t size() const {
      return fixes.size() + events.size() + setups.size() + tracks.size();
    }
    bool empty() const { return size() == 0; }
    void clear() {
      fixes.clear();
      events.clear();
      setups.clear();
      tracks.clear();
    }
  };
  class connection_state;

  void run();
  bool full_locked() const;
  void overflow(const journal_entry& entry);
  bool connect_if_due();
  bool replay_journal();
  void complete(service::fix& f) const;
  void backfill_geodetic();
  bool write_to_db(const batch& b, bool replayed);
  void write_to_journal(const batch& b);
  void fail(const std::string& what);
  void set_error(const std::string& what);

  writer_options opt_;
  journal journal_;
  seq_ceiling ceiling_;

  mutable std::mutex m_;  // queue_, stopping_, submitted_max_
  mutable std::condition_variable cv_;
  batch queue_;
  bool stopping_ = false;
  bool writing_ = false;      // the thread holds a batch it has not yet committed or journaled
  std::uint64_t rounds_ = 0;  // rounds of the writer thread (a batch, a replay, or an idle pass)
  mutable std::condition_variable round_done_;  // notified at the end of each round
  std::unordered_map<std::string, std::int64_t> submitted_max_;
  bool unclean_start_ = false;  // the previous run did not stop(): max_seq() includes the ceiling

  std::unique_ptr<connection_state> conn_;  // writer thread only
  std::chrono::steady_clock::time_point next_connect_{};
  bool backfilled_ = false;  // writer thread only: no stored fix of this connection lacks geodetic

  std::atomic<bool> db_up_{false};
  std::atomic<std::uint64_t> submitted_{0}, overflowed_{0}, rows_committed_{0}, rows_replayed_{0},
      rows_duplicate_{0}, events_committed_{0}, setups_committed_{0}, batches_committed_{0},
      lost_{0};
  mutable std::mutex error_m_;
  std::string last_error_;
  std::chrono::system_clock::time_point last_error_at_, last_commit_at_;

  std::thread thread_;
};

}  // namespace gyrorts::service::store
