// The fleet command: dispatches "fleet <command> [args...]" to one of the subcommands listed in
// the table below. Each subcommand lives in its own cmd_<name>.cpp.
#include <cstdio>
#include <exception>
#include <string_view>

#include "commands.h"

namespace fleet::cli {
namespace {

// To add a subcommand: write cmd_<name>.cpp, declare it in commands.h, add one line here and the
// file to src/cli/CMakeLists.txt.
constexpr command kCommands[] = {
#if FLEET_HAVE_VOLUME_READERS
    {"contour", "extract iso-surfaces from a volume file and write the mesh", cmd_contour},
    {"info", "print what a volume file holds: dims, placement, type, range", cmd_info},
#endif
    {"demo", "contour a generated volume and print what came out", cmd_demo},
#if FLEET_HAVE_VOLUME_WRITERS
    {"gen", "generate a volume and write it (.vti, .nii, .mha, .raw, .vdb)", cmd_gen},
#endif
    {"version", "print the version and the SMP backends compiled in", cmd_version},
    {"help", "print this help", cmd_help},
};

}  // namespace

std::span<const command> command_table() noexcept { return kCommands; }

void print_usage(std::FILE* out) {
  std::fputs(
      "usage: fleet <command> [args...]\n"
      "       fleet --version | --help\n"
      "\n"
      "commands:\n",
      out);
  for (const command& c : kCommands)
    std::fprintf(out, "  %-10.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  std::fputs(
      "\n"
      "Run 'fleet <command> --help' for a command's options.\n"
      "Environment: FLEET_BACKEND (sequential | openmp | tbb), FLEET_NUM_THREADS.\n",
      out);
}

}  // namespace fleet::cli

int main(int argc, char** argv) {
  using namespace fleet::cli;
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  std::string_view name = argv[1];
  if (name == "--version" || name == "-V") name = "version";
  if (name == "--help" || name == "-h") name = "help";
  for (const command& c : command_table()) {
    if (c.name != name) continue;
    try {
      return c.run(argc - 1, argv + 1);
    } catch (const usage_error& e) {
      std::fprintf(stderr, "fleet %.*s: %s\nRun 'fleet %.*s --help' for its options.\n",
                   static_cast<int>(c.name.size()), c.name.data(), e.what(),
                   static_cast<int>(c.name.size()), c.name.data());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fleet %.*s: error: %s\n", static_cast<int>(c.name.size()),
                   c.name.data(), e.what());
      return 1;
    }
  }
  std::fprintf(stderr,
               "fleet: unknown command '%s'\n"
               "Run 'fleet --help' for the list of commands.\n",
               argv[1]);
  return 2;
}
