// config.cpp: the default timeout of each RPC, from the configured timeout classes.
#include "drivers/geocom/config.hpp"

#include "drivers/geocom/rpc.hpp"

namespace gyrorts::geocom {

std::chrono::milliseconds timeout_for(std::uint32_t number, const timeouts& t) {
  switch (number) {
    case rpc::aut_make_positioning:
    case rpc::aut_change_face:
      return t.positioning;
    case rpc::aut_fine_adjust:
      return t.fine_adjust;
    case rpc::aut_search:
      return t.search;
    case rpc::aut_ps_search_window:
    case rpc::aut_ps_search_next:
      return t.power_search;
    case rpc::aut_lock_in:
      return t.lock_in;
    case rpc::tmc_get_full_meas:
    case rpc::tmc_get_simple_mea:
    case rpc::tmc_get_coordinate:
    case rpc::tmc_quick_dist:
      return t.measure;
    default:
      return t.normal;
  }
}

}  // namespace gyrorts::geocom
