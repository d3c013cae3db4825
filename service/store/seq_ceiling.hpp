// seq_ceiling.hpp: a durable per-station upper bound of the seqs committed to PostgreSQL, so that
// max_seq() can answer while the database is down.
#pragma once

#include "service/fix.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <string>

namespace gyrorts::service::store {

// Before a fix of station S with seq s is committed, cover() makes ceiling(S) >= s durable in
// `file` (lines "SEQ STATION"). It reserves `reserve` seqs ahead, so the file is rewritten (write,
// fsync, rename, fsync of the directory) once per `reserve` fixes of a station, not per batch.
class seq_ceiling {
 public:
  explicit seq_ceiling(std::filesystem::path file, std::int64_t reserve = 100000);

  void cover(std::span<const service::fix> fixes);
  std::optional<std::int64_t> get(const std::string& station) const;

 private:
  void save(const std::map<std::string, std::int64_t>& ceilings) const;

  std::filesystem::path file_;
  std::int64_t reserve_;
  mutable std::mutex m_;
  std::map<std::string, std::int64_t> ceiling_;
};

}  // namespace gyrorts::service::store
