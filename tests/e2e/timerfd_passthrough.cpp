// timerfd_passthrough.cpp: LD_PRELOAD shim of the clock-jump test: timerfds go straight to the
// kernel.
//
// libfaketime 0.9.10 (Debian 12) shifts the time of every timerfd_settime by its wall-clock
// offset, also for CLOCK_MONOTONIC timers and also with FAKETIME_DONT_FAKE_MONOTONIC=1
// (wolfcw/libfaketime#378, #431). Asio's reactor arms its CLOCK_MONOTONIC timerfd with
// TFD_TIMER_ABSTIME {0 s, 1 ns} when a timer is already due; under a +1 h offset that becomes a
// negative time, the kernel answers EINVAL and no Asio timer of the process fires again. Preloaded
// before libfaketime, these two functions make the system calls themselves, so timerfds keep the
// monotonic clock (the only one Asio arms them with) while libfaketime still moves the wall clock.
#include <sys/syscall.h>
#include <sys/timerfd.h>
#include <unistd.h>

extern "C" int timerfd_settime(int fd, int flags, const struct itimerspec* new_value,
                               struct itimerspec* old_value) noexcept {
  return static_cast<int>(::syscall(SYS_timerfd_settime, fd, flags, new_value, old_value));
}

extern "C" int timerfd_gettime(int fd, struct itimerspec* current) noexcept {
  return static_cast<int>(::syscall(SYS_timerfd_gettime, fd, current));
}
