// instrument_factory.cpp: maps the station's instrument keys onto the GeoCOM client's settings.
#include "service/station/instrument_factory.hpp"

#include "drivers/geocom/geocom_instrument.hpp"

namespace gyrorts::service {

geocom::config geocom_config_of(const station_config& s) {
  geocom::config o;
  o.kind = s.instrument.transport == "serial" ? geocom::transport::serial : geocom::transport::tcp;
  o.host = s.instrument.host;
  o.port = s.instrument.port;
  o.device = s.instrument.device;
  o.baud = s.instrument.baud;
  o.parity_mode = s.instrument.parity == "odd"    ? geocom::parity::odd
                  : s.instrument.parity == "even" ? geocom::parity::even
                                                  : geocom::parity::none;
  o.latency = s.instrument.latency;
  o.tracking_latency = s.instrument.tracking_latency;
  o.timeout.normal = s.instrument.request_timeout;
  o.timeout.positioning = s.instrument.search_timeout;
  o.timeout.fine_adjust = s.instrument.search_timeout;
  o.timeout.search = s.instrument.search_timeout;
  o.timeout.power_search = 2 * s.instrument.search_timeout;
  o.timeout.lock_in = s.instrument.search_timeout;
  o.timeout.north_seek = s.instrument.north_seek_timeout;
  o.timeout.levelling = s.instrument.north_seek_timeout;
  return o;
}

std::unique_ptr<drivers::instrument> make_geocom_instrument(boost::asio::any_io_executor executor,
                                                            const station_config& station) {
  return std::make_unique<geocom::geocom_instrument>(std::move(executor),
                                                     geocom_config_of(station));
}

}  // namespace gyrorts::service
