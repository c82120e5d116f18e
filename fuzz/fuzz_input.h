// What the core's fuzz targets share: their input read as small integers, and a failed check
// that libFuzzer reports as a crash.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace fleet_fuzz {

/// Reads the fuzzer's bytes as small integers; past the end it yields zeros.
struct byte_reader {
  const std::uint8_t* p;
  std::size_t n;
  std::uint32_t next(std::uint32_t bound) {  // [0, bound)
    std::uint32_t v = 0;
    if (n) {
      v = *p++;
      --n;
    }
    return bound ? v % bound : 0;
  }
};

/// Prints "<target>: <what> (a, b)" and aborts.
[[noreturn]] inline void fail(const char* target, const char* what, long long a = 0,
                              long long b = 0) {
  std::fprintf(stderr, "%s: %s (%lld, %lld)\n", target, what, a, b);
  std::abort();
}

}  // namespace fleet_fuzz

/// Aborts through the target's own fail(what, a, b) when @p cond does not hold.
#define FUZZ_CHECK(cond, ...)       \
  do {                              \
    if (!(cond)) fail(__VA_ARGS__); \
  } while (0)
