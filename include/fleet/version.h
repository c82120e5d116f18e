// The version of the Fleet library this program was built against.
#pragma once

namespace fleet {

/// Fleet's version as "MAJOR.MINOR.PATCH" (for example "0.1.0"), taken from the CMake project
/// version when the library was built. The string has static storage; never null.
const char* version_string() noexcept;

/// The instruction-set copy of the contouring core that calls run on this CPU: "generic"
/// (baseline x86-64), "avx2" or "avx512", the best the CPU and OS support unless $FLEET_ISA
/// (generic, avx2) caps it. Every copy gives the same output; this says which one ran, for
/// benchmarks and bug reports. The string has static storage; never null.
const char* instruction_set_name() noexcept;

}  // namespace fleet
