// spawn_log_test.cpp: a coroutine nobody awaits reports its exception on std::clog, naming who
// spawned it; one that ends normally says nothing.
#include "drivers/spawn_log.hpp"

#include <gtest/gtest.h>

#include <boost/asio/awaitable.hpp>
#include <boost/asio/co_spawn.hpp>
#include <boost/asio/io_context.hpp>

#include <sstream>
#include <stdexcept>

namespace gyrorts::drivers {
namespace {

// What std::clog received while `run` ran.
template <class F>
std::string clog_of(F&& run) {
  std::ostringstream captured;
  auto* old = std::clog.rdbuf(captured.rdbuf());
  run();
  std::clog.rdbuf(old);
  return captured.str();
}

boost::asio::awaitable<void> fails() {
  throw std::runtime_error("the instrument answered nonsense");
  co_return;
}
boost::asio::awaitable<void> succeeds() {
  co_return;
}

TEST(SpawnLog, AnExceptionIsLoggedWithWhoSpawnedIt) {
  boost::asio::io_context io;
  const auto text = clog_of([&] {
    boost::asio::co_spawn(io, fails(), log_exception("gyrorts api: connection"));
    io.run();
  });
  EXPECT_EQ(text, "gyrorts api: connection: unexpected error: the instrument answered nonsense\n");
}

TEST(SpawnLog, ANormalEndSaysNothing) {
  boost::asio::io_context io;
  const auto text = clog_of([&] {
    boost::asio::co_spawn(io, succeeds(), log_exception("gyrorts api: connection"));
    io.run();
  });
  EXPECT_EQ(text, "");
}

}  // namespace
}  // namespace gyrorts::drivers
