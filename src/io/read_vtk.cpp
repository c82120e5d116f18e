// Legacy VTK files holding STRUCTURED_POINTS (vtkDataSetReader). Fuzzed by fuzz/fuzz_read_vtk.
#include <vtkDataSetReader.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <cctype>
#include <fstream>
#include <vector>

#include "io/reader_table.h"
#include "io/vtk_image_volume.h"

namespace fleet::io::detail {
namespace {

/// vtkStructuredPointsReader (VTK 9.1) crashes on a FIELD block at the dataset level whose name
/// or array count cannot be read: its field-data reader returns null, and the caller uses it.
/// So the dataset-level keywords of a STRUCTURED_POINTS file are walked as that reader walks
/// them (tokens compared by their lowercase prefix), up to POINT_DATA or CELL_DATA, and such a
/// block is refused here. Keywords this walk does not know are left to VTK, which reports them.
void check_legacy_field_blocks(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string line;
  std::getline(f, line);  // the version line
  std::getline(f, line);  // the title: free text, not keywords
  std::vector<std::string> tokens;
  std::string t;
  std::size_t bytes = 0;
  while (tokens.size() < 4096 && bytes < (1u << 20) && f >> t) {
    bytes += t.size() + 1;
    tokens.push_back(t);
  }
  auto lower = [](std::string v) {
    for (char& ch : v) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return v;
  };
  auto starts = [](const std::string& v, const char* prefix) { return v.rfind(prefix, 0) == 0; };
  std::size_t i = 0;
  while (i < tokens.size() && lower(tokens[i]) != "dataset") ++i;
  if (i + 1 >= tokens.size() || !starts(lower(tokens[i + 1]), "structured_points")) return;
  for (i += 2; i < tokens.size();) {
    const std::string k = lower(tokens[i]);
    if (starts(k, "dimensions") || starts(k, "spacing") || starts(k, "aspect_ratio") ||
        starts(k, "origin")) {
      i += 4;
    } else if (starts(k, "field")) {
      const bool named = i + 1 < tokens.size();
      const bool counted = i + 2 < tokens.size() && !tokens[i + 2].empty() &&
                           tokens[i + 2].find_first_not_of("0123456789") == std::string::npos;
      if (!named || !counted)
        fail(path, "corrupt legacy VTK file: a FIELD block without a name and an array count");
      if (tokens[i + 2].find_first_not_of('0') != std::string::npos) return;  // arrays follow
      i += 3;
    } else {
      return;  // POINT_DATA, CELL_DATA, or a keyword VTK itself reports
    }
  }
}

/// vtkDataReader reads a binary legacy file cut inside its samples without a word. The samples
/// of the array named @p name start after its SCALARS line and the LOOKUP_TABLE line below it.
void check_legacy_complete(const std::string& path, const std::string& name, std::uint64_t bytes) {
  const std::string head = file_head(path, 1 << 16);
  const auto binary = head.find("\nBINARY");
  if (binary == std::string::npos || binary > 512) return;  // ASCII: VTK reports short reads
  const auto scalars = head.find("\nSCALARS " + name + " ");
  if (scalars == std::string::npos) return;
  const auto table = head.find("\nLOOKUP_TABLE", scalars + 1);
  if (table == std::string::npos) return;
  const auto start = head.find('\n', table + 1);
  if (start == std::string::npos) return;
  check_samples_fit(path, start + 1, bytes);
}

volume read_vtk_legacy(const std::string& path, const read_options& opt) {
  check_legacy_field_blocks(path);
  vtkNew<vtkDataSetReader> r;
  r->SetFileName(path.c_str());
  r->ReadAllScalarsOn();
  update_reader(path, r);
  vtkDataSet* ds = r->GetOutput();
  auto* image = vtkImageData::SafeDownCast(ds);
  if (ds && !image)
    fail(path, std::string("the file holds a ") + ds->GetClassName() +
                   ", not image data (STRUCTURED_POINTS)");
  volume out = volume_from_image(path, image, opt, input_format::vtk_legacy);
  check_legacy_complete(path, out.array_name, array_bytes(out));
  return out;
}

}  // namespace

extern const format_reader vtk_legacy_reader{input_format::vtk_legacy, "vtk",   {".vtk", nullptr},
                                             read_vtk_legacy,          nullptr, nullptr};

}  // namespace fleet::io::detail
