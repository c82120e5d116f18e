// The entry of the fleet command's module (fleet_commands.so): the subcommands, their options and
// everything they link (VTK's readers and writers, Fleet's I/O). The fleet executable
// (launcher.cpp) loads it with dlopen only for a command that needs it, so that `fleet --version`
// starts without loading VTK.
#pragma once

/// The module's file name, looked for beside the fleet executable (the build tree) and in the
/// install's FLEET_COMMAND_MODULE_DIR relative to it.
#define FLEET_COMMAND_MODULE_FILE "fleet_commands.so"

/// Runs "fleet <command> [args...]" as main() would and returns the exit status (0 done, 1
/// failure, 2 usage). Never throws: every error is reported on stderr.
extern "C" __attribute__((visibility("default"))) int fleet_cli_main(int argc, char** argv);
