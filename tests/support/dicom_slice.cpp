#include "support/dicom_slice.h"

#include <cstdint>
#include <cstdio>
#include <string>

namespace fleet::test {
namespace {

/// Data elements in explicit VR little endian: tag, VR, length, value.
class dicom_writer {
public:
  void str(std::uint16_t g, std::uint16_t e, const char* vr, std::string v, char pad = ' ') {
    if (v.size() % 2) v += pad;
    tag(g, e, vr);
    u16(std::uint16_t(v.size()));
    out_ += v;
  }
  void us(std::uint16_t g, std::uint16_t e, std::uint16_t v) {
    tag(g, e, "US");
    u16(2);
    u16(v);
  }
  void ul(std::uint16_t g, std::uint16_t e, std::uint32_t v) {
    tag(g, e, "UL");
    u16(4);
    u32(v);
  }
  void ow(std::uint16_t g, std::uint16_t e, const void* data, std::uint32_t bytes) {
    tag(g, e, "OW");
    u16(0);
    u32(bytes);
    out_.append(static_cast<const char*>(data), bytes);
  }
  std::string take() { return std::move(out_); }

private:
  void tag(std::uint16_t g, std::uint16_t e, const char* vr) {
    u16(g);
    u16(e);
    out_.append(vr, 2);
  }
  void u16(std::uint16_t v) { out_.append(reinterpret_cast<const char*>(&v), 2); }
  void u32(std::uint32_t v) { out_.append(reinterpret_cast<const char*>(&v), 4); }
  std::string out_;
};

}  // namespace

std::string dicom_slice(const volume_view& v, int k) {
  const int cols = int(v.dims[0]), rows = int(v.dims[1]);
  const auto* samples = static_cast<const std::int16_t*>(v.data) + std::size_t(k) * cols * rows;
  const std::string syntax = "1.2.840.10008.1.2.1";           // explicit VR little endian
  const std::string sop_class = "1.2.840.10008.5.1.4.1.1.2";  // CT image storage
  const std::string instance = "1.2.3.4.5." + std::to_string(k + 1);
  dicom_writer meta;
  meta.str(0x0002, 0x0002, "UI", sop_class, '\0');
  meta.str(0x0002, 0x0003, "UI", instance, '\0');
  meta.str(0x0002, 0x0010, "UI", syntax, '\0');
  const std::string meta_body = meta.take();
  dicom_writer head;
  head.ul(0x0002, 0x0000, std::uint32_t(meta_body.size()));
  dicom_writer ds;
  ds.str(0x0008, 0x0016, "UI", sop_class, '\0');
  ds.str(0x0008, 0x0018, "UI", instance, '\0');
  ds.str(0x0008, 0x0060, "CS", "CT");
  char buf[128];
  std::snprintf(buf, sizeof buf, "%g", v.spacing[2]);
  ds.str(0x0018, 0x0050, "DS", buf);
  ds.str(0x0020, 0x000d, "UI", "1.2.3.4", '\0');
  ds.str(0x0020, 0x000e, "UI", "1.2.3.4.5", '\0');
  ds.str(0x0020, 0x0013, "IS", std::to_string(k + 1));
  std::snprintf(buf, sizeof buf, "%g\\%g\\%g", v.origin[0], v.origin[1],
                v.origin[2] + k * v.spacing[2]);
  ds.str(0x0020, 0x0032, "DS", buf);
  ds.str(0x0020, 0x0037, "DS", "1\\0\\0\\0\\1\\0");
  std::snprintf(buf, sizeof buf, "%g", v.origin[2] + k * v.spacing[2]);
  ds.str(0x0020, 0x1041, "DS", buf);
  ds.us(0x0028, 0x0002, 1);
  ds.str(0x0028, 0x0004, "CS", "MONOCHROME2");
  ds.us(0x0028, 0x0010, std::uint16_t(rows));
  ds.us(0x0028, 0x0011, std::uint16_t(cols));
  std::snprintf(buf, sizeof buf, "%g\\%g", v.spacing[1],
                v.spacing[0]);  // row spacing, column spacing
  ds.str(0x0028, 0x0030, "DS", buf);
  ds.us(0x0028, 0x0100, 16);
  ds.us(0x0028, 0x0101, 16);
  ds.us(0x0028, 0x0102, 15);
  ds.us(0x0028, 0x0103, 1);
  ds.ow(0x7fe0, 0x0010, samples, std::uint32_t(cols * rows * 2));
  return std::string(128, '\0') + "DICM" + head.take() + meta_body + ds.take();
}

}  // namespace fleet::test
