// Include in a test that runs VTK's own filters as references: under ThreadSanitizer they run
// serially, because TSan cannot follow VTK's TBB threads (Debian's VTK and libtbb are not
// instrumented) and reports their writes to their own buffers, and their reads of Fleet's
// output, as races. Set before main(), before VTK's SMP layer reads it.
#pragma once

#include <cstdlib>

namespace fleet::test {

#if defined(__SANITIZE_THREAD__)
inline const bool vtk_references_sequential =
    [] { return setenv("VTK_SMP_BACKEND_IN_USE", "Sequential", 1) == 0; }();
#endif

}  // namespace fleet::test

/// The first statement of a large comparison with VTK's own filters (a real MRI, a 256^3 field
/// with every array): under ThreadSanitizer its serial VTK reference and instrumented Fleet take
/// a minute or more, and the threaded passes it drives are the ones the smaller comparisons
/// drive too, so TSan skips it (saying so); the release and ASan builds run it.
#if defined(__SANITIZE_THREAD__)
#define FLEET_SKIP_LARGE_VTK_COMPARISON_UNDER_TSAN() \
  GTEST_SKIP() << "a large VTK comparison: run by the release and ASan builds, not under TSan"
#else
#define FLEET_SKIP_LARGE_VTK_COMPARISON_UNDER_TSAN() static_cast<void>(0)
#endif
