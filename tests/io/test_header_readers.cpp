// MetaImage and NRRD, read by Fleet itself (src/io/read_mha.cpp, read_nrrd.cpp), against VTK's
// own readers on valid files as an independent reference: files vtkMetaImageWriter writes (every
// type, compressed or not, .mha and .mhd, 2D and 3D, several channels) and NRRD files of the
// layouts vtkNrrdReader reads (components, space directions, LAS, labels, detached headers, big
// endian). Encodings VTK 9.1 cannot read (NRRD gzip and ascii) against the same volume stored
// raw. And headers that break the grammar are refused with a message naming what is wrong.
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMetaImageReader.h>
#include <vtkMetaImageWriter.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>

#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/volume_reader.h"
#include "io_test_files.h"

namespace {

namespace fs = std::filesystem;
using fleet::io::read_volume;

fs::path fresh_dir(const std::string& name) { return fleet::test::fresh_dir("headers", name); }

/// An image of @p dims with @p nc components of VTK type @p vtk_type, values a function of the
/// index (wrapping in small types), placed off the origin.
vtkSmartPointer<vtkImageData> image(int vtk_type, std::array<int, 3> dims, int nc) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(dims.data());
  img->SetSpacing(0.5, 0.75, 1.25);
  img->SetOrigin(-3, 2, 1.5);
  img->AllocateScalars(vtk_type, nc);
  vtkDataArray* a = img->GetPointData()->GetScalars();
  for (vtkIdType n = 0; n < a->GetNumberOfValues(); ++n)
    a->SetVariantValue(n, vtkVariant(double((n * 37) % 101) - (a->GetDataTypeMin() < 0 ? 50 : 0)));
  return img;
}

/// Fleet's volume of @p f equals VTK's image: dims, spacing, origin, type, components, array
/// name and every byte of the samples.
void expect_same_as_vtk(const fs::path& f, vtkImageData* ref, const std::string& what) {
  const fleet::io::volume v = read_volume(f.string());
  int d[3];
  ref->GetDimensions(d);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(v.view.dims[a], d[a]) << what;
    EXPECT_DOUBLE_EQ(v.view.spacing[a], ref->GetSpacing()[a]) << what;
    EXPECT_DOUBLE_EQ(v.view.origin[a], ref->GetOrigin()[a]) << what;
  }
  EXPECT_TRUE(v.view.axis_aligned()) << what;
  vtkDataArray* a = ref->GetPointData()->GetScalars();
  ASSERT_NE(a, nullptr) << what;
  EXPECT_EQ(v.view.components, a->GetNumberOfComponents()) << what;
  EXPECT_EQ(fleet::scalar_type_size(v.view.type), std::size_t(a->GetDataTypeSize())) << what;
  EXPECT_EQ(v.array_name, a->GetName() ? a->GetName() : "") << what;
  const std::size_t bytes = std::size_t(a->GetNumberOfValues()) * std::size_t(a->GetDataTypeSize());
  ASSERT_EQ(v.size_bytes, bytes) << what;
  EXPECT_EQ(std::memcmp(v.view.data, a->GetVoidPointer(0), bytes), 0) << what;
}

/// read_volume refuses @p f with @p words in its message.
void expect_refused(const fs::path& f, const std::string& words) {
  try {
    read_volume(f.string());
    ADD_FAILURE() << f << ": read, not refused";
  } catch (const fleet::error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << f << ": " << e.what();
  }
}

void write(const fs::path& f, const std::string& bytes) {
  std::ofstream(f, std::ios::binary) << bytes;
}

