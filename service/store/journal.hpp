// journal.hpp: the append-only local journal: numbered segment files of CRC-checked records, cut
// (deleted) segment by segment only after their records are committed to PostgreSQL.
#pragma once

#include "service/store/unique_fd.hpp"

#include "service/store/journal_codec.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace gyrorts::service::store {

// The records of one segment that passed their CRC, in file order. A torn or corrupt record ends
// the segment: it and everything after it are ignored (`ignored_bytes`).
struct segment_contents {
  std::vector<journal_entry> entries;
  std::uint64_t valid_bytes = 0;  // header + whole records
  std::uint64_t ignored_bytes = 0;
};
segment_contents read_segment(const std::filesystem::path& path);

struct journal_stats {
  std::uint64_t bytes = 0;    // in the segments still on disk (not yet cut)
  std::uint64_t records = 0;  // records in them
  std::uint64_t segments = 0;
  std::uint64_t appended = 0;       // records appended by this process
  std::uint64_t synced = 0;         // of those, how many an fsync covered
  std::uint64_t ignored_bytes = 0;  // torn or corrupt bytes found when opening
};

// Thread-safety: append() from any thread; sync(), rotate(), remove() from one thread (the
// writer's). Failures of the file system throw std::system_error.
class journal {
 public:
  // Creates `dir` if needed and takes an exclusive lock on DIR/lock (a second process using the
  // same directory gets std::runtime_error naming it). Scans the segments left by earlier runs.
  explicit journal(std::filesystem::path dir, std::uint64_t max_segment_bytes = 64u << 20);
  ~journal();
  journal(const journal&) = delete;
  journal& operator=(const journal&) = delete;

  // One write() of the encoded records into the active segment (created on first use; a new one
  // once the active one exceeds max_segment_bytes). Not durable until sync().
  void append(std::span<const service::fix> fixes,
              std::span<const service::station_event> events = {},
              std::span<const service::setup_record> setups = {},
              std::span<const service::target_fix> tracks = {});
  void append(std::span<const journal_entry> entries);

  // fsync of the active segment (and of the directory after a segment was created).
  void sync();
  bool dirty() const;

  // Closes the active segment (after an fsync) so that new appends go to a new one, and returns
  // every closed segment, oldest first: the ones to replay.
  std::vector<std::filesystem::path> rotate();
  // Cuts one replayed segment (after its records were committed).
  void remove(const std::filesystem::path& segment);

  journal_stats stats() const;
  // The highest seq of `station` in any record this journal holds or held (since opening).
  std::optional<std::int64_t> max_seq(const std::string& station) const;
  // The highest set-up id of `station` in any record this journal holds or held (since opening).
  std::optional<std::int64_t> max_setup_id(const std::string& station) const;
  // The set-up of `station` with the highest id in any record this journal holds or held.
  std::optional<service::setup_record> last_setup(const std::string& station) const;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct segment_info {
    std::uint64_t bytes = 0;
    std::uint64_t records = 0;
  };
  void write_locked(const std::string& bytes, std::uint64_t records);
  void open_active_locked();
  void close_active_locked();
  void note_seqs_locked(std::span<const service::fix> fixes);
  void note_entry_locked(const journal_entry& entry);
  std::filesystem::path segment_path(std::uint64_t number) const;

  std::filesystem::path dir_;
  std::uint64_t max_segment_bytes_;
  unique_fd lock_fd_;
  mutable std::mutex m_;
  unique_fd active_fd_;
  std::vector<unique_fd> pending_close_;  // closed for appends, fsync and close at the next sync()
  std::uint64_t active_number_ = 0;
  std::uint64_t next_number_ = 1;
  bool dir_dirty_ = false;
  std::map<std::uint64_t, segment_info> segments_;  // by number, the active one included
  std::unordered_map<std::string, std::int64_t> max_seq_;
  std::unordered_map<std::string, service::setup_record> last_setup_;
  std::uint64_t appended_ = 0;
  std::uint64_t synced_ = 0;
  std::uint64_t ignored_bytes_ = 0;
};

}  // namespace gyrorts::service::store
