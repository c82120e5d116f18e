// The fleet command's subcommands. Each lives in its own cmd_<name>.cpp and is listed once in the
// table in main.cpp, which dispatches on the first argument and prints the help from the table.
#pragma once

#include <cstdio>
#include <span>
#include <stdexcept>
#include <string_view>

namespace fleet::cli {

/// Thrown by a subcommand for bad arguments: main() prints "fleet <command>: <what>" and a hint
/// to run "fleet <command> --help", and exits with status 2. Any other exception exits with 1.
class usage_error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A subcommand's entry point. @p argc and @p argv exclude the program name: argv[0] is the
/// subcommand's own name. Returns the process exit status (0 ok, 1 failure, 2 usage error).
using command_fn = int (*)(int argc, char** argv);

struct command {
  std::string_view name;     ///< what the user types: "fleet <name> ..."
  std::string_view summary;  ///< one line for "fleet --help"
  command_fn run;
};

/// All subcommands, in the order the help lists them.
std::span<const command> command_table() noexcept;

/// Prints the top-level usage and the command list to @p out (stdout or stderr).
void print_usage(std::FILE* out);

int cmd_version(int argc, char** argv);
int cmd_help(int argc, char** argv);
int cmd_demo(int argc, char** argv);
int cmd_gen(int argc, char** argv);
int cmd_info(int argc, char** argv);
int cmd_contour(int argc, char** argv);

}  // namespace fleet::cli
