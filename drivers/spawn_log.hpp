// spawn_log.hpp: the completion handler of a co_spawn whose result nobody awaits: it logs the
// coroutine's exception (on std::clog, with `who`) where asio::detached would drop it.
#pragma once

#include <exception>
#include <iostream>
#include <string>

namespace gyrorts::drivers {

inline auto log_exception(std::string who) {
  return [who = std::move(who)](const std::exception_ptr& e) {
    if (!e) return;
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& ex) {
      std::clog << who << ": unexpected error: " << ex.what() << std::endl;
    } catch (...) {
      std::clog << who << ": unexpected error (not a std::exception)" << std::endl;
    }
  };
}

}  // namespace gyrorts::drivers
