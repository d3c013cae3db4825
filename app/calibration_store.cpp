// calibration_store.cpp: the gyro calibrations' store calls for the stations and the api.
#include "app/calibration_store.hpp"

#include "service/store/gyro_calibrations.hpp"

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/use_awaitable.hpp>

namespace gyrorts::app {

namespace asio = boost::asio;
using service::records::gyro_calibration_record;

namespace {

// Coroutines with their arguments by value (copied into the frame): nothing refers back to a
// caller's lambda that may be gone when they resume.
asio::awaitable<service::result<gyro_calibration_record>> store_now(std::string db_url,
                                                                    gyro_calibration_record r) {
  try {
    co_return service::store::store_gyro_calibration(db_url, r);
  } catch (const std::exception& e) {
    co_return service::failure(service::errc::db_unavailable, e.what());
  }
}

asio::awaitable<service::result<gyro_calibration_record>> store_on(asio::any_io_executor blocking,
                                                                   std::string db_url,
                                                                   gyro_calibration_record r) {
  co_return co_await asio::co_spawn(blocking, store_now(std::move(db_url), std::move(r)),
                                    asio::use_awaitable);
}

}  // namespace

void wire_gyro_calibrations(service::result_sinks& sinks, store_queries& queries,
                            asio::any_io_executor blocking, const std::string& db_url,
                            const std::string& site, service::gyro_constants& constants) {
  sinks.store_calibration = [blocking, db_url, site](gyro_calibration_record r) {
    r.site = site;
    return store_on(blocking, db_url, std::move(r));
  };
  sinks.accepted_constant = [&constants](const std::string& serial) {
    return constants.find(serial);
  };
  queries.gyro_calibrations = [db_url, site](const std::string& station) {
    service::store::gyro_calibration_filter f;
    f.site = site;
    f.station = station;
    return service::store::gyro_calibrations(db_url, f);
  };
  queries.gyro_calibration = [db_url, site](std::int64_t id) {
    return service::store::gyro_calibration(db_url, site, id);
  };
  queries.accept_gyro_calibration = [db_url, site, &constants](std::int64_t id,
                                                               const std::string& by) {
    auto accepted = service::store::accept_gyro_calibration(db_url, site, id, by);
    // Stored first: from now on the instrument's set-ups use it.
    if (accepted) constants.accept(*accepted);
    return accepted;
  };
}

std::size_t load_accepted_gyro_constants(const std::string& db_url, const std::string& site,
                                         service::gyro_constants& constants) {
  const auto latest = service::store::accepted_gyro_constants(db_url, site);
  for (const auto& c : latest) constants.accept(c);
  return latest.size();
}

}  // namespace gyrorts::app
