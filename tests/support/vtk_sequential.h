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
