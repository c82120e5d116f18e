// What `fleet version` and `fleet --version` print, shared by the launcher (launcher.cpp) and the
// command module's version subcommand.
#pragma once

namespace fleet::cli {

/// Prints the version, the SMP backends compiled in and the contouring core's instruction-set
/// copy that this CPU runs, on stdout; returns 0.
int print_version();

}  // namespace fleet::cli
