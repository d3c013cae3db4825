// journal.cpp: segment files, the directory lock, appends with rollback of partial writes, fsync,
// rotation and cutting.
#include "service/store/journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

namespace gyrorts::service::store {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view segment_prefix = "segment-";
constexpr std::string_view segment_suffix = ".jnl";

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

std::optional<std::uint64_t> segment_number(const fs::path& p) {
  const std::string name = p.filename().string();
  if (name.size() != segment_prefix.size() + 16 + segment_suffix.size() ||
      !name.starts_with(segment_prefix) || !name.ends_with(segment_suffix))
    return std::nullopt;
  std::uint64_t n = 0;
  const char* first = name.data() + segment_prefix.size();
  const auto [ptr, ec] = std::from_chars(first, first + 16, n);
  if (ec != std::errc{} || ptr != first + 16) return std::nullopt;
  return n;
}

void fsync_dir(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw_errno("open " + dir.string());
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw_errno("fsync " + dir.string());
}

}  // namespace

segment_contents read_segment(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read journal segment " + path.string());
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  segment_contents out;
  if (!is_journal_header(bytes)) {
    out.ignored_bytes = bytes.size();
    return out;
  }
  std::size_t pos = journal_header_size;
  while (pos < bytes.size()) {
    auto rec = decode_record(std::string_view(bytes).substr(pos));
    if (!rec) break;
    out.entries.push_back(std::move(rec->entry));
    pos += rec->size;
  }
  out.valid_bytes = pos;
  out.ignored_bytes = bytes.size() - pos;
  return out;
}

journal::journal(fs::path dir, std::uint64_t max_segment_bytes)
    : dir_(std::move(dir)), max_segment_bytes_(max_segment_bytes) {
  fs::create_directories(dir_);
  const fs::path lock = dir_ / "lock";
  // Owned from here: a throw below (the lock held elsewhere, an unreadable segment) closes it.
  lock_fd_.reset(::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644));
  if (!lock_fd_) throw_errno("open " + lock.string());
  if (::flock(lock_fd_.get(), LOCK_EX | LOCK_NB) != 0) {
    throw std::runtime_error("journal directory " + dir_.string() +
                             " is in use by another process (lock held on " + lock.string() + ")");
  }
  for (const auto& e : fs::directory_iterator(dir_)) {
    const auto n = segment_number(e.path());
    if (!n || !e.is_regular_file()) continue;
    const segment_contents c = read_segment(e.path());
    segments_[*n] = segment_info{static_cast<std::uint64_t>(fs::file_size(e.path())),
                                 static_cast<std::uint64_t>(c.entries.size())};
    ignored_bytes_ += c.ignored_bytes;
    for (const auto& entry : c.entries) note_entry_locked(entry);
    next_number_ = std::max(next_number_, *n + 1);
  }
}

journal::~journal() {
  try {
    sync();
  } catch (...) {  // a destructor must not throw; the data was written, only not fsynced
  }
}

fs::path journal::segment_path(std::uint64_t number) const {
  std::string digits = std::to_string(number);
  digits.insert(0, 16 - std::min<std::size_t>(16, digits.size()), '0');
  return dir_ / (std::string(segment_prefix) + digits + std::string(segment_suffix));
}

void journal::note_seqs_locked(std::span<const service::fix> fixes) {
  for (const auto& f : fixes) {
    auto [it, inserted] = max_seq_.try_emplace(f.station, f.seq);
    if (!inserted) it->second = std::max(it->second, f.seq);
  }
}

void journal::note_entry_locked(const journal_entry& entry) {
  if (const auto* f = std::get_if<service::fix>(&entry)) {
    note_seqs_locked({f, 1});
  } else if (const auto* s = std::get_if<service::setup_record>(&entry)) {
    auto [it, inserted] = last_setup_.try_emplace(s->station, *s);
    if (!inserted && s->id >= it->second.id) it->second = *s;  // a later copy of one set-up wins
  }
}

void journal::open_active_locked() {
  const std::uint64_t number = next_number_++;
  const fs::path p = segment_path(number);
  unique_fd fd(::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644));
  if (!fd) throw_errno("create " + p.string());
  const std::string header = journal_header();
  if (::write(fd.get(), header.data(), header.size()) != static_cast<ssize_t>(header.size())) {
    const int err = errno;
    ::unlink(p.c_str());
    throw std::system_error(err, std::generic_category(), "write " + p.string());
  }
  active_fd_ = std::move(fd);
  active_number_ = number;
  segments_[number] = segment_info{header.size(), 0};
  dir_dirty_ = true;
}

void journal::close_active_locked() {
  if (!active_fd_) return;
  pending_close_.push_back(std::move(active_fd_));  // sync() fsyncs and closes it
}

