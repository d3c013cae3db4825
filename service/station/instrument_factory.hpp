// instrument_factory.hpp: the GeoCOM instrument of a station, from the station's configuration.
#pragma once

#include "drivers/geocom/config.hpp"
#include "drivers/instrument.hpp"
#include "service/config/config.hpp"

#include <boost/asio/any_io_executor.hpp>

#include <memory>

namespace gyrorts::service {

geocom::config geocom_config_of(const station_config& station);
std::unique_ptr<drivers::instrument> make_geocom_instrument(boost::asio::any_io_executor executor,
                                                            const station_config& station);

}  // namespace gyrorts::service
