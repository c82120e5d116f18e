// The library version, stamped in by CMake (FLEET_VERSION_STRING is the project version), and
// the name of the core's instruction-set copy that runs.
#include "fleet/version.h"

#include "flying_edges/isa.h"

#ifndef FLEET_VERSION_STRING
#error "FLEET_VERSION_STRING must be defined by the build (see src/CMakeLists.txt)"
#endif

namespace fleet {

const char* version_string() noexcept { return FLEET_VERSION_STRING; }

const char* instruction_set_name() noexcept {
  switch (detail::selected_isa()) {
    case detail::isa::avx512: return "avx512";
    case detail::isa::avx2: return "avx2";
    default: return "generic";
  }
}

}  // namespace fleet
