// fleet help (also fleet --help): the usage line and the command table.
#include <cstdio>

#include "commands.h"

namespace fleet::cli {

int cmd_help(int /*argc*/, char** /*argv*/) {
  print_usage(stdout);
  return 0;
}

}  // namespace fleet::cli
