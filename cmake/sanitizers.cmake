# sanitizers.cmake: ASan + UBSan for every target when GYRORTS_SANITIZE=ON.
#
# UBSan runs without three of its checks, which together cost about a third of the sanitizer
# build's compile time (measured per file: an e2e test 49 s -> 33 s of CPU, the GeoCOM client
# 28 s -> 17 s, docs/performance.md): `null` (ASan reports a null dereference itself, as a SEGV
# with its stack), `alignment` (x86-64 loads are not faulted by misalignment; the project has no
# packed or reinterpreted buffers) and `vptr` (dynamic-type checks on every member call through a
# polymorphic pointer). Integer overflow, shifts, bounds, enum and bool values, float casts,
# unreachable code, division by zero and pointer overflow are all still checked, and fatal.
if(GYRORTS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=null,alignment,vptr
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
