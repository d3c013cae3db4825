// instrument.cpp: names of the instrument interface's enumerations.
#include "drivers/instrument.hpp"

namespace gyrorts::drivers {

const char* to_string(severity value) {
  switch (value) {
    case severity::ok:
      return "ok";
    case severity::warning:
      return "warning";
    case severity::error:
      return "error";
  }
  return "error";
}

}  // namespace gyrorts::drivers
