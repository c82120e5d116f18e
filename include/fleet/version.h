// The version of the Fleet library this program was built against.
#pragma once

namespace fleet {

/// Fleet's version as "MAJOR.MINOR.PATCH" (for example "0.1.0"), taken from the CMake project
/// version when the library was built. The string has static storage; never null.
const char* version_string() noexcept;

}  // namespace fleet
