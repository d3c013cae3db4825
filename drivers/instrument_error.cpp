// instrument_error.cpp: the instrument error conditions' category and the questions asked of them.
#include "drivers/instrument_error.hpp"

#include <boost/system/error_code.hpp>

#include <string>

namespace gyrorts::drivers {

static_assert(static_cast<std::size_t>(instrument_condition::instrument_fault) ==
                  instrument_condition_count,
              "instrument_condition_count must count the conditions (they start at 1)");

namespace {

// Boost's error_category has a public non-virtual destructor; the category is a function-local
// static, never deleted through a base pointer.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class instrument_category_impl final : public boost::system::error_category {
 public:
  const char* name() const noexcept override { return "instrument"; }
  std::string message(int value) const override {
    switch (static_cast<instrument_condition>(value)) {
      case instrument_condition::link_lost:
        return "the link to the instrument is lost";
      case instrument_condition::timeout:
        return "the instrument did not answer in time";
      case instrument_condition::busy:
        return "the instrument is busy";
      case instrument_condition::no_target:
        return "no prism found, or its lock was lost";
      case instrument_condition::several_targets:
        return "several prisms in the field of view";
      case instrument_condition::not_available:
        return "the instrument has no such function, or it is not enabled";
      case instrument_condition::out_of_range:
        return "a value is outside the instrument's range";
      case instrument_condition::instrument_fault:
        return "the instrument reported a fault";
    }
    return "instrument condition " + std::to_string(value);
  }
};
#pragma GCC diagnostic pop

}  // namespace

const boost::system::error_category& instrument_category() noexcept {
  static const instrument_category_impl instance;
  return instance;
}

boost::system::error_condition make_error_condition(instrument_condition c) noexcept {
  return {static_cast<int>(c), instrument_category()};
}

const char* to_string(instrument_condition c) noexcept {
  switch (c) {
    case instrument_condition::link_lost:
      return "link_lost";
    case instrument_condition::timeout:
      return "timeout";
    case instrument_condition::busy:
      return "busy";
    case instrument_condition::no_target:
      return "no_target";
    case instrument_condition::several_targets:
      return "several_targets";
    case instrument_condition::not_available:
      return "not_available";
    case instrument_condition::out_of_range:
      return "out_of_range";
    case instrument_condition::instrument_fault:
      return "instrument_fault";
  }
  return "instrument_fault";
}

bool is_link_failure(const boost::system::error_code& ec) noexcept {
  // A request without an answer leaves the link in an unknown state: it is opened afresh.
  return ec == instrument_condition::link_lost || ec == instrument_condition::timeout;
}

bool is_lost_prism(const boost::system::error_code& ec) noexcept {
  return ec == instrument_condition::no_target || ec == instrument_condition::several_targets;
}

bool is_instrument_error(const boost::system::error_code& ec) noexcept {
  return ec && ec.default_error_condition().category() == instrument_category();
}

}  // namespace gyrorts::drivers
