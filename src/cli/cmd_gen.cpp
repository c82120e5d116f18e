// fleet gen: writes a generated volume (data_gen) to a file: .vti, .nii/.nii.gz, .mha, raw with a
// JSON sidecar, or .vdb. A field (sphere, gyroid, ...) or a label map (voronoi: --cells N seeded
// regions labelled 1..N).
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <cstdint>
#include <string>

#include "commands.h"
#include "fleet/data_gen.h"
#include "io/volume_writer.h"
#include "series_commands.h"

namespace fleet::cli {
namespace {

/// What fleet gen's command line sets.
struct gen_args {
  data_gen::field_params p;
  std::string output;
  std::optional<io::volume_format> format;
  std::string kind;
  std::int64_t cells = 100;
  const CLI::Option* type = nullptr;  // --type, to tell whether it was given
  std::int64_t steps = 1;             // --steps: a series (gen_series.cpp)
  double change = 0.1, dt = 1.0;
};

/// The label maps fleet gen writes besides data_gen's fields.
constexpr const char* kLabelKinds = "voronoi";

int run_gen(gen_args& a) {
  data_gen::field_params& p = a.p;
  const std::string& output = a.output;
  std::optional<io::volume_format>& format = a.format;
  if (a.kind.empty())
    throw usage_error("which field? (sphere, gyroid, tangle, ..., voronoi; see --help)");
  if (a.steps > 1 || a.kind == "front") {
    if (a.kind != "gyroid" && a.kind != "sphere" && a.kind != "front")
      throw usage_error("a series (--steps) is a gyroid, a sphere or a front, not '" + a.kind + "'");
    if (output.empty()) throw usage_error("no output file (-o FILE)");
    gen_series_args s;
    s.kind = a.kind;
    s.p = p;
    s.steps = a.steps;
    s.change = a.change;
    s.dt = a.dt;
    s.output = output;
    s.format = format;
    return run_gen_series(s);
  }
  const bool labels = a.kind == kLabelKinds;
  if (!labels) p.kind = usage_checked([&] { return data_gen::parse_field_kind(a.kind); });
  if (output.empty()) throw usage_error("no output file (-o FILE)");
  if (!format) format = usage_checked([&] { return io::volume_format_for_path(output); });
  // A label map holds integers: uint16 unless --type says otherwise.
  if (labels && a.type->count() == 0) p.type = scalar_type::uint16;
  if (!labels) p.validate();
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  const data_gen::volume vol =
      labels ? data_gen::make_voronoi_labels(p.dims, a.cells, p.seed, p.type) : data_gen::make_field(p);
  volume_view view = vol.view();
  view.spacing = p.spacing;  // the label generator places its map at spacing 1, origin 0
  view.origin = p.origin;
  const double gen_s = std::chrono::duration<double>(clock::now() - t0).count();
  t0 = clock::now();
  io::write_volume(output, view, format);
  const double write_s = std::chrono::duration<double>(clock::now() - t0).count();
  const std::string what =
      labels ? "voronoi label map (" + std::to_string(a.cells) + " labels)" : data_gen::field_kind_name(p.kind);
  std::printf("fleet gen: %s %lldx%lldx%lld %s, generated in %.2f s, wrote %s (%s) in %.2f s\n",
              what.c_str(), static_cast<long long>(p.dims[0]),
              static_cast<long long>(p.dims[1]), static_cast<long long>(p.dims[2]),
              scalar_type_name(p.type), gen_s, output.c_str(), io::volume_format_name(*format),
              write_s);
  return 0;
}

}  // namespace

command_run setup_gen(CLI::App& sub) {
  auto a = std::make_shared<gen_args>();
  a->p.dims = {64, 64, 64};
  sub.add_option("KIND", a->kind, std::string(kFieldKinds) + " | " + kLabelKinds)
      ->check(accepted_by([](const std::string& k) {
        if (k != kLabelKinds && k != "front") data_gen::parse_field_kind(k);
        return 0;
      }))
      ->type_name("KIND");
  sub.add_option_function<long long>(
         "--size",
         [a](long long n) {
           a->p.dims = {n, n, n};
         },
         "N samples per axis (default 64); --dims for a non-cubic volume")
      ->check(integer_in(1, 1LL << 40))
      ->type_name("N");
  add_three_option(sub, "--dims", a->p.dims, "samples per axis", true)->type_name("NX,NY,NZ");
  a->type = add_parsed_option(sub, "--type", a->p.type, parse_scalar_type,
                              "int8 | uint8 | int16 | uint16 | int32 | uint32 | int64 | uint64 | "
                              "float32 | float64 (default float32; uint16 for a label map)")
                  ->type_name("T");
  add_three_option(sub, "--spacing", a->p.spacing, "spacing (default 1,1,1)")
      ->type_name("SX,SY,SZ");
  add_three_option(sub, "--origin", a->p.origin, "origin (default 0,0,0)")->type_name("OX,OY,OZ");
  add_field_detail_options(sub, a->p);
  sub.add_option("--cells", a->cells, "voronoi: the number of regions, labelled 1..N (default 100)")
      ->check(integer_in(1, 1LL << 40))
      ->type_name("N");
  add_parsed_option(
      sub, "--format", a->format, [](const std::string& s) { return io::parse_volume_format(s); },
      "vti | nifti | metaimage | raw | vdb (default: by the extension of FILE: "
      ".vti, .nii, .nii.gz, .mha, .raw (+ FILE.json), .vdb)")
      ->type_name("F");
  sub.add_option("--steps", a->steps,
                 "a series of N steps (gyroid, sphere, front): .pvd, a %03d name, 4D .nii, .raw")
      ->check(integer_in(1, 32767))
      ->type_name("N");
  sub.add_option("--change", a->change, "front: the width of the moving front, a fraction of z")
      ->check(number_above(0, 1))
      ->type_name("F");
  sub.add_option("--dt", a->dt, "a series: the time between steps (default 1)")
      ->check(number_above(0, 1e30))
      ->type_name("DT");
  sub.add_option("-o,--output", a->output, "the volume file")->type_name("FILE");
  return [a] { return run_gen(*a); };
}

}  // namespace fleet::cli
