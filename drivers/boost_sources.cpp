// boost_sources.cpp: Asio's and Beast's compiled parts, built once (their separate compilation).
// Every target compiles with BOOST_ASIO_SEPARATE_COMPILATION and BOOST_BEAST_SEPARATE_COMPILATION
// (cmake/dependencies.cmake), so the headers only declare what is defined here.
#include <boost/asio/impl/src.hpp>
#include <boost/beast/src.hpp>
