// reboot_test.cpp: the instrument reboots (busy, then power-on settings: no orientation, ATR and
// lock off) while tracking; the station must set up again and track. Not yet registered in
// CMakeLists.txt: its runs fail. The station takes GRC_TMC_BUSY for a lost target, retries
// search_target back to back (274 times in the busy 4 s), and once the instrument is up searches
// with the lost set-up for ever ("corridor: no distance"); nothing detects the reboot.
#include "tests/e2e/fault_runner.hpp"

namespace gyrorts::e2e {
namespace {

TEST(E2EFault, RebootResumes) {
  // busy_s is scene time: the demo runs at time scale 100, so 400 s are 4 s of wall time.
  run_fault({"/fault/reboot", {{"busy_s", 400}}, true});
}

}  // namespace
}  // namespace gyrorts::e2e
