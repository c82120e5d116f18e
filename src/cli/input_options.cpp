#include "input_options.h"

#include "fleet/interactive.h"
#include "options.h"

namespace fleet::cli {

void add_input_options(CLI::App& app, io::read_options& opt, const std::string& origin_option) {
  const std::string group = "input";
  app.add_option("--array", opt.array, "the point array (VTK formats) or grid (.vdb) to read")
      ->type_name("NAME")
      ->group(group);
  add_parsed_option(
      app, "--input-format", opt.format,
      [](const std::string& s) { return io::parse_input_format(s); },
      "vti | vtk | metaimage | nrrd | nifti | dicom | raw | vdb (default: by the "
      "extension: .vti .vtk .mha .mhd .nrrd .nhdr .nii .nii.gz .raw .bin .vdb, or "
      "a directory for a DICOM series)")
      ->type_name("F")
      ->group(group);
  add_three_option(
      app, "--dims",
      [&opt](const std::array<double, 3>& d) {
        opt.raw_dims = std::array<std::int64_t, 3>{static_cast<std::int64_t>(d[0]),
                                                   static_cast<std::int64_t>(d[1]),
                                                   static_cast<std::int64_t>(d[2])};
      },
      "raw input: samples per axis, x fastest, little-endian (default: the layout in FILE.json, "
      "as fleet gen writes it)",
      true)
      ->type_name("NX,NY,NZ")
      ->group(group);
  add_parsed_option(app, "--type", opt.raw_type, parse_scalar_type,
                    "raw input: int8 ... uint64, float32, float64 (default float32)")
      ->type_name("T")
      ->group(group);
  add_three_option(app, "--spacing", opt.raw_spacing, "raw input: spacing (default 1,1,1)")
      ->type_name("SX,SY,SZ")
      ->group(group);
  add_three_option(app, origin_option, opt.raw_origin, "raw input: origin (default 0,0,0)")
      ->type_name("OX,OY,OZ")
      ->group(group);
  app.add_option("--offset", opt.raw_offset, "raw input: bytes to skip at the start (default 0)")
      ->check(integer_in(0, 1LL << 40))
      ->type_name("BYTES")
      ->group(group);
  app.add_option("--max-input-size", opt.memory_limit,
                 "refuse an input whose samples would take more memory than SIZE, in bytes or "
                 "with a unit (256MB, 2GB: powers of 1024), before they are read where the "
                 "file's header tells (default: the memory available)")
      ->transform(CLI::AsSizeValue(false))
      ->type_name("SIZE")
      ->group(group);
}

volume_view strided_view(const volume_view& v, int k) {
  if (k <= 1) return v;
  return fleet::strided_view(v, {k, k, k});  // the interactive mode's strided view (no copy)
}

}  // namespace fleet::cli
