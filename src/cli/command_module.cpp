// The fleet command's subcommands, in the module the launcher (launcher.cpp) loads: "fleet
// <command> [args...]", one CLI11 subcommand per entry of the table below. Each subcommand lives
// in its own cmd_<name>.cpp.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "command_module.h"
#include "commands.h"

namespace fleet::cli {
namespace {

// To add a subcommand: write cmd_<name>.cpp, declare its setup in commands.h, add one line here
// and the file to src/cli/CMakeLists.txt (the module's sources).
constexpr command kCommands[] = {
#if FLEET_HAVE_VOLUME_READERS
    {"contour", "extract iso-surfaces from a volume file and write the mesh", setup_contour},
    {"info", "print what a volume file holds: dims, placement, type, range", setup_info},
    {"slice", "cut a volume file by a plane and write the cut, coloured by the data", setup_slice},
#endif
    {"demo", "contour a generated volume and print what came out", setup_demo},
#if FLEET_HAVE_VOLUME_WRITERS
    {"gen", "generate a volume and write it (.vti, .nii, .mha, .raw, .vdb)", setup_gen},
#endif
    {"version", "print the version and the SMP backends compiled in", setup_version},
    {"help", "print this help", setup_help},
};

}  // namespace

std::span<const command> command_table() noexcept { return kCommands; }

}  // namespace fleet::cli

namespace {

int run_fleet(int argc, char** argv) {
  using namespace fleet::cli;
  fleet::cli::app app("Fleet: parallel isosurface extraction (Flying Edges).", "fleet");
  app.require_subcommand(0, 1);
  app.footer(
      "Run 'fleet <command> --help' for a command's options.\n"
      "Environment: FLEET_BACKEND (sequential | openmp | tbb), FLEET_NUM_THREADS.");
  bool version = false;
  app.add_flag("-V,--version", version, "print the version (as fleet version)");
  std::vector<std::pair<CLI::App*, command_run>> subs;
  for (const command& c : command_table()) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    subs.emplace_back(sub, c.setup(*sub));
  }
  if (argc >= 2 && argv[1][0] != '-') {
    bool known = false;
    for (const command& c : command_table()) known = known || std::string(argv[1]) == c.name;
    if (!known) {
      std::fprintf(stderr,
                   "fleet: unknown command '%s'\n"
                   "Run 'fleet --help' for the list of commands.\n",
                   argv[1]);
      return exit_usage;
    }
  }
  if (const auto status = parse_command_line(app, argc, argv)) return *status;
  if (version) return print_version();
  for (const auto& [sub, run] : subs) {
    if (!sub->parsed()) continue;
    const std::string name = command_name(app);
    try {
      return run();
    } catch (const usage_error& e) {
      return report_usage_error(name, e.what());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
      return exit_failure;
    }
  }
  std::fputs(app.help().c_str(), stderr);  // no command
  return exit_usage;
}

}  // namespace

int fleet_cli_main(int argc, char** argv) {
  try {
    return run_fleet(argc, argv);
  } catch (const std::exception& e) {  // building the command line itself failed (no memory)
    std::fprintf(stderr, "fleet: error: %s\n", e.what());
    return fleet::cli::exit_failure;
  }
}
