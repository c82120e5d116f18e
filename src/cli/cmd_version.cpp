// fleet version (also fleet --version, which the launcher answers without loading this module).
#include "commands.h"
#include "print_version.h"

namespace fleet::cli {

command_run setup_version(CLI::App& /*sub*/) { return print_version; }

}  // namespace fleet::cli
