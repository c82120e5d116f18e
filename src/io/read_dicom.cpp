// A DICOM series: the files of one directory (vtkDICOMImageReader, on VTK's DICOMParser).
// Fuzzed by fuzz/fuzz_read_dicom.
#include <DICOMAppHelper.h>
#include <DICOMParser.h>
#include <vtkDICOMImageReader.h>
#include <vtkNew.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <utility>
#include <vector>

#include "io/reader_table.h"
#include "io/vtk_image_volume.h"

namespace fleet::io::detail {
namespace {

namespace fs = std::filesystem;

/// What checked_dicom_helper throws out of DICOMParser::ReadHeader() for an element without a
/// value, or with one cut short by the end of the file: (group, element).
struct dicom_missing_value {
  unsigned group;
  unsigned element;
};

/// DICOMAppHelper whose callbacks first look at the value: 9.1's own read a number or a string
/// from it without looking at its length, and the parser passes a null pointer for an empty or
/// unreadable value (a SIGSEGV in HeightCallback, found by fuzz/fuzz_read_dicom). The callbacks
/// are virtual, and RegisterCallbacks() binds them by member pointer, so these overrides run.
/// They throw rather than return: DICOMParser's own callback for the transfer syntax, which
/// ReadHeader() registers after the helper's, strcmp()s the same value (a SIGSEGV, found by
/// fuzz/fuzz_read_dicom), and throwing is the only way to keep it from being called. So every
/// record the parser's own walk reaches is checked, wherever that walk goes. The null value owns
/// no memory, so the parser leaks nothing when the exception passes through it.
class checked_dicom_helper : public DICOMAppHelper {
public:
#define FLEET_CHECKED_CALLBACK(name)                                                              \
  void name(DICOMParser* p, doublebyte g, doublebyte e, DICOMParser::VRTypes t, unsigned char* v, \
            quadbyte l) override {                                                                \
    if (!v || l <= 0 || p->GetDICOMFile()->Tell() < 0) throw dicom_missing_value{g, e};           \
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
  FLEET_CHECKED_CALLBACK(PixelDataCallback)
#undef FLEET_CHECKED_CALLBACK
};

/// DICOMParser::ReadHeader() on @p f with a checked_dicom_helper's callbacks. DICOMAppHelper
/// 9.1's callbacks make a std::string of a value without looking at its length: an empty or
/// unreadable one throws std::logic_error out of the parser (found by fuzz/fuzz_read_dicom). Both
/// that and a missing value become a fleet::error.
void read_dicom_header(const std::string& path, const fs::path& f, DICOMParser& parser) {
  try {
    parser.ReadHeader();
  } catch (const dicom_missing_value& m) {
    char tag[16];
    std::snprintf(tag, sizeof tag, "(%04x,%04x)", m.group, m.element);
    fail(path, "DICOM file '" + f.filename().string() + "': element " + tag +
                   " has no value, or one cut short (vtkDICOMImageReader 9.1 cannot read it then)");
  } catch (const std::exception& e) {
    fail(path, "DICOM file '" + f.filename().string() + "': " + e.what());
  }
}

/// DICOMParser 9.1 walks a file's records to its end, reading the value of each record it has a
/// callback for into a buffer of the record's stated length (new char[length + 1]) and seeking
/// past the others. A record whose header or value runs past the end of the file makes it
/// allocate what the length says (up to 2 GiB) and hand on bytes memory held; a cut header leaves
/// the length uninitialised. So its walk is followed here, record by record as it reads them,
/// and every record must lie within the file. The walk starts after a "DICM" magic at byte 0,
/// else after one at byte 128, else at byte 0 (IsDICOMFile() has said yes); a record is a tag,
/// then one of the parser's VRs with a 2-byte length, or OB, OW, UN, UT or SQ with 2 reserved
/// bytes and a 4-byte length, or no VR (implicit) and a 4-byte length; a length that is not
/// positive as a signed number advances nothing.
void check_dicom_records(const std::string& path, const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::error_code ec;
  const std::uint64_t size = fs::file_size(f, ec);
  if (!in || ec) fail(path, "cannot read DICOM file '" + f.filename().string() + "'");
  auto read_at = [&](std::uint64_t at, std::size_t n) {
    std::array<unsigned char, 12> b{};
    in.clear();
    in.seekg(std::streamoff(at));
    in.read(reinterpret_cast<char*>(b.data()), std::streamsize(n));
    return b;
  };
  auto u16 = [](const unsigned char* b) { return std::uint16_t(b[0] | b[1] << 8); };
  auto u32 = [&](const unsigned char* b) {
    return std::uint32_t(u16(b)) | std::uint32_t(u16(b + 2)) << 16;
  };
  auto is_vr = [](std::uint16_t vr, std::initializer_list<const char*> set) {
    for (const char* v : set)
      if (vr == std::uint16_t(std::uint8_t(v[0]) | std::uint8_t(v[1]) << 8)) return true;
    return false;
  };
  auto cut = [&](std::uint64_t at, const char* what, std::uint16_t group, std::uint16_t element) {
    char tag[16];
    std::snprintf(tag, sizeof tag, "(%04x,%04x)", group, element);
    const char* name = group == 0x7fe0 && element == 0x0010   ? " (the pixel data)"
                       : group == 0x0002 && element == 0x0010 ? " (the transfer syntax)"
                                                              : "";
    fail(path, "DICOM file '" + f.filename().string() + "': the " + what + " of record " + tag +
                   name + " at byte " + std::to_string(at) + " runs past the end of the file (" +
                   std::to_string(size) + " bytes): cut short?");
  };
  const auto head = read_at(0, 4);
  const auto at128 = size >= 132 ? read_at(128, 4) : std::array<unsigned char, 12>{};
  auto magic = [](const std::array<unsigned char, 12>& b) {
    return std::memcmp(b.data(), "DICM", 4) == 0;
  };
  std::uint64_t at = size >= 4 && magic(head) ? 4 : magic(at128) ? 132 : 0;
  while (at < size) {
    const auto r = read_at(at, 8);
    const std::uint16_t group = u16(r.data()), element = u16(r.data() + 2);
    if (at + 8 > size) cut(at, "header", group, element);
    const std::uint16_t vr = u16(r.data() + 4);
    std::uint64_t value;
    std::int32_t length;
    if (is_vr(vr, {"AW", "AE", "AS", "CS", "UI", "DA", "DS", "DT", "IS", "LO", "LT",
                   "PN", "ST", "TM", "SH", "FL", "SL", "AT", "UL", "US", "SS", "FD"})) {
      length = u16(r.data() + 6);
      value = at + 8;
    } else if (is_vr(vr, {"OB", "OW", "UN", "UT", "SQ"})) {
      if (at + 12 > size) cut(at, "header", group, element);
      length = std::int32_t(u32(read_at(at + 8, 4).data()));
      value = at + 12;
    } else {
      length = std::int32_t(u32(r.data() + 4));
      value = at + 8;
    }
    if (length > 0 && value + std::uint64_t(length) > size) cut(at, "value", group, element);
    at = value + (length > 0 ? std::uint64_t(length) : 0);
  }
}

/// vtkDICOMImageReader 9.1 sizes the image by the first slice's header and then copies every
/// slice's pixel data with the first slice's byte count: a slice with less pixel data makes it
/// read past that slice's buffer (a heap overflow, found by fuzz/fuzz_read_dicom), one with more
/// write past the image. So each DICOM file of the directory is read here first, with the same
/// parser the reader uses (DICOMParser and DICOMAppHelper), and must hold exactly width x height
/// x components x bits-allocated / 8 bytes of pixel data, with the same dims and sample layout as
/// the others. A directory without one DICOM file is refused here too: the reader's own message
/// for it ("Couldn't get sorted files") does not say what is wrong.
void check_dicom_slices(const std::string& path, const std::vector<fs::path>& files) {
  std::optional<std::array<long long, 4>> layout;  // width, height, components, bits
  for (const auto& f : files) {
    DICOMParser parser;
    if (!parser.OpenFile(f.string()) || !parser.IsDICOMFile())
      continue;  // the reader skips them too
    check_dicom_records(path, f);
    checked_dicom_helper helper;
    helper.RegisterCallbacks(&parser);
    helper.RegisterPixelDataCallback(&parser);
    read_dicom_header(path, f, parser);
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
  if (!layout)
    fail(path, "none of the directory's " + std::to_string(files.size()) +
                   " file(s) is a DICOM file (a DICOM series is read from a directory of them)");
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
// Named in reader_table.cpp.
extern const format_reader dicom_reader{input_format::dicom, nullptr, {nullptr, nullptr},
                                        read_dicom,          nullptr, nullptr};

}  // namespace fleet::io::detail
