// A DICOM series: the files of one directory (vtkDICOMImageReader, on VTK's DICOMParser).
// Fuzzed by fuzz/fuzz_read_dicom.
#include <DICOMAppHelper.h>
#include <DICOMParser.h>
#include <vtkDICOMImageReader.h>
#include <vtkNew.h>

#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <utility>
#include <vector>

#include "io/reader_table.h"
#include "io/vtk_image_volume.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

/// DICOMParser::ReadHeader() on @p f. DICOMAppHelper 9.1's callbacks make a std::string of a
/// value without looking at its length: an empty or unreadable one (a null pointer) throws
/// std::logic_error out of the parser (found by fuzz/fuzz_read_dicom), which becomes a
/// fleet::error.
void read_dicom_header(const std::string& path, const fs::path& f, DICOMParser& parser) {
  try {
    parser.ReadHeader();
  } catch (const std::exception& e) {
    fail(path, "DICOM file '" + f.filename().string() + "': " + e.what());
  }
}

/// DICOMAppHelper whose callbacks first look at the value: 9.1's own read a number or a string
/// from it without looking at its length, and the parser passes a null pointer for an empty or
/// unreadable value (a SIGSEGV in HeightCallback, found by fuzz/fuzz_read_dicom). The callbacks
/// are virtual, and RegisterCallbacks() binds them by member pointer, so these overrides run.
class checked_dicom_helper : public DICOMAppHelper {
public:
  /// The first element whose value was missing, as (group, element).
  std::optional<std::pair<unsigned, unsigned>> missing;

#define FLEET_CHECKED_CALLBACK(name)                                                              \
  void name(DICOMParser* p, doublebyte g, doublebyte e, DICOMParser::VRTypes t, unsigned char* v, \
            quadbyte l) override {                                                                \
    if (!v || l <= 0) {                                                                           \
      if (!missing) missing = std::pair<unsigned, unsigned>(g, e);                                \
      return;                                                                                     \
    }                                                                                             \
    DICOMAppHelper::name(p, g, e, t, v, l);                                                       \
  }
  FLEET_CHECKED_CALLBACK(RescaleSlopeCallback)
  FLEET_CHECKED_CALLBACK(ArrayCallback)
  FLEET_CHECKED_CALLBACK(SliceNumberCallback)
  FLEET_CHECKED_CALLBACK(SliceLocationCallback)
  FLEET_CHECKED_CALLBACK(ImagePositionPatientCallback)
  FLEET_CHECKED_CALLBACK(ImageOrientationPatientCallback)
  FLEET_CHECKED_CALLBACK(SeriesUIDCallback)
  FLEET_CHECKED_CALLBACK(TransferSyntaxCallback)
  FLEET_CHECKED_CALLBACK(BitsAllocatedCallback)
  FLEET_CHECKED_CALLBACK(ToggleSwapBytesCallback)
  FLEET_CHECKED_CALLBACK(PixelSpacingCallback)
  FLEET_CHECKED_CALLBACK(HeightCallback)
  FLEET_CHECKED_CALLBACK(WidthCallback)
  FLEET_CHECKED_CALLBACK(PixelRepresentationCallback)
  FLEET_CHECKED_CALLBACK(PhotometricInterpretationCallback)
  FLEET_CHECKED_CALLBACK(RescaleOffsetCallback)
#undef FLEET_CHECKED_CALLBACK
};

