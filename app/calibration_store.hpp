// calibration_store.hpp: what `gyrorts serve` gives the stations and the api for gyro
// calibrations: the store's calls on the blocking pool, and the accepted constants.
#pragma once

#include "app/service_backend.hpp"
#include "service/station/gyro_constants.hpp"
#include "service/station/node_manager.hpp"

#include <boost/asio/any_io_executor.hpp>

#include <string>

namespace gyrorts::app {

// Fills the result sinks' store_calibration and accepted_constant and the store queries'
// gyro calibration calls for the site `site` of database `db_url` (both must outlive the
// service). The store's blocking work runs on `blocking`.
void wire_gyro_calibrations(service::result_sinks& sinks, store_queries& queries,
                            boost::asio::any_io_executor blocking, const std::string& db_url,
                            const std::string& site, service::gyro_constants& constants);

// At start: the latest accepted calibration of each of the site's instruments becomes its
// constant; returns how many there are. Throws the store's errors.
std::size_t load_accepted_gyro_constants(const std::string& db_url, const std::string& site,
                                         service::gyro_constants& constants);

}  // namespace gyrorts::app
