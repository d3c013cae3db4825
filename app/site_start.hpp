// site_start.hpp: at start, the configuration's site written to its tables and the control point
// and target lists chosen between the file and the stored versions (service/records/start_rule).
#pragma once

#include "service/config/config.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gyrorts::app {

struct site_start {
  std::int64_t control_points_version = 0;  // the version served
  std::int64_t targets_version = 0;
  std::vector<std::string> warnings;  // for the log: where the file and the stored lists differ
};

// The stored lists cannot serve this configuration (a station's id missing, an invalid list);
// the message says what to do.
class site_start_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Replaces config's lists by the stored versions where those win, writes the site, instruments,
// stations and the served lists to their tables (one transaction, idempotent) and stores the
// file's list as a new version where it is the first one or `site_from_config` takes it.
// Throws site_start_error, or the store's errors when the database cannot be reached.
site_start sync_site(const std::string& db_url, service::service_config& config,
                     bool site_from_config);

}  // namespace gyrorts::app
