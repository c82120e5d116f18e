// fleet help (also fleet --help): the usage line and the command table.
#include <cstdio>

#include "commands.h"

namespace fleet::cli {

command_run setup_help(CLI::App& sub) {
  return [&sub] {
    // The parent's own help: App::help() of the parent would show the selected subcommand's.
    const CLI::App& fleet = *sub.get_parent();
    std::fputs(fleet.get_formatter()
                   ->make_help(&fleet, fleet.get_name(), CLI::AppFormatMode::Normal)
                   .c_str(),
               stdout);
    return 0;
  };
}

}  // namespace fleet::cli
