#include "io/reader_table.h"

namespace fleet::io::detail {
namespace {

const format_reader* const kReaders[] = {&vti_reader,       &pvti_reader, &vtk_legacy_reader,
                                         &metaimage_reader, &nrrd_reader, &nifti_reader,
                                         &dicom_reader,     &raw_reader,  &vdb_reader};

}  // namespace

std::span<const format_reader* const> format_readers() noexcept { return kReaders; }

const format_reader& reader_for(input_format f) {
  for (const format_reader* r : kReaders)
    if (r->format == f) return *r;
  throw error("fleet: unknown input format");
}

}  // namespace fleet::io::detail
