// fleet gen: writes a generated volume (data_gen) to a file: .vti, .nii/.nii.gz, .mha, raw with a
// JSON sidecar, or .vdb.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "fleet/data_gen.h"
#include "io/volume_writer.h"

namespace fleet::cli {
namespace {

/// What fleet gen's command line sets.
struct gen_args {
  data_gen::field_params p;
  std::string output;
  std::optional<io::volume_format> format;
  const CLI::Option* kind = nullptr;  // the KIND positional, to tell whether it was given
};

int run_gen(gen_args& a) {
  data_gen::field_params& p = a.p;
  const std::string& output = a.output;
  std::optional<io::volume_format>& format = a.format;
  if (a.kind->count() == 0)
    throw usage_error("which field? (sphere, gyroid, tangle, ...; see --help)");
  if (output.empty()) throw usage_error("no output file (-o FILE)");
  if (!format) format = usage_checked([&] { return io::volume_format_for_path(output); });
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

}  // namespace

command_run setup_gen(CLI::App& sub) {
  auto a = std::make_shared<gen_args>();
  a->p.dims = {64, 64, 64};
  a->kind = add_field_kind_option(sub, "KIND", a->p.kind, kFieldKinds);
  sub.add_option_function<long long>(
         "--size",
         [a](long long n) {
           a->p.dims = {n, n, n};
         },
         "N samples per axis (default 64); --dims for a non-cubic volume")
      ->check(integer_in(1, 1LL << 40))
      ->type_name("N");
  add_three_option(sub, "--dims", a->p.dims, "samples per axis", true)->type_name("NX,NY,NZ");
  add_parsed_option(sub, "--type", a->p.type, parse_scalar_type,
                    "int8 | uint8 | int16 | uint16 | int32 | uint32 | int64 | uint64 | float32 | "
                    "float64 (default float32)")
      ->type_name("T");
  add_three_option(sub, "--spacing", a->p.spacing, "spacing (default 1,1,1)")
      ->type_name("SX,SY,SZ");
  add_three_option(sub, "--origin", a->p.origin, "origin (default 0,0,0)")->type_name("OX,OY,OZ");
  add_field_detail_options(sub, a->p);
  add_parsed_option(
      sub, "--format", a->format, [](const std::string& s) { return io::parse_volume_format(s); },
      "vti | nifti | metaimage | raw | vdb (default: by the extension of FILE: "
      ".vti, .nii, .nii.gz, .mha, .raw (+ FILE.json), .vdb)")
      ->type_name("F");
  sub.add_option("-o,--output", a->output, "the volume file")->type_name("FILE");
  return [a] { return run_gen(*a); };
}

}  // namespace fleet::cli
