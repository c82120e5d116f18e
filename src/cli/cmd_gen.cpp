// fleet gen: writes a generated volume (data_gen) to a file: .vti, .nii/.nii.gz, .mha, raw with a
// JSON sidecar, or .vdb.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "commands.h"
#include "fleet/data_gen.h"
#include "io/volume_writer.h"

namespace fleet::cli {
namespace {

void gen_usage(std::FILE* out) {
  std::fputs(
      "usage: fleet gen KIND [--size N | --dims NX,NY,NZ] [--type T] [--spacing SX,SY,SZ]\n"
      "                 [--origin OX,OY,OZ] [--periods P] [--seed S] [--format F] -o FILE\n"
      "\n"
      "Generates a volume and writes it.\n"
      "  KIND        sphere | gyroid | tangle | wavelet | marschner_lobb | noise | shepp_logan\n"
      "  --size N    N samples per axis (default 64); --dims for a non-cubic volume\n"
      "  --type T    int8 | uint8 | int16 | uint16 | int32 | uint32 | int64 | uint64 |\n"
      "              float32 | float64 (default float32)\n"
      "  --periods P gyroid periods across the volume (default 8); --seed S for noise\n"
      "  --format F  vti | nifti | metaimage | raw | vdb (default: by the extension of FILE:\n"
      "              .vti, .nii, .nii.gz, .mha, .raw (+ FILE.json), .vdb)\n",
      out);
}

template <class T, std::size_t N>
std::array<T, N> parse_list(std::string_view flag, const char* text) {
  std::array<T, N> out{};
  std::stringstream ss(text);
  std::string item;
  std::size_t n = 0;
  while (std::getline(ss, item, ',')) {
    if (n == N) break;
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || !end || *end != '\0')
      throw usage_error(std::string(flag) + " needs " + std::to_string(N) +
                        " comma-separated numbers, got '" + text + "'");
    out[n++] = static_cast<T>(v);
  }
  if (n != N || std::getline(ss, item, ','))
    throw usage_error(std::string(flag) + " needs " + std::to_string(N) +
                      " comma-separated numbers, got '" + text + "'");
  return out;
}

scalar_type parse_type(const char* text) {
  for (scalar_type t : {scalar_type::int8, scalar_type::uint8, scalar_type::int16,
                        scalar_type::uint16, scalar_type::int32, scalar_type::uint32,
                        scalar_type::int64, scalar_type::uint64, scalar_type::float32,
                        scalar_type::float64})
    if (std::string_view(text) == scalar_type_name(t)) return t;
  throw usage_error(std::string("unknown --type '") + text + "' (see fleet gen --help)");
}

}  // namespace

int cmd_gen(int argc, char** argv) {
  data_gen::field_params p;
  p.dims = {64, 64, 64};
  std::string output;
  std::optional<io::volume_format> format;
  bool have_kind = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) throw usage_error(std::string(a) + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      gen_usage(stdout);
      return 0;
    } else if (a == "--size") {
      const auto d = parse_list<std::int64_t, 1>(a, next())[0];
      p.dims = {d, d, d};
    } else if (a == "--dims") {
      p.dims = parse_list<std::int64_t, 3>(a, next());
    } else if (a == "--type") {
      p.type = parse_type(next());
    } else if (a == "--spacing") {
      p.spacing = parse_list<double, 3>(a, next());
    } else if (a == "--origin") {
      p.origin = parse_list<double, 3>(a, next());
    } else if (a == "--periods") {
      p.periods = parse_list<double, 1>(a, next())[0];
    } else if (a == "--seed") {
      p.seed = static_cast<std::uint64_t>(parse_list<double, 1>(a, next())[0]);
    } else if (a == "--format") {
      try {
        format = io::parse_volume_format(next());
      } catch (const error& e) {
        throw usage_error(e.what());
      }
    } else if (a == "-o" || a == "--output") {
      output = next();
    } else if (!a.empty() && a[0] == '-') {
      throw usage_error("unknown option '" + std::string(a) + "' (see fleet gen --help)");
    } else if (!have_kind) {
      try {
        p.kind = data_gen::parse_field_kind(a);
      } catch (const error& e) {
        throw usage_error(e.what());
      }
      have_kind = true;
    } else {
      throw usage_error("unexpected argument '" + std::string(a) + "'");
    }
  }
  if (!have_kind) throw usage_error("which field? (sphere, gyroid, tangle, ...; see --help)");
  if (output.empty()) throw usage_error("no output file (-o FILE)");
  if (!format) {
    try {
      format = io::volume_format_for_path(output);
    } catch (const error& e) {
      throw usage_error(e.what());
    }
  }
  p.validate();
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  const data_gen::volume vol = data_gen::make_field(p);
  const double gen_s = std::chrono::duration<double>(clock::now() - t0).count();
  t0 = clock::now();
  io::write_volume(output, vol.view(), format);
  const double write_s = std::chrono::duration<double>(clock::now() - t0).count();
  std::printf("fleet gen: %s %lldx%lldx%lld %s, generated in %.2f s, wrote %s (%s) in %.2f s\n",
              data_gen::field_kind_name(p.kind), static_cast<long long>(p.dims[0]),
              static_cast<long long>(p.dims[1]), static_cast<long long>(p.dims[2]),
              scalar_type_name(p.type), gen_s, output.c_str(), io::volume_format_name(*format),
              write_s);
  return 0;
}

}  // namespace fleet::cli
