// fleet_io's way to the OpenVDB functions (vdb_module.h): the ones linked into the program, or
// the module's, loaded the first time a .vdb file is read or written.
#include <dlfcn.h>

#include <mutex>
#include <string>

#include "fleet/volume.h"
#include "io/vdb_module.h"

// Weak: null unless fleet_io_vdb_objects is linked into the program (a weak reference does not
// pull it in).
extern "C" const fleet::io::detail::vdb_functions* fleet_io_vdb_functions()
    __attribute__((weak));

namespace fleet::io::detail {
namespace {

// The directory of the binary (executable or shared object) that holds this code.
std::string own_directory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&own_directory), &info) == 0 || !info.dli_fname)
    return ".";
  const std::string path = info.dli_fname;
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

const vdb_functions* load_module(std::string& failure) {
  const std::string path = own_directory() + "/" + vdb_module_file;
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr) {
    failure = dlerror();
    return nullptr;
  }
  using entry = const vdb_functions* (*)();
  auto get = reinterpret_cast<entry>(dlsym(module, "fleet_io_vdb_functions"));
  if (get == nullptr) {
    failure = path + " has no fleet_io_vdb_functions";
    return nullptr;
  }
  return get();  // the module stays loaded for the life of the process
}

}  // namespace

const vdb_functions& vdb() {
  static std::once_flag once;
  static const vdb_functions* functions = nullptr;
  static std::string failure;
  std::call_once(once, [] {
    functions = fleet_io_vdb_functions ? fleet_io_vdb_functions() : load_module(failure);
  });
  if (functions == nullptr)
    throw error("fleet: .vdb files need Fleet's OpenVDB module, which could not be loaded: " +
                failure);
  return *functions;
}

}  // namespace fleet::io::detail
