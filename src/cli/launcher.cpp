// The fleet executable. `fleet --version` (and `fleet version`, `fleet -V`) is answered here,
// loading only the core and the SMP layer; every other command runs in the command module
// (command_module.h), loaded on demand, which brings VTK and the readers with it.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "command_module.h"
#include "print_version.h"

namespace {

bool asks_only_version(int argc, char** argv) {
  if (argc != 2) return false;
  const std::string_view a = argv[1];
  return a == "--version" || a == "-V" || a == "version";
}

// The directory of the running executable ("" if /proc cannot tell).
std::string executable_dir() {
  std::vector<char> path(4096);
  const ssize_t n = readlink("/proc/self/exe", path.data(), path.size() - 1);
  if (n <= 0) return {};
  std::string s(path.data(), static_cast<std::size_t>(n));
  const auto slash = s.rfind('/');
  return slash == std::string::npos ? std::string() : s.substr(0, slash);
}

}  // namespace

int main(int argc, char** argv) {
  if (asks_only_version(argc, argv)) return fleet::cli::print_version();

  // Beside the executable in the build tree; in <libdir>/fleet once installed.
  const std::string dir = executable_dir();
  const std::string candidates[] = {
      dir + "/" FLEET_COMMAND_MODULE_FILE,
      dir + "/" FLEET_COMMAND_MODULE_DIR "/" FLEET_COMMAND_MODULE_FILE,
  };
  std::string errors;
  for (const std::string& path : candidates) {
    if (access(path.c_str(), F_OK) != 0) continue;
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (module == nullptr) {
      errors += std::string("\n  ") + dlerror();
      continue;
    }
    using entry = int (*)(int, char**);
    auto run = reinterpret_cast<entry>(dlsym(module, "fleet_cli_main"));
    if (run == nullptr) {
      errors += "\n  " + path + ": no fleet_cli_main";
      continue;
    }
    return run(argc, argv);  // the module stays loaded: its static objects die at exit
  }
  std::fprintf(stderr, "fleet: error: cannot load its commands (%s), looked for in %s and %s%s\n",
               FLEET_COMMAND_MODULE_FILE, candidates[0].c_str(), candidates[1].c_str(),
               errors.c_str());
  return EXIT_FAILURE;  // 1, as every failed fleet command
}
