#include "io/reader_table.h"

#include "io/vtk_module.h"

namespace fleet::io::detail {
namespace {

template <input_format F>
const format_reader& from_vtk_module() {
  return vtk().reader(F);
}

// The formats read through the VTK module: their names and suffixes, the functions there. (NIfTI's
// entry is read_nifti_plain.cpp's: plain files are read without VTK.)
const format_reader vti_format{input_format::vti,   "vti",   {".vti", nullptr}, nullptr, nullptr,
                               nullptr,             from_vtk_module<input_format::vti>};
const format_reader pvti_format{input_format::pvti, "pvti",  {".pvti", nullptr}, nullptr, nullptr,
                                nullptr,            from_vtk_module<input_format::pvti>};
const format_reader vtk_legacy_format{input_format::vtk_legacy, "vtk", {".vtk", nullptr},
                                      nullptr, nullptr, nullptr,
                                      from_vtk_module<input_format::vtk_legacy>};
const format_reader dicom_format{input_format::dicom, "dicom", {nullptr, nullptr}, nullptr,
                                 nullptr, nullptr, from_vtk_module<input_format::dicom>};

const format_reader* const kReaders[] = {&vti_format,       &pvti_format, &vtk_legacy_format,
                                         &metaimage_reader, &nrrd_reader, &nifti_format,
                                         &dicom_format,     &raw_reader,  &vdb_reader};

}  // namespace

std::span<const format_reader* const> format_readers() noexcept { return kReaders; }

const format_reader& reader_for(input_format f) {
  for (const format_reader* r : kReaders)
    if (r->format == f) return r->module_entry ? r->module_entry() : *r;
  throw error("fleet: unknown input format");
}

}  // namespace fleet::io::detail