TEST(MetaImageReader, FilesVtkWritesReadAsVtkReadsThem) {
  const fs::path d = fresh_dir("mha");
  // MET_LONG files from VTK hold 8-byte values under a 4-byte type (VTK 9.1's writer and reader
  // disagree with MetaIO there), so the 64-bit types are VTK_LONG_LONG's.
  const int types[] = {VTK_SIGNED_CHAR, VTK_UNSIGNED_CHAR, VTK_SHORT,     VTK_UNSIGNED_SHORT,
                       VTK_INT,         VTK_UNSIGNED_INT,  VTK_LONG_LONG, VTK_UNSIGNED_LONG_LONG,
                       VTK_FLOAT,       VTK_DOUBLE};
  int n = 0, written = 0;
  for (const int t : types)
    for (const bool compress : {false, true})
      for (const char* ext : {".mha", ".mhd"})
        for (const auto& [dims, nc] : {std::pair{std::array{7, 5, 3}, 1}, {std::array{6, 4, 1}, 1},
                                        {std::array{4, 3, 2}, 3}}) {
          const fs::path f = d / (std::to_string(n++) + ext);
          vtkNew<vtkMetaImageWriter> w;
          w->SetFileName(f.c_str());
          w->SetCompression(compress);
          w->SetInputData(image(t, dims, nc));
          w->Write();
          if (!fs::exists(f)) continue;  // vtkMetaImageWriter 9.1 writes no 64-bit integers
          ++written;
          vtkNew<vtkMetaImageReader> r;
          r->SetFileName(f.c_str());
          r->Update();
          expect_same_as_vtk(f, r->GetOutput(), f.filename().string() + " type " +
                                                    std::to_string(t) +
                                                    (compress ? " compressed" : ""));
        }
  EXPECT_EQ(written, 8 * 2 * 2 * 3);
  fs::remove_all(d);
}

TEST(MetaImageReader, TextSamplesAndBigEndianAsVtkReadsThem) {
  const fs::path d = fresh_dir("mha_text");
  write(d / "t.mha",
        "ObjectType = Image\nNDims = 2\nDimSize = 3 2\nElementType = MET_SHORT\n"
        "ElementSpacing = 2 3\nOffset = 5 6\nBinaryData = False\nElementDataFile = LOCAL\n"
        "1 -2 3\n4 5 -600\n");
  std::string be = "ObjectType = Image\nNDims = 1\nDimSize = 3\nElementType = MET_USHORT\n"
                   "ElementByteOrderMSB = True\nElementDataFile = LOCAL\n";
  be += std::string("\x01\x02\x03\x04\x05\x06", 6);
  write(d / "b.mha", be);
  for (const char* name : {"t.mha", "b.mha"}) {
    vtkNew<vtkMetaImageReader> r;
    r->SetFileName((d / name).c_str());
    r->Update();
    expect_same_as_vtk(d / name, r->GetOutput(), name);
  }
  const auto b = read_volume((d / "b.mha").string());
  EXPECT_EQ(static_cast<const std::uint16_t*>(b.view.data)[0], 0x0102);
  fs::remove_all(d);
}

/// A NRRD file: @p header, the empty line, then @p n values i * 0.5 as float (little-endian).
std::string nrrd_file(const std::string& header, int n, bool big = false) {
  std::string s = header + "\n";
  for (int i = 0; i < n; ++i) {
    float v = float(i) * 0.5f;
    char b[4];
    std::memcpy(b, &v, 4);
    if (big) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
    s.append(b, 4);
  }
  return s;
}

