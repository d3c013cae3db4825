// seq_ceiling.cpp: load and atomic rewrite of the seq ceiling file.
#include "service/store/seq_ceiling.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <system_error>

namespace gyrorts::service::store {

namespace {

void write_durably(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "create " + tmp.string());
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw std::system_error(err, std::generic_category(), "write " + tmp.string());
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!synced) throw std::system_error(err, std::generic_category(), "fsync " + tmp.string());
  std::filesystem::rename(tmp, file);
  const int dfd = ::open(file.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

seq_ceiling::seq_ceiling(std::filesystem::path file, std::int64_t reserve)
    : file_(std::move(file)), reserve_(reserve) {
  std::ifstream in(file_);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::int64_t seq = 0;
    if (!(ls >> seq)) continue;
    std::string station;
    ls.get();  // the separating space
    std::getline(ls, station);
    if (!station.empty()) ceiling_[station] = std::max(ceiling_[station], seq);
  }
}

void seq_ceiling::cover(std::span<const service::fix> fixes) {
  const std::lock_guard lk(m_);
  std::map<std::string, std::int64_t> next;
  for (const auto& f : fixes) {
    const auto it = ceiling_.find(f.station);
    if (it != ceiling_.end() && it->second >= f.seq) continue;
    auto& c = next[f.station];
    c = std::max(c, f.seq + reserve_);
  }
  if (next.empty()) return;
  std::map<std::string, std::int64_t> all = ceiling_;
  for (const auto& [station, seq] : next) all[station] = seq;
  save(all);  // durable first, then believed
  ceiling_ = std::move(all);
}

std::optional<std::int64_t> seq_ceiling::get(const std::string& station) const {
  const std::lock_guard lk(m_);
  const auto it = ceiling_.find(station);
  if (it == ceiling_.end()) return std::nullopt;
  return it->second;
}

void seq_ceiling::save(const std::map<std::string, std::int64_t>& ceilings) const {
  std::string text;
  for (const auto& [station, seq] : ceilings) text += std::to_string(seq) + " " + station + "\n";
  write_durably(file_, text);
}

}  // namespace gyrorts::service::store
