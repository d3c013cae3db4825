# sanitizers.cmake: ASan + UBSan for every target when GYRORTS_SANITIZE=ON.
#
# UBSan runs without three of its checks, which together cost about a third of the sanitizer
# build's compile time (measured per file: an e2e test 49 s -> 33 s of CPU, the GeoCOM client
# 28 s -> 17 s, docs/performance.md): `null` (ASan reports a null dereference itself, as a SEGV
# with its stack), `alignment` (x86-64 loads are not faulted by misalignment; the project has no
# packed or reinterpreted buffers) and `vptr` (dynamic-type checks on every member call through a
# polymorphic pointer). Integer overflow, shifts, bounds, enum and bool values, float casts,
# unreachable code, division by zero and pointer overflow are all still checked, and fatal.
#
# With Clang (the ci preset's compiler) also without `function` (the type of the function an
# indirect call reaches): Clang 14 cannot emit that check's data for a C++20 coroutine ("cannot
# represent a difference across sections"), and GCC has no such check.
if(GYRORTS_SANITIZE)
  set(gyrorts_unchecked null,alignment,vptr)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    string(APPEND gyrorts_unchecked ",function")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=${gyrorts_unchecked}
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