/// DICOMParser 9.1 compares the transfer syntax (0002,0010) with strcmp() on the pointer it
/// read, null when the value is empty or lies past the end of the file (a SIGSEGV, found by
/// fuzz/fuzz_read_dicom). The file meta group after the "DICM" magic is explicit VR little endian
/// by the standard: each of its elements must lie within the file and the transfer syntax must
/// have a value.
void check_dicom_meta(const std::string& path, const fs::path& f) {
  const std::string h = file_head(f.string(), 1 << 16);
  std::error_code ec;
  const std::uint64_t size = fs::file_size(f, ec);
  auto u16 = [&](std::size_t at) {
    return std::uint16_t(std::uint8_t(h[at]) | std::uint8_t(h[at + 1]) << 8);
  };
  // DICOMParser reads the transfer syntax and the pixel data where its own walk of the records
  // finds them, and that walk goes on past records the walk of the meta group below stops at (a
  // group other than 2, a VR that is no VR, no "DICM" at byte 128): found by fuzz_read_dicom,
  // which reached its strcmp() of a null transfer syntax that way. So its walk is followed here,
  // as far as the first 64 KiB go: a record is a tag, then a VR with a 2-byte length, or OB, OW,
  // UN or SQ with 2 reserved bytes and a 4-byte length, or no VR (implicit) and a 4-byte length;
  // a length that is negative as a signed number is not skipped.
  //  - (0002,0010) must have a value of at least one byte, within the file;
  //  - the pixel data (7FE0,0010) must be within the file: DICOMParser keeps its stated length and
  //    the reader copies what memory held for the bytes a cut file lacks.
  auto u32 = [&](std::size_t at) {
    return std::uint32_t(u16(at)) | std::uint32_t(u16(at + 2)) << 16;
  };
  auto one_of = [](const std::string& vr, std::initializer_list<const char*> set) {
    for (const char* v : set)
      if (vr == v) return true;
    return false;
  };
  std::size_t at = h.size() >= 132 && h.compare(128, 4, "DICM") == 0 ? 132 : 0;
  for (int records = 0; at + 8 <= h.size() && records < 100000; ++records) {
    const std::uint16_t group = u16(at), element = u16(at + 2);
    const std::string vr = h.substr(at + 4, 2);
    std::uint32_t len;
    std::size_t value;
    if (one_of(vr, {"AW", "AE", "AS", "CS", "UI", "DA", "DS", "DT", "IS", "LO", "LT", "PN",
                    "ST", "TM", "UT", "SH", "FL", "SL", "AT", "UL", "US", "SS", "FD"})) {
      len = u16(at + 6);
      value = at + 8;
    } else if (one_of(vr, {"OB", "OW", "UN", "SQ"})) {
      if (at + 12 > h.size()) break;
      len = u32(at + 8);
      value = at + 12;
    } else {
      len = u32(at + 4);
      value = at + 8;
    }
    const bool undefined = len == 0xffffffffu;
    if (group == 0x0002 && element == 0x0010 &&
        (len == 0 || undefined || value + std::uint64_t(len) > size))
      fail(path, "DICOM file '" + f.filename().string() +
                     "': its transfer syntax (0002,0010) at "
                     "byte " +
                     std::to_string(at) + " is empty or runs past the end of the file");
    if (group == 0x7fe0 && element == 0x0010) {
      if (!undefined && value + std::uint64_t(len) > size)
        fail(path, "DICOM file '" + f.filename().string() + "': its pixel data (" +
                       std::to_string(len) + " bytes) runs past the end of the file (" +
                       std::to_string(size) + " bytes): cut short?");
      break;
    }
    if (undefined) break;  // a sequence of undefined length: the walk stops being followable
    at = value + (static_cast<std::int32_t>(len) > 0 ? std::size_t(len) : 0);
  }
  if (h.size() < 132 || h.compare(128, 4, "DICM") != 0) return;
  for (std::size_t pos = 132; pos + 8 <= h.size() && u16(pos) == 0x0002;) {
    const std::string vr = h.substr(pos + 4, 2);
    const bool long_form =
        vr == "OB" || vr == "OW" || vr == "OF" || vr == "SQ" || vr == "UT" || vr == "UN";
    if (long_form && pos + 12 > h.size()) break;
    const std::uint64_t len =
        long_form ? std::uint64_t(u16(pos + 8)) | std::uint64_t(u16(pos + 10)) << 16 : u16(pos + 6);
    const std::uint64_t header = long_form ? 12 : 8;
    if (pos + header + len > size || (u16(pos + 2) == 0x0010 && len == 0))
      fail(path, "DICOM file '" + f.filename().string() + "': its meta element (0002," +
                     std::to_string(u16(pos + 2)) + ") is empty or runs past the end of the file");
    pos += std::size_t(header + len);
  }
}

