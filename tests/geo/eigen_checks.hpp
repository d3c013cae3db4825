// eigen_checks.hpp: force-included into geo_allocation_tests so that a failed eigen_assert (such as
// a heap allocation under EIGEN_RUNTIME_NO_MALLOC) traps in every build type, Release included.
#pragma once

#define eigen_assert(x) ((x) ? static_cast<void>(0) : __builtin_trap())
