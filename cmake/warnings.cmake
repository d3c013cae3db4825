# warnings.cmake: the INTERFACE target that carries the project's warning flags.
add_library(gyrorts_warnings INTERFACE)
target_compile_options(gyrorts_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Woverloaded-virtual)
if(GYRORTS_WERROR)
  target_compile_options(gyrorts_warnings INTERFACE -Werror)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 with optimisation reports the operator delete of every Asio coroutine frame as
  # mismatched with its allocation (a false positive of the coroutine lowering), so it is off.
  # Likewise -Wmaybe-uninitialized fires inside Boost.Variant2 (boost::system::result) at -O2,
  # and, in optimised builds, -Wrestrict inside std::string's own inlined copies (GCC bug 105329).
  target_compile_options(gyrorts_warnings INTERFACE -Wno-mismatched-new-delete
                                                    -Wno-maybe-uninitialized
                                                    $<$<NOT:$<CONFIG:Debug>>:-Wno-restrict>)
endif()