TEST(NrrdReader, FilesReadAsVtkReadsThem) {
  const fs::path d = fresh_dir("nrrd");
  const std::string base = "NRRD0004\ntype: float\nencoding: raw\n";
  struct file {
    const char* name;
    std::string bytes;
  };
  std::vector<file> files = {
      // the fuzz seed's layout: a first axis of at most 9 is the components (vtkNrrdReader's rule)
      {"seed.nrrd", nrrd_file(base + "dimension: 3\nsizes: 4 3 2\nspacings: 1 2 3\nendian: little\n", 24)},
      {"plain.nrrd", nrrd_file(base + "dimension: 3\nsizes: 13 11 9\nspacings: 0.5 0.75 1.25\n", 13 * 11 * 9)},
      {"two_d.nrrd", nrrd_file(base + "dimension: 2\nsizes: 12 5\n# a comment\nkey:=value: x\n", 60)},
      {"vector.nrrd", nrrd_file(base + "dimension: 4\nsizes: 3 10 4 2\nkinds: vector domain domain domain\n", 240)},
      {"space.nrrd",
       nrrd_file(base + "dimension: 3\nspace: right-anterior-superior\nsizes: 10 3 2\n"
                        "space directions: (0,2,0) (1,0,0) (0,0,3)\nspace origin: (1,2,3)\n"
                        "labels: \"density\" \"y\" \"z\"\n",
                 60)},
      {"las.nrrd",
       nrrd_file(base + "dimension: 3\nspace: left-anterior-superior\nsizes: 10 3 2\n"
                        "space directions: (1,0,0) (0,1,0) (0,0,1)\n",
                 60)},
      {"none.nrrd",
       nrrd_file(base + "dimension: 3\nspace: RAS\nsizes: 10 3 2\n"
                        "space directions: none (1,0,0) (0,2,0)\n",
                 60)},
      {"big.nrrd", nrrd_file(base + "dimension: 3\nsizes: 10 3 2\nendian: big\n", 60, true)},
  };
  for (const auto& f : files) write(d / f.name, f.bytes);
  // A detached header and its data file.
  write(d / "det.nhdr", "NRRD0004\ntype: float\nencoding: raw\ndimension: 3\nsizes: 10 3 2\n"
                        "data file: det.raw\n");
  write(d / "det.raw", nrrd_file("", 60).substr(1));
  files.push_back({"det.nhdr", ""});
  // A space of two dimensions makes vtkNrrdReader 9.1 crash (it takes the space dimension for
  // the array's); Fleet reads it as the same layout in 3D space.
  write(d / "space2.nrrd", nrrd_file(base + "dimension: 3\nspace dimension: 2\nsizes: 10 3 2\n"
                                            "space directions: none (1,0) (0,2)\n",
                                     60));
  const auto s2 = read_volume((d / "space2.nrrd").string());
  const auto s3 = read_volume((d / "none.nrrd").string());
  EXPECT_EQ(s2.view.dims, s3.view.dims);
  EXPECT_EQ(s2.view.components, 10);
  EXPECT_EQ(s2.view.spacing, s3.view.spacing);
  EXPECT_EQ(std::memcmp(s2.view.data, s3.view.data, s3.size_bytes), 0);
  for (const auto& f : files) {
    vtkNew<vtkNrrdReader> r;
    r->SetFileName((d / f.name).c_str());
    r->Update();
    expect_same_as_vtk(d / f.name, r->GetOutput(), f.name);
  }
  fs::remove_all(d);
}