void journal::write_locked(const std::string& bytes, std::uint64_t records) {
  if (active_fd_ && segments_[active_number_].bytes >= max_segment_bytes_) close_active_locked();
  if (!active_fd_) open_active_locked();
  segment_info& seg = segments_[active_number_];
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(active_fd_.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      // Roll the partial record back so that later appends do not follow a torn one.
      if (::ftruncate(active_fd_.get(), static_cast<off_t>(seg.bytes)) != 0) close_active_locked();
      throw std::system_error(err, std::generic_category(),
                              "append to " + segment_path(active_number_).string());
    }
    done += static_cast<std::size_t>(n);
  }
  seg.bytes += bytes.size();
  seg.records += records;
  appended_ += records;
}

void journal::append(std::span<const service::fix> fixes,
                     std::span<const service::station_event> events,
                     std::span<const service::setup_record> setups,
                     std::span<const service::target_fix> tracks) {
  std::string bytes;
  for (const auto& f : fixes) encode_record(f, bytes);
  for (const auto& e : events) encode_record(e, bytes);
  for (const auto& s : setups) encode_record(s, bytes);
  for (const auto& t : tracks) encode_record(t, bytes);
  const std::uint64_t n = fixes.size() + events.size() + setups.size() + tracks.size();
  if (n == 0) return;
  const std::lock_guard lk(m_);
  write_locked(bytes, n);
  note_seqs_locked(fixes);
  for (const auto& s : setups) note_entry_locked(s);
}

void journal::append(std::span<const journal_entry> entries) {
  if (entries.empty()) return;
  std::string bytes;
  for (const auto& e : entries) encode_record(e, bytes);
  const std::lock_guard lk(m_);
  write_locked(bytes, entries.size());
  for (const auto& e : entries) note_entry_locked(e);
}

void journal::sync() {
  std::vector<int> fds;
  std::uint64_t covered = 0;
  bool dir_changed = false;
  {
    const std::lock_guard lk(m_);
    for (const auto& fd : pending_close_) fds.push_back(fd.get());
    if (active_fd_) fds.push_back(active_fd_.get());
    covered = appended_;
    dir_changed = dir_dirty_;
    dir_dirty_ = false;
  }
  for (const int fd : fds)
    if (::fsync(fd) != 0) throw_errno("fsync journal segment in " + dir_.string());
  if (dir_changed) fsync_dir(dir_);
  const std::lock_guard lk(m_);
  // The fsynced ones close as they leave the list.
  std::erase_if(pending_close_, [&](const unique_fd& fd) {
    return std::find(fds.begin(), fds.end(), fd.get()) != fds.end();
  });
  synced_ = std::max(synced_, covered);
}

bool journal::dirty() const {
  const std::lock_guard lk(m_);
  return appended_ != synced_ || !pending_close_.empty() || dir_dirty_;
}

std::vector<fs::path> journal::rotate() {
  std::vector<fs::path> closed;
  {
    const std::lock_guard lk(m_);
    close_active_locked();
    for (const auto& [number, info] : segments_) closed.push_back(segment_path(number));
  }
  sync();
  return closed;
}

void journal::remove(const fs::path& segment) {
  const auto n = segment_number(segment);
  if (!n) throw std::invalid_argument("not a journal segment: " + segment.string());
  {
    const std::lock_guard lk(m_);
    if (*n == active_number_ && active_fd_)
      throw std::logic_error("cannot cut the active journal segment " + segment.string());
  }
  if (::unlink(segment.c_str()) != 0 && errno != ENOENT) throw_errno("unlink " + segment.string());
  const std::lock_guard lk(m_);
  segments_.erase(*n);
  dir_dirty_ = true;
}

journal_stats journal::stats() const {
  const std::lock_guard lk(m_);
  journal_stats s;
  for (const auto& [number, info] : segments_) {
    s.bytes += info.bytes;
    s.records += info.records;
  }
  s.segments = segments_.size();
  s.appended = appended_;
  s.synced = synced_;
  s.ignored_bytes = ignored_bytes_;
  return s;
}

std::optional<std::int64_t> journal::max_seq(const std::string& station) const {
  const std::lock_guard lk(m_);
  const auto it = max_seq_.find(station);
  if (it == max_seq_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::int64_t> journal::max_setup_id(const std::string& station) const {
  const std::lock_guard lk(m_);
  const auto it = last_setup_.find(station);
  if (it == last_setup_.end()) return std::nullopt;
  return it->second.id;
}

std::optional<service::setup_record> journal::last_setup(const std::string& station) const {
  const std::lock_guard lk(m_);
  const auto it = last_setup_.find(station);
  if (it == last_setup_.end()) return std::nullopt;
  return it->second;
}

}  // namespace gyrorts::service::store
