// load_io_module (io_module.h): dlopen beside this binary.
#include "io/io_module.h"

#include <dlfcn.h>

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

}  // namespace

const void* load_io_module(const char* file, const char* entry, std::string& failure) {
  const std::string path = own_directory() + "/" + file;
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr) {
    failure = dlerror();
    return nullptr;
  }
  using entry_fn = const void* (*)();
  auto get = reinterpret_cast<entry_fn>(dlsym(module, entry));
  if (get == nullptr) {
    failure = path + " has no " + entry;
    return nullptr;
  }
  return get();
}

}  // namespace fleet::io::detail
