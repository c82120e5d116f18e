// The sequential backend: the whole range as one body on the calling thread.
#include "backends.h"

namespace fleet::smp::detail {

void run_sequential(const job& j) { run_body(j, j.begin, j.end); }

}  // namespace fleet::smp::detail