/// @p bytes as a gzip stream.
std::string gzip(const std::string& bytes) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, uLong(bytes.size())) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = uInt(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

TEST(NrrdReader, GzipAndAsciiGiveTheSamplesOfRaw) {
  // vtkNrrdReader 9.1 reads neither: the reference is the same volume stored raw.
  const fs::path d = fresh_dir("nrrd_enc");
  const std::string head = "NRRD0005\ntype: float\ndimension: 3\nsizes: 10 3 2\n";
  const std::string raw = nrrd_file(head + "encoding: raw\n", 60);
  write(d / "raw.nrrd", raw);
  const std::string samples = raw.substr(raw.size() - 240);
  write(d / "gz.nrrd", head + "encoding: gzip\n\n" + gzip(samples));
  write(d / "skip.nrrd", head + "encoding: gzip\nbyte skip: 7\n\n" + gzip("1234567" + samples));
  std::string text;
  for (int i = 0; i < 60; ++i) text += std::to_string(i * 0.5) + (i % 10 == 9 ? "\n" : " ");
  write(d / "ascii.nrrd", head + "encoding: ascii\n\n" + text);
  write(d / "lines.nhdr", head + "encoding: raw\nline skip: 2\ndata file: lines.raw\n");
  write(d / "lines.raw", "first line\nsecond\n" + samples);
  const auto ref = read_volume((d / "raw.nrrd").string());
  for (const char* name : {"gz.nrrd", "skip.nrrd", "ascii.nrrd", "lines.nhdr"}) {
    const auto v = read_volume((d / name).string());
    EXPECT_EQ(v.view.dims, ref.view.dims) << name;
    ASSERT_EQ(v.size_bytes, ref.size_bytes) << name;
    EXPECT_EQ(std::memcmp(v.view.data, ref.view.data, ref.size_bytes), 0) << name;
  }
  // A stream that inflates to more or fewer bytes than the image, and one cut short.
  write(d / "long.nrrd", head + "encoding: gzip\n\n" + gzip(samples + "x"));
  expect_refused(d / "long.nrrd", "more than the 240 bytes");
  write(d / "short.nrrd", head + "encoding: gzip\n\n" + gzip(samples.substr(4)));
  expect_refused(d / "short.nrrd", "end before the image does");
  const std::string z = gzip(samples);
  write(d / "cut.nrrd", head + "encoding: gzip\n\n" + z.substr(0, z.size() / 2));
  expect_refused(d / "cut.nrrd", "end before the image does");
  write(d / "fewer.nrrd", head + "encoding: ascii\n\n1 2 3\n");
  expect_refused(d / "fewer.nrrd", "3 of the 60 values");
  write(d / "word.nrrd", head + "encoding: ascii\n\n1 2 x3\n");
  expect_refused(d / "word.nrrd", "'x3' is not a float32 value");
  fs::remove_all(d);
}

TEST(MetaImageReader, HeadersOutsideTheGrammarAreRefused) {
  const fs::path d = fresh_dir("mha_bad");
  const std::string ok_end = "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n" + std::string(6, 'x');
  const std::pair<std::string, std::string> cases[] = {
      {"NDims = 2\nDimSize = 3 2\nNDims = 2\n" + ok_end, "NDims repeats NDims"},
      {"NDims = 2\nDimSize = 3 2\nOffset = 0 0\nPosition = 0 0\n" + ok_end, "Position repeats Offset"},
      {"NDims = 0\nDimSize = 3 2\n" + ok_end, "is not 1, 2 or 3"},
      {"NDims = 4\nDimSize = 3 2 1 1\n" + ok_end, "is not 1, 2 or 3"},
      {"NDims = 2\nDimSize = 3\n" + ok_end, "2 sizes expected"},
      {"NDims = 2\nDimSize = 3 0\n" + ok_end, "is not a size >= 1"},
      {"NDims = 2\nDimSize = 3 2\nElementSpacing = 1 nan\n" + ok_end, "not a finite number"},
      {"NDims = 2\nDimSize = 3 2\nElementSpacing = 1 0\n" + ok_end, "spacing along axis 1 is 0"},
      {"NDims = 2\nDimSize = 3 2\nTransformMatrix = 1 0 0\n" + ok_end, "4 numbers expected"},
      {"NDims = 2\nDimSize = 3 2\nCompressedData = Maybe\n" + ok_end, "not True or False"},
      {"NDims = 2\nDimSize = 3 2\nAnatomicalOrientation = ?x?\n" + ok_end, "not an orientation"},
      {"ObjectType = Mesh\nNDims = 2\nDimSize = 3 2\n" + ok_end, "ObjectType Image"},
      {"NDims = 2\nDimSize = 3 2\nElementType = MET_STRING\nElementDataFile = LOCAL\n", "not a number type"},
      {"NDims = 2\nDimSize = 3 2\nElementType = MET_FLOAT\n", "no ElementDataFile"},
      {"NDims = 2\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n", "no DimSize"},
      {"NDims = 2\nDimSize = 3 2\nthis line has no equals sign\n" + ok_end, "is not 'Key = Value'"},
      {"NDims = 2\nDimSize = 3 2\nName = a\x01z\n" + ok_end, "is not text"},
      {"NDims = 2\nDimSize = 3 2\nElementType = MET_UCHAR\nElementDataFile = s%03d.raw 1 3 1\n",
       "not LOCAL or one file name"},
      {"NDims = 2\nDimSize = 3 2\nElementType = MET_UCHAR\nElementDataFile = LIST\n",
       "not LOCAL or one file name"},
      {"NDims = 2\nDimSize = 3 2\nHeaderSize = 4\n" + ok_end, "HeaderSize with LOCAL"},
      {"NDims = 3\nDimSize = 4000000 4000000 4000000\nElementType = MET_DOUBLE\n"
       "ElementDataFile = LOCAL\n",
       "corrupt MetaImage header"},
      {"NDims = 2\nDimSize = 3 3\n" + ok_end, "truncated"},
      {"NDims = 2\nDimSize = 3 2\nCompressedData = True\nCompressedDataSize = 6\n" + ok_end,
       "compressed samples are corrupt"},
      {"NDims = 2\nDimSize = 3 2\nElementType = MET_UCHAR\nElementDataFile = missing.raw\n",
       "cannot be read"},
  };
  int n = 0;
  for (const auto& [text, words] : cases) {
    const fs::path f = d / ("bad" + std::to_string(n++) + ".mha");
    write(f, text);
    expect_refused(f, words);
  }
  // Keys MetaIO does not define are skipped, as MetaIO skips them.
  write(d / "extra.mha", "ITK_InputFilterName = MetaImageIO\nNDims = 2\nDimSize = 3 2\n" + ok_end);
  EXPECT_EQ(read_volume((d / "extra.mha").string()).view.dims,
            (std::array<std::int64_t, 3>{3, 2, 1}));
  fs::remove_all(d);
}

TEST(NrrdReader, HeadersOutsideTheGrammarAreRefused) {
  const fs::path d = fresh_dir("nrrd_bad");
  const std::string samples(24, '\0');
  const std::pair<std::string, std::string> cases[] = {
      {"NRRD0009\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\n", "no NRRD0001"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\ntype: uchar\n", "repeats"},
      {"NRRD0004\ntype: uchar\nsizes: 24\ndimension: 1\nencoding: raw\n", "comes before dimension"},
      {"NRRD0004\ntype: uchar\ndimension: 2\nsizes: 24\nencoding: raw\n", "2 values expected"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: x\nencoding: raw\n", "not a size >= 1"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\ncolour: red\n", "unknown field"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\nno separator\n", "is not 'field: description'"},
      {"NRRD0004\ntype: block\ndimension: 1\nsizes: 24\nencoding: raw\n", "block is not read"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: bzip2\n", "is not read"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\n", "no encoding"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\nspacings: inf\n", "not a spacing"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\nspace origin: (1,2,3)\n",
       "comes before space"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\nspace: LPS\n"
       "space origin: (1,2)\n",
       "one vector of 3 numbers"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\nspace: LPST\n", "has time"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\ndata file: a%d.raw 1 2 1\n",
       "file lists and patterns"},
      {"NRRD0004\ntype: uchar\ndimension: 5\nsizes: 2 3 2 2 2\nencoding: raw\n", "more than three axes"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\nspacings: 1\n"
       "space dimension: 1\nspace directions: (1)\n",
       "spacings and space directions"},
      {"NRRD0004\ntype: double\ndimension: 3\nsizes: 4000000 4000000 4000000\nencoding: raw\n",
       "corrupt NRRD header"},
      {"NRRD0004\ntype: uchar\ndimension: 1\nsizes: 25\nencoding: raw\n", "truncated"},
      {std::string("NRRD0004\ntype: uchar\ndim") + '\0' + "ension: 1\nsizes: 24\nencoding: raw\n",
       "not text"},
  };
  int n = 0;
  for (const auto& [text, words] : cases) {
    const fs::path f = d / ("bad" + std::to_string(n++) + ".nrrd");
    write(f, text + "\n" + samples);
    expect_refused(f, words);
  }
  // No empty line: an attached header never ends.
  write(d / "open.nrrd", "NRRD0004\ntype: uchar\ndimension: 1\nsizes: 24\nencoding: raw\n");
  expect_refused(d / "open.nrrd", "no empty line");
  fs::remove_all(d);
}

}  // namespace
