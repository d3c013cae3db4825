// store_error.hpp: the store's error for "the database cannot answer now" (no pqxx needed).
#pragma once

#include <stdexcept>

namespace gyrorts::service::store {

// The database cannot be reached or failed mid-request; the caller may retry later (the api maps it
// to errc::db_unavailable).
class db_unavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gyrorts::service::store
