# Warnings and sanitizers for Fleet's own targets (never forced on a consumer).

add_library(fleet_build_flags INTERFACE)
target_compile_options(fleet_build_flags INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wshadow -Wnon-virtual-dtor>
  # No fused multiply-add contraction: every instruction-set copy of the core must round alike.
  $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)

if(FLEET_SANITIZER STREQUAL "address")
  set(_fleet_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
elseif(FLEET_SANITIZER STREQUAL "thread")
  set(_fleet_san -fsanitize=thread -fno-omit-frame-pointer)
elseif(FLEET_SANITIZER STREQUAL "fuzzer")
  # libFuzzer builds (clang only, scripts/fuzz.sh): coverage instrumentation for every Fleet
  # target, address and undefined-behaviour checks; fuzz targets link -fsanitize=fuzzer.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLEET_SANITIZER=fuzzer needs clang (apt-get install clang): "
                        "CXX=clang++ CC=clang cmake ...")
  endif()
  set(_fleet_san -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                 -fno-sanitize-recover=undefined)
elseif(NOT FLEET_SANITIZER STREQUAL "")
  message(FATAL_ERROR "FLEET_SANITIZER must be '', 'address', 'thread' or 'fuzzer' (got '${FLEET_SANITIZER}')")
endif()
if(_fleet_san)
  # Applied to everything Fleet builds, so that instrumented and uninstrumented code do not mix
  # inside our own binaries.
  add_compile_options(${_fleet_san})
  add_link_options(${_fleet_san})
endif()
