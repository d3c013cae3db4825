// reboot_test.cpp: the instrument reboots (busy, then power-on settings: no orientation, ATR and
// lock off) while tracking; the station must set up again and track.
#include "tests/e2e/fault_runner.hpp"

namespace gyrorts::e2e {
namespace {

TEST(E2EFault, RebootResumes) {
  // busy_s is scene time: the demo runs at time scale 100, so 400 s are 4 s of wall time.
  run_fault({"/fault/reboot", {{"busy_s", 400}}, true});
}

}  // namespace
}  // namespace gyrorts::e2e
