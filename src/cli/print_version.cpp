#include "print_version.h"

#include <cstdio>

#include "fleet/smp.h"
#include "fleet/version.h"

namespace fleet::cli {

int print_version() {
  std::printf("fleet %s\n", fleet::version_string());
  std::fputs("backends:", stdout);
  for (smp::backend b : smp::available_backends()) std::printf(" %s", smp::backend_name(b));
  std::fputs("\n", stdout);
  std::printf("core: %s\n", fleet::instruction_set_name());
  return 0;
}

}  // namespace fleet::cli
