// use_tuple.hpp: the completion token of the project's coroutines that look at an operation's
// error instead of catching it: `auto [ec, n] = co_await op(..., use_tuple);`. Set once, here.
#pragma once

#include <boost/asio/as_tuple.hpp>
#include <boost/asio/use_awaitable.hpp>

namespace gyrorts::drivers {

inline constexpr auto use_tuple = boost::asio::as_tuple(boost::asio::use_awaitable);

}  // namespace gyrorts::drivers
