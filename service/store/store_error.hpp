// store_error.hpp: the store's error types (no pqxx needed to catch them).
#pragma once

#include <stdexcept>
#include <string>

namespace gyrorts::service::store {

// The database cannot be reached or failed mid-request; the caller may retry later (the api maps it
// to errc::db_unavailable).
class db_unavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A migration problem: a bad file name, two files with one number, an edited applied migration, or
// SQL that fails. `file()` names the file concerned (empty when none).
class migration_error : public std::runtime_error {
 public:
  migration_error(std::string file, const std::string& message)
      : std::runtime_error(message), file_(std::move(file)) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace gyrorts::service::store