/// vtkDICOMImageReader 9.1 sizes the image by the first slice's header and then copies every
/// slice's pixel data with the first slice's byte count: a slice with less pixel data makes it
/// read past that slice's buffer (a heap overflow, found by fuzz/fuzz_read_dicom), one with more
/// write past the image. So each DICOM file of the directory is read here first, with the same
/// parser the reader uses (DICOMParser and DICOMAppHelper), and must hold exactly width x height
/// x components x bits-allocated / 8 bytes of pixel data, with the same dims and sample layout as
/// the others.
void check_dicom_slices(const std::string& path, const std::vector<fs::path>& files) {
  std::optional<std::array<long long, 4>> layout;  // width, height, components, bits
  for (const auto& f : files) {
    DICOMParser parser;
    if (!parser.OpenFile(f.string()) || !parser.IsDICOMFile())
      continue;  // the reader skips them too
    check_dicom_meta(path, f);
    checked_dicom_helper helper;
    helper.RegisterCallbacks(&parser);
    helper.RegisterPixelDataCallback(&parser);
    read_dicom_header(path, f, parser);
    if (helper.missing) {
      char tag[16];
      std::snprintf(tag, sizeof tag, "(%04x,%04x)", helper.missing->first, helper.missing->second);
      fail(path, "DICOM file '" + f.filename().string() + "': element " + tag +
                     " has no value (vtkDICOMImageReader 9.1 cannot read it then)");
    }
    void* data = nullptr;
    DICOMParser::VRTypes type{};
    unsigned long bytes = 0;
    helper.GetImageData(data, type, bytes);
    const std::array<long long, 4> l{helper.GetWidth(), helper.GetHeight(),
                                     helper.GetNumberOfComponents(), helper.GetBitsAllocated()};
    const std::string name = f.filename().string();
    if (l[0] < 1 || l[1] < 1 || l[2] < 1 || (l[3] != 8 && l[3] != 16 && l[3] != 32))
      fail(path, "DICOM file '" + name + "': " + std::to_string(l[0]) + "x" + std::to_string(l[1]) +
                     " pixels of " + std::to_string(l[2]) + " component(s), " +
                     std::to_string(l[3]) + " bits allocated (Fleet reads 8, 16 or 32 bits)");
    if (layout && *layout != l)
      fail(path, "DICOM file '" + name +
                     "' has another image size or sample layout than the series' others");
    layout = l;
    const unsigned long long due = static_cast<unsigned long long>(l[0] * l[1] * l[2]) * (l[3] / 8);
    if (!data || bytes != due)
      fail(path, "DICOM file '" + name + "' holds " + std::to_string(bytes) +
                     " bytes of pixel data, its header asks for " + std::to_string(due));
  }
}

volume read_dicom(const std::string& path, const read_options& opt) {
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(path, ec))
    if (entry.is_regular_file()) files.push_back(entry.path());
  if (ec || files.empty())
    fail(path, "the directory holds no files (a DICOM series is read from a directory)");
  check_dicom_slices(path, files);
  vtkNew<vtkDICOMImageReader> r;
  r->SetDirectoryName(path.c_str());
  update_reader(path, r);
  volume out = volume_from_image(path, r->GetOutput(), opt, input_format::dicom);
  // DICOM's PixelSpacing is "row spacing \ column spacing": the first value is the distance
  // between rows (along y), the second between columns (along x). vtkDICOMImageReader 9.1 takes
  // them the other way round; Fleet follows the standard.
  std::swap(out.view.spacing[0], out.view.spacing[1]);
  out.notes.push_back(
      "DICOM: as vtkDICOMImageReader orders it (rows and slices reversed, a 180-degree "
      "rotation about x); patient position and orientation are not applied");
  return out;
}

}  // namespace

// A directory, not a suffix, asks for DICOM (input_format_for_path()).
extern const format_reader dicom_reader{input_format::dicom, "dicom", {nullptr, nullptr},
                                        read_dicom,          nullptr, nullptr};

}  // namespace fleet::io::detail
