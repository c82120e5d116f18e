// The library version, stamped in by CMake (FLEET_VERSION_STRING is the project version).
// instruction_set_name() is the contouring core's (src/flying_edges/isa.cpp).
#include "fleet/version.h"

#ifndef FLEET_VERSION_STRING
#error "FLEET_VERSION_STRING must be defined by the build (see src/CMakeLists.txt)"
#endif

namespace fleet {

const char* version_string() noexcept { return FLEET_VERSION_STRING; }

}  // namespace fleet
