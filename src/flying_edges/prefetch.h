// Software prefetch for the generation passes of the 2D and 3D cores. Internal.
#pragma once

namespace fleet::detail {

/// A software prefetch the optimizer cannot drop: GCC 12 deletes a loop whose body is only
/// __builtin_prefetch (it has no side effects and the loop provably ends), silently dropping
/// the prefetches.
inline void prefetch_line(const void* p) noexcept {
  asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
}

}  // namespace fleet::detail
