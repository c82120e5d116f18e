// find_mri_volume(): where a real MRI volume can be found on this machine.
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "fleet/data_gen.h"

namespace fleet::data_gen {

namespace {

bool is_file(const char* path) {
  std::error_code ec;
  return path && *path && std::filesystem::is_regular_file(path, ec);
}

}  // namespace

std::string find_mri_volume() {
  if (const char* env = std::getenv("FLEET_MRI_VOLUME"); is_file(env)) return env;
  // Debian's insighttoolkit5-examples, best first.
  static const char* const candidates[] = {
      "/usr/share/doc/insighttoolkit5-examples/examples/Data/KmeansTest_T1UCharRaw.nii.gz",
      "/usr/share/doc/insighttoolkit5-examples/examples/Data/BrainProtonDensity3Slices.mha",
  };
  for (const char* c : candidates)
    if (is_file(c)) return c;
  return {};
}

}  // namespace fleet::data_gen
