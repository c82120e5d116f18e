// The run-time choice among the core's instruction-set copies (fe_isa_*.cpp), and its name for
// fleet::instruction_set_name().
#include <cstdlib>
#include <cstring>

#include "fleet/version.h"
#include "flying_edges/isa.h"

namespace fleet {
namespace detail {

static isa& isa_override() {
  static isa value = [] {
    const char* env = std::getenv("FLEET_ISA");
    if (env && std::strcmp(env, "generic") == 0) return isa::generic;
    if (env && std::strcmp(env, "avx2") == 0) return isa::avx2;
    return isa::best;
  }();
  return value;
}

isa selected_isa() noexcept {
#if FLEET_HAVE_AVX2_PATH
  const isa cap = isa_override();
  if (cap != isa::generic) {
    static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi") &&
                             __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("popcnt");
    // libgcc reports AVX-512 features only where the OS saves the vector state too.
    static const bool avx512 = avx2 && __builtin_cpu_supports("avx512f") &&
                               __builtin_cpu_supports("avx512bw") &&
                               __builtin_cpu_supports("avx512vl") &&
                               __builtin_cpu_supports("avx512vbmi") &&
                               __builtin_cpu_supports("avx512vbmi2");
    if (avx512 && cap != isa::avx2) return isa::avx512;
    if (avx2) return isa::avx2;
  }
#endif
  return isa::generic;
}

void set_isa(isa i) noexcept { isa_override() = i; }

}  // namespace detail

const char* instruction_set_name() noexcept {
  switch (detail::selected_isa()) {
    case detail::isa::avx512: return "avx512";
    case detail::isa::avx2: return "avx2";
    default: return "generic";
  }
}

}  // namespace fleet
