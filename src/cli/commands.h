// The fleet command's subcommands, on CLI11. Each lives in its own cmd_<name>.cpp: it adds its
// options to its CLI::App and returns what runs it. main.cpp lists them once, in the order the
// help shows them, and turns errors into exit statuses.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <span>
#include <string_view>

#include "options.h"
#include "print_version.h"

namespace fleet::cli {

/// What a subcommand does once its command line is parsed; returns the exit status (0 ok, 1
/// failure). Throws usage_error for bad arguments that CLI11 cannot see (one of two options
/// missing, say) and any other exception for a failure.
using command_run = std::function<int()>;

/// Adds a subcommand's options (and positionals) to @p sub, the CLI::App of "fleet <name>",
/// bound to state that the returned function owns.
using command_setup = command_run (*)(CLI::App& sub);

struct command {
  const char* name;     ///< what the user types: "fleet <name> ..."
  const char* summary;  ///< one line for "fleet --help"
  command_setup setup;
};

/// All subcommands, in the order the help lists them.
std::span<const command> command_table() noexcept;

command_run setup_contour(CLI::App& sub);
command_run setup_info(CLI::App& sub);
command_run setup_slice(CLI::App& sub);
command_run setup_demo(CLI::App& sub);
command_run setup_gen(CLI::App& sub);
command_run setup_version(CLI::App& sub);
command_run setup_help(CLI::App& sub);

}  // namespace fleet::cli
