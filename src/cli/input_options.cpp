#include "input_options.h"

#include "fleet/interactive.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string_view>

#include "commands.h"

namespace fleet::cli {
namespace {

template <class T>
std::array<T, 3> parse_three(const std::string& flag, const char* text) {
  std::array<T, 3> out{};
  std::stringstream ss(text);
  std::string item;
  std::size_t n = 0;
  while (std::getline(ss, item, ',')) {
    if (n == 3) throw usage_error(flag + " needs 3 comma-separated numbers, got '" + text + "'");
    out[n++] = static_cast<T>(parse_number(flag, item.c_str()));
  }
  if (n != 3) throw usage_error(flag + " needs 3 comma-separated numbers, got '" + text + "'");
  return out;
}

}  // namespace

double parse_number(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (!*text || !end || *end != '\0' || !std::isfinite(v))
    throw usage_error(flag + " needs a finite number, got '" + text + "'");
  return v;
}

long parse_integer(const std::string& flag, const char* text, long lo, long hi) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (!*text || !end || *end != '\0' || v < lo || v > hi)
    throw usage_error(flag + " needs an integer in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], got '" + text + "'");
  return v;
}

bool parse_input_option(int argc, char** argv, int& i, io::read_options& opt) {
  const std::string a = argv[i];
  auto next = [&]() -> const char* {
    if (i + 1 >= argc) throw usage_error(a + " needs a value");
    return argv[++i];
  };
  if (a == "--array") {
    opt.array = next();
  } else if (a == "--input-format") {
    try {
      opt.format = io::parse_input_format(next());
    } catch (const error& e) {
      throw usage_error(e.what());
    }
  } else if (a == "--dims") {
    const auto d = parse_three<double>(a, next());
    std::array<std::int64_t, 3> dims{};
    for (int k = 0; k < 3; ++k) {
      if (d[k] < 1 || d[k] != std::floor(d[k]) || d[k] > 1e12)
        throw usage_error("--dims needs 3 positive integers");
      dims[k] = static_cast<std::int64_t>(d[k]);
    }
    opt.raw_dims = dims;
  } else if (a == "--type") {
    const std::string_view t = next();
    bool found = false;
    for (scalar_type st : {scalar_type::int8, scalar_type::uint8, scalar_type::int16,
                           scalar_type::uint16, scalar_type::int32, scalar_type::uint32,
                           scalar_type::int64, scalar_type::uint64, scalar_type::float32,
                           scalar_type::float64})
      if (t == scalar_type_name(st)) {
        opt.raw_type = st;
        found = true;
      }
    if (!found)
      throw usage_error("unknown --type '" + std::string(t) +
                        "' (int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64)");
  } else if (a == "--spacing") {
    opt.raw_spacing = parse_three<double>(a, next());
  } else if (a == "--origin") {
    opt.raw_origin = parse_three<double>(a, next());
  } else if (a == "--offset") {
    opt.raw_offset = static_cast<std::uint64_t>(parse_integer(a, next(), 0, 1L << 40));
  } else {
    return false;
  }
  return true;
}

void print_input_options_help(std::FILE* out) {
  std::fputs(
      "input (the format comes from the extension, or a directory for a DICOM series):\n"
      "  .vti .vtk .mha .mhd .nrrd .nhdr .nii .nii.gz .raw .bin .vdb, DICOM directory\n"
      "  --input-format F  vti | vtk | metaimage | nrrd | nifti | dicom | raw | vdb\n"
      "  --array NAME      the point array (VTK formats) or grid (.vdb) to read\n"
      "  raw input: the layout from FILE.json (as fleet gen writes it), or\n"
      "  --dims NX,NY,NZ --type T [--spacing SX,SY,SZ] [--origin OX,OY,OZ] [--offset BYTES]\n"
      "                    (x fastest, little-endian; T int8 ... uint64, float32, float64)\n",
      out);
}

volume_view strided_view(const volume_view& v, int k) {
  if (k <= 1) return v;
  return fleet::strided_view(v, {k, k, k});  // the interactive mode's strided view (no copy)
}

}  // namespace fleet::cli
