// fleet::io::read_volume against files written by VTK's own writers, by OpenVDB, by hand (NRRD,
// raw) and by Fleet's write_volume: the same samples as the generated volume they came from, and
// the placement the writer was given. And every bad input gives a fleet::error, never a crash.
#include <gtest/gtest.h>

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkStringArray.h>
#include <vtkStructuredPointsWriter.h>
#include <vtkXMLImageDataWriter.h>

#include <openvdb/openvdb.h>

#include <unistd.h>
#include <zlib.h>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iterator>
#include <string>

#include "fleet/data_gen.h"
#include "fleet/smp.h"
#include "io_test_files.h"
#include "io/nifti_header.h"
#include "io/vtk_module.h"
#include "io/volume_reader.h"
#include "io/volume_writer.h"
#include "support/dicom_slice.h"

namespace {

namespace fs = std::filesystem;
using fleet::io::read_volume;

fs::path fresh_dir(const std::string& name) { return fleet::test::fresh_dir("reader", name); }

/// The reference: an int16 gyroid, not cubic, anisotropic spacing, origin off zero.
fleet::data_gen::volume make(fleet::scalar_type t = fleet::scalar_type::int16) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  p.periods = 2;
  p.dims = {13, 11, 9};
  p.type = t;
  p.spacing = {0.5, 0.75, 1.25};
  p.origin = {-3.0, 2.0, 1.5};
  return fleet::data_gen::make_field(p);
}

/// A vtkImageData holding a copy of @p vol (as VTK's writers want it).
vtkSmartPointer<vtkImageData> to_image(const fleet::data_gen::volume& vol, bool placed = true) {
  const fleet::volume_view v = vol.view();
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(int(v.dims[0]), int(v.dims[1]), int(v.dims[2]));
  if (placed) {
    img->SetSpacing(v.spacing.data());
    img->SetOrigin(v.origin.data());
  }
  vtkNew<vtkShortArray> a;
  a->SetName("density");
  a->SetNumberOfValues(v.sample_count());
  std::memcpy(a->GetPointer(0), v.data, std::size_t(v.sample_count()) * 2);
  img->GetPointData()->SetScalars(a);
  return img;
}

/// Every sample of @p r equals the reference's, in the same order.
void expect_same_samples(const fleet::io::volume& r, const fleet::data_gen::volume& ref,
                         const std::string& what) {
  const fleet::volume_view& v = r.view;
  const fleet::volume_view w = ref.view();
  ASSERT_EQ(v.type, w.type) << what;
  ASSERT_EQ(v.dims, w.dims) << what;
  const auto inc = v.effective_increments();
  const auto size = fleet::scalar_type_size(v.type);
  const auto* base = static_cast<const unsigned char*>(v.data);
  for (std::int64_t k = 0; k < v.dims[2]; ++k)
    for (std::int64_t j = 0; j < v.dims[1]; ++j)
      for (std::int64_t i = 0; i < v.dims[0]; ++i) {
        const auto* s = base + (i * inc[0] + j * inc[1] + k * inc[2] + v.component) * std::int64_t(size);
        double x = 0;
        if (v.type == fleet::scalar_type::int16) {
          std::int16_t t;
          std::memcpy(&t, s, 2);
          x = t;
        } else if (v.type == fleet::scalar_type::float32) {
          float t;
          std::memcpy(&t, s, 4);
          x = t;
        } else {
          std::memcpy(&x, s, 8);
        }
        ASSERT_EQ(x, ref.value(i, j, k)) << what << " at " << i << "," << j << "," << k;
      }
}

/// World position of sample (i, j, k) of a view, as volume_view documents it.
std::array<double, 3> world(const fleet::volume_view& v, double i, double j, double k) {
  const double idx[3] = {(double(v.extent_begin[0]) + i) * v.spacing[0],
                         (double(v.extent_begin[1]) + j) * v.spacing[1],
                         (double(v.extent_begin[2]) + k) * v.spacing[2]};
  std::array<double, 3> p{};
  for (int r = 0; r < 3; ++r)
    p[r] = v.origin[r] + v.direction[3 * r] * idx[0] + v.direction[3 * r + 1] * idx[1] +
           v.direction[3 * r + 2] * idx[2];
  return p;
}

void expect_axis_aligned_placement(const fleet::io::volume& r, const fleet::data_gen::volume& ref,
                                   const std::string& what) {
  const fleet::volume_view w = ref.view();
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.view.spacing[a], w.spacing[a], 1e-6) << what;
  const auto p = world(r.view, 3, 4, 5), q = world(w, 3, 4, 5);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(p[a], q[a], 1e-5) << what;
  EXPECT_TRUE(r.view.axis_aligned()) << what;
}

/// read_volume must throw fleet::error for @p f, with @p words in the message.
void expect_read_error(const fs::path& f, const std::string& words,
                       const fleet::io::read_options& o = {}) {
  try {
    read_volume(f.string(), o);
    ADD_FAILURE() << f << ": no error";
  } catch (const fleet::error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << f << ": " << e.what();
  }
}

TEST(VolumeReader, VtkWrittenFilesReadBackWithTheSameSamplesAndPlacement) {
  const fs::path d = fresh_dir("vtk");
  const auto ref = make();
  const auto img = to_image(ref);
  {
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetFileName((d / "a.vti").c_str());
    w->SetInputData(img);
    ASSERT_EQ(w->Write(), 1);
  }
  for (bool binary : {true, false}) {
    vtkNew<vtkStructuredPointsWriter> w;
    w->SetFileName((d / (binary ? "b.vtk" : "t.vtk")).c_str());
    w->SetInputData(img);
    if (binary) w->SetFileTypeToBinary();
    ASSERT_EQ(w->Write(), 1);
  }
  for (const char* name : {"a.mha", "a.mhd"}) {
    vtkNew<vtkMetaImageWriter> w;
    w->SetFileName((d / name).c_str());
    w->SetInputData(img);
    w->Write();
  }
  for (const char* name : {"a.vti", "b.vtk", "t.vtk", "a.mha", "a.mhd"}) {
    const auto r = read_volume((d / name).string());
    expect_same_samples(r, ref, name);
    expect_axis_aligned_placement(r, ref, name);
  }
  EXPECT_EQ(read_volume((d / "a.vti").string()).array_name, "density");
  EXPECT_EQ(read_volume((d / "a.vti").string()).format, fleet::io::input_format::vti);
  EXPECT_EQ(read_volume((d / "a.mhd").string()).format, fleet::io::input_format::metaimage);
  fs::remove_all(d);
}

TEST(VolumeReader, FleetWrittenFilesReadBack) {
  const fs::path d = fresh_dir("fleet");
  for (fleet::scalar_type t : {fleet::scalar_type::int16, fleet::scalar_type::float32}) {
    const auto ref = make(t);
    for (const char* ext : {".vti", ".mha", ".nii", ".nii.gz", ".raw"}) {
      const fs::path f = d / (std::string("v_") + fleet::scalar_type_name(t) + ext);
      fleet::io::write_volume(f.string(), ref.view());
      const auto r = read_volume(f.string());
      expect_same_samples(r, ref, f.string());
      // NIfTI from write_volume stores spacing only (origin 0 unless a qform is written).
      if (std::string(ext).find(".nii") == std::string::npos)
        expect_axis_aligned_placement(r, ref, f.string());
    }
  }
  fs::remove_all(d);
}

TEST(VolumeReader, NiftiQformAndSformAreApplied) {
  const fs::path d = fresh_dir("nifti");
  const auto ref = make();
  const auto img = to_image(ref, false);  // NIfTI keeps spacing; placement is in the q/sform
  img->SetSpacing(ref.spacing().data());
  // qform: 30 degrees about z, then a shift.
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  vtkNew<vtkMatrix4x4> q;
  const double qe[16] = {c, -s, 0, 10, s, c, 0, -20, 0, 0, 1, 5, 0, 0, 0, 1};
  q->DeepCopy(qe);
  // sform: a general affine (rotation about x with a shear), then another shift.
  vtkNew<vtkMatrix4x4> sf;
  const double se[16] = {1, 0.2, 0, -7, 0, c, -s, 3, 0, s, c, 11, 0, 0, 0, 1};
  sf->DeepCopy(se);
  {
    vtkNew<vtkNIFTIImageWriter> w;
    w->SetFileName((d / "q.nii.gz").c_str());
    w->SetInputData(img);
    w->SetQFormMatrix(q);
    w->Write();
  }
  {
    vtkNew<vtkNIFTIImageWriter> w;
    w->SetFileName((d / "s.nii").c_str());
    w->SetInputData(img);
    w->SetQFormMatrix(q);
    w->SetSFormMatrix(sf);
    w->Write();
  }
  auto expect_placed = [&](const fs::path& f, const double* m) {
    const auto r = read_volume(f.string());
    expect_same_samples(r, ref, f.string());
    // The analytic position: the matrix applied to VTK's data coordinates spacing * ijk.
    for (const auto& ijk : {std::array<double, 3>{0, 0, 0}, std::array<double, 3>{12, 0, 0},
                            std::array<double, 3>{3, 7, 2}, std::array<double, 3>{12, 10, 8}}) {
      const double x[3] = {ijk[0] * ref.spacing()[0], ijk[1] * ref.spacing()[1], ijk[2] * ref.spacing()[2]};
      const auto p = world(r.view, ijk[0], ijk[1], ijk[2]);
      for (int row = 0; row < 3; ++row)
        EXPECT_NEAR(p[row], m[4 * row] * x[0] + m[4 * row + 1] * x[1] + m[4 * row + 2] * x[2] + m[4 * row + 3],
                    1e-4)
            << f << " row " << row;
    }
    return r;
  };
  const auto rq = expect_placed(d / "q.nii.gz", qe);
  EXPECT_FALSE(rq.view.axis_aligned());
  expect_placed(d / "s.nii", se);  // the sform wins when both are set
  fs::remove_all(d);
}

// Fleet reads .nii and .nii.gz itself; the reference is vtkNIFTIImageReader's reading of the
// .nii.gz (the VTK module's entry). The same image written both ways by VTK's writer, with no
// placement, a qform, a qform and an sform, and a mirroring qform (qfac -1: VTK flips the
// slices, so Fleet leaves those to VTK), must read back the same: samples, dims, placement,
// array and notes.
TEST(VolumeReader, PlainNiftiReadAsVtkReadsTheCompressedCopy) {
  const fs::path d = fresh_dir("nifti_plain");
  const auto ref = make();
  const auto img = to_image(ref, false);
  img->SetSpacing(ref.spacing().data());
  const double c = std::cos(0.4), s = std::sin(0.4);
  const double rotate[16] = {c, -s, 0, 10, s, c, 0, -20, 0, 0, 1, 5, 0, 0, 0, 1};
  const double shear[16] = {1, 0.2, 0, -7, 0, c, -s, 3, 0, s, c, 11, 0, 0, 0, 1};
  const double mirror[16] = {1, 0, 0, 1, 0, 1, 0, 2, 0, 0, -1, 3, 0, 0, 0, 1};
  struct placement {
    const char* name;
    const double* qform;
    const double* sform;
  };
  for (const placement& p : {placement{"none", nullptr, nullptr}, placement{"qform", rotate, nullptr},
                             placement{"sform", rotate, shear}, placement{"mirror", mirror, nullptr}}) {
    for (const char* ext : {".nii", ".nii.gz"}) {
      vtkNew<vtkNIFTIImageWriter> w;
      w->SetFileName((d / (std::string(p.name) + ext)).c_str());
      w->SetInputData(img);
      vtkNew<vtkMatrix4x4> q, sf;
      if (p.qform) {
        q->DeepCopy(p.qform);
        w->SetQFormMatrix(q);
      }
      if (p.sform) {
        sf->DeepCopy(p.sform);
        w->SetSFormMatrix(sf);
      }
      w->Write();
    }
    const std::string plain = (d / (std::string(p.name) + ".nii")).string();
    const auto a = read_volume(plain);
    const auto z = read_volume((d / (std::string(p.name) + ".nii.gz")).string());
    const auto b = fleet::io::detail::vtk()
                       .reader(fleet::io::input_format::nifti)
                       .read((d / (std::string(p.name) + ".nii.gz")).string(), {});
    expect_same_samples(a, ref, plain);
    expect_same_samples(z, ref, plain + ".gz");
    expect_same_samples(b, ref, plain + ".gz (VTK)");
    EXPECT_EQ(z.notes, b.notes) << plain;
    for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(z.view.direction[i], b.view.direction[i]) << plain;
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(z.view.origin[i], b.view.origin[i]) << plain;
    EXPECT_EQ(a.view.extent_begin, b.view.extent_begin) << plain;
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(a.view.spacing[i], b.view.spacing[i]) << plain;
      EXPECT_DOUBLE_EQ(a.view.origin[i], b.view.origin[i]) << plain;
    }
    for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(a.view.direction[i], b.view.direction[i]) << plain;
    EXPECT_EQ(a.array_name, b.array_name) << plain;
    EXPECT_EQ(a.available_arrays, b.available_arrays) << plain;
    EXPECT_EQ(a.notes, b.notes) << plain;
    EXPECT_EQ(a.format, fleet::io::input_format::nifti);
    fleet::io::read_options other;
    other.array = "density";
    EXPECT_THROW(read_volume(plain, other), fleet::error) << plain;
  }
  fs::remove_all(d);
}

TEST(VolumeReader, NrrdWrittenByHand) {
  const fs::path d = fresh_dir("nrrd");
  const auto ref = make();
  const fleet::volume_view v = ref.view();
  const fs::path f = d / "a.nrrd";
  {
    std::ofstream o(f, std::ios::binary);
    o << "NRRD0004\ntype: short\ndimension: 3\nsizes: 13 11 9\nspacings: 0.5 0.75 1.25\n"
         "encoding: raw\nendian: little\n\n";
    o.write(static_cast<const char*>(v.data), std::streamsize(v.sample_count() * 2));
  }
  const auto r = read_volume(f.string());
  expect_same_samples(r, ref, "nrrd");
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.view.spacing[a], v.spacing[a], 1e-9);
  // Cut short: an error, not garbage.
  const fs::path t = d / "t.nrrd";
  fs::copy_file(f, t);
  fs::resize_file(t, fs::file_size(f) - 100);
  EXPECT_THROW(read_volume(t.string()), fleet::error);
  fs::remove_all(d);
}

/// A NIfTI-1 file written field by field (so that any header can be made): 348 bytes, 4 of no
/// extension, then @p samples; in the file's byte order @p big.
struct nifti_fields {
  std::int16_t ndim = 3, dim[7] = {5, 4, 3, 1, 1, 1, 1};
  std::int16_t datatype = 4, bitpix = 16;  // int16
  float pixdim[8] = {1, 0.5f, 0.75f, 1.25f, 1, 1, 1, 1};
  float scl_slope = 0, scl_inter = 0;
  std::int16_t qform_code = 0, sform_code = 0;
  float quatern[3] = {0, 0, 0}, qoffset[3] = {0, 0, 0}, srow[3][4] = {};
};

std::string nifti_bytes(const nifti_fields& f, bool big, const std::string& samples) {
  std::string h(352, '\0');
  auto put = [&](std::size_t at, const void* v, std::size_t n) {
    unsigned char b[8];
    std::memcpy(b, v, n);
    if (big) std::reverse(b, b + n);
    std::memcpy(&h[at], b, n);
  };
  const std::int32_t size = 348;
  put(0, &size, 4);
  put(40, &f.ndim, 2);
  for (int d = 0; d < 7; ++d) put(42 + 2 * d, &f.dim[d], 2);
  put(70, &f.datatype, 2);
  put(72, &f.bitpix, 2);
  for (int d = 0; d < 8; ++d) put(76 + 4 * d, &f.pixdim[d], 4);
  const float vox = 352;
  put(108, &vox, 4);
  put(112, &f.scl_slope, 4);
  put(116, &f.scl_inter, 4);
  put(252, &f.qform_code, 2);
  put(254, &f.sform_code, 2);
  for (int a = 0; a < 3; ++a) {
    put(256 + 4 * a, &f.quatern[a], 4);
    put(268 + 4 * a, &f.qoffset[a], 4);
    for (int c = 0; c < 4; ++c) put(280 + 16 * a + 4 * c, &f.srow[a][c], 4);
  }
  std::memcpy(&h[344], "n+1\0", 4);
  return h + samples;
}

// Fleet reads a NIfTI-1 file's header itself and places the samples by NIfTI's rules
// (src/io/nifti_header.cpp), without VTK, plain or gzip; the reference is vtkNIFTIImageReader's
// reading of the gzip copy and Fleet's placement of its matrices (the VTK module's entry). On 300 random headers (quaternions unit, short of unit and past it,
// nearly axis-aligned,
// offsets, sforms of either sign, form codes 0 to 2, pixdims zero, negative and NaN, qfac +1, 0
// and -1, intensity scalings, 2 and 3 dimensions, both byte orders), the two must give the same
// volumes: samples, dims, placement (to 1e-12), array and notes, or the same error.
TEST(VolumeReader, PlainNiftiHeadersPlacedByFleetAsVtkPlacesTheCompressedCopy) {
  const fs::path d = fresh_dir("nifti_headers");
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int native = 0;
  for (int n = 0; n < 300; ++n) {
    nifti_fields f;
    const bool big = n % 2 == 1;
    if (n % 7 == 3) {  // a 2D image
      f.ndim = 2;
      f.dim[2] = 1;
    }
    f.qform_code = std::int16_t(rng() % 3);
    f.sform_code = std::int16_t(rng() % 3);
    const float r = (rng() % 4 == 0) ? 1.2f : (rng() % 3 == 0 ? 0.999f : 1.0f);
    float q[3] = {u(rng), u(rng), u(rng)};
    const float len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) + 1e-6f;
    const float scale = r * std::abs(u(rng)) / len;  // |q| from 0 to r
    for (int a = 0; a < 3; ++a) {
      f.quatern[a] = q[a] * scale;
      f.qoffset[a] = 100.0f * u(rng);
      for (int c = 0; c < 4; ++c) f.srow[a][c] = (c == a ? 2.0f : 0.0f) + u(rng) * (c == 3 ? 50.0f : 1.0f);
    }
    if (n % 10 == 9) {  // nearly axis-aligned: rotation entries under 2^-22, which VTK sets to 0
      f.quatern[0] = n % 20 == 9 ? 5e-8f : 0.0f;
      f.quatern[1] = 0.0f;
      f.quatern[2] = n % 20 == 9 ? 0.0f : 0.7071068f;
    }
    if (n % 5 == 0) f.pixdim[1] = 0;
    if (n % 11 == 0) f.pixdim[2] = -0.5f;
    if (n % 13 == 0) f.pixdim[3] = std::numeric_limits<float>::quiet_NaN();
    f.pixdim[0] = n % 6 == 0 ? -1.0f : n % 6 == 1 ? 0.0f : 1.0f;
    if (n % 4 == 0) f.scl_slope = 1.0f;
    if (n % 8 == 0) f.scl_inter = 3.0f;
    const std::int64_t count = std::int64_t(f.dim[0]) * f.dim[1] * f.dim[2];
    std::string samples(std::size_t(count) * 2, '\0');
    for (std::int64_t i = 0; i < count; ++i) {
      const std::int16_t v = std::int16_t(i * 37 - 200);
      unsigned char b[2];
      std::memcpy(b, &v, 2);
      if (big) std::swap(b[0], b[1]);
      std::memcpy(&samples[2 * i], b, 2);
    }
    const std::string bytes = nifti_bytes(f, big, samples);
    const fs::path plain = d / ("h" + std::to_string(n) + ".nii");
    const fs::path packed = d / ("h" + std::to_string(n) + ".nii.gz");
    std::ofstream(plain, std::ios::binary) << bytes;
    gzFile g = gzopen(packed.c_str(), "wb");
    ASSERT_NE(g, nullptr);
    ASSERT_EQ(gzwrite(g, bytes.data(), unsigned(bytes.size())), int(bytes.size()));
    gzclose(g);
    const auto h = fleet::io::detail::read_nifti1_header(plain.string());
    ASSERT_TRUE(h.has_value());
    native += fleet::io::detail::nifti1_place(*h).has_value();
    const auto attempt = [](const std::function<fleet::io::volume()>& read, std::string& why) {
      std::optional<fleet::io::volume> v;
      try {
        v = read();
      } catch (const fleet::error& e) {
        why = e.what();
      }
      return v;
    };
    // Fleet's reading of the plain file and of the gzip copy; VTK's reader (the VTK module's
    // entry, as for every file Fleet does not read itself) of the gzip copy: the reference.
    std::string ea, ec, eb;
    const auto a = attempt([&] { return read_volume(plain.string()); }, ea);
    const auto c = attempt([&] { return read_volume(packed.string()); }, ec);
    const auto b = attempt([&] {
      return fleet::io::detail::vtk().reader(fleet::io::input_format::nifti).read(packed.string(), {});
    }, eb);
    ASSERT_EQ(a.has_value(), b.has_value()) << plain << ": " << ea << " / " << eb;
    ASSERT_EQ(c.has_value(), b.has_value()) << packed << ": " << ec << " / " << eb;
    const auto unnamed = [](std::string m, const fs::path& file) {
      for (std::size_t at; (at = m.find(file.string())) != std::string::npos;)
        m.replace(at, file.string().size(), "FILE");
      return m;
    };
    if (!a) {  // the same refusal, naming each file
      EXPECT_EQ(unnamed(ea, plain), unnamed(eb, packed)) << plain;
      EXPECT_EQ(ec, eb) << packed;
      continue;
    }
    for (const auto* v : {&*a, &*c}) {
      const std::string what = v == &*a ? plain.string() : packed.string();
      ASSERT_EQ(v->view.dims, b->view.dims) << what;
      ASSERT_EQ(v->view.type, b->view.type) << what;
      EXPECT_EQ(0, std::memcmp(v->view.data, b->view.data, std::size_t(count) * 2)) << what;
      const auto near = [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(y)); };
      for (int i = 0; i < 3; ++i) {
        EXPECT_PRED2(near, v->view.spacing[i], b->view.spacing[i]) << what << " spacing " << i;
        EXPECT_PRED2(near, v->view.origin[i], b->view.origin[i]) << what << " origin " << i;
      }
      for (int i = 0; i < 9; ++i)
        EXPECT_PRED2(near, v->view.direction[i], b->view.direction[i]) << what << " direction " << i;
      EXPECT_EQ(v->view.extent_begin, b->view.extent_begin) << what;
      EXPECT_EQ(v->array_name, b->array_name) << what;
      EXPECT_EQ(v->notes, b->notes) << what;
    }
  }
  // Most headers are placed by Fleet; the others (qfac -1, a mirroring sform alone) by VTK.
  EXPECT_GT(native, 150);
  EXPECT_LT(native, 300);
  fs::remove_all(d);
}

TEST(VolumeReader, RawWithSidecarOrOptions) {
  const fs::path d = fresh_dir("raw");
  const auto ref = make();
  const fs::path f = d / "a.raw";
  fleet::io::write_volume(f.string(), ref.view());  // and a.raw.json
  expect_same_samples(read_volume(f.string()), ref, "sidecar");
  // Without the sidecar, the layout comes from the options; a .bin name is raw too.
  const fs::path b = d / "b.bin";
  fs::copy_file(f, b);
  fleet::io::read_options o;
  o.raw_dims = std::array<std::int64_t, 3>{13, 11, 9};
  o.raw_type = fleet::scalar_type::int16;
  o.raw_spacing = {0.5, 0.75, 1.25};
  o.raw_origin = {-3.0, 2.0, 1.5};
  const auto r = read_volume(b.string(), o);
  expect_same_samples(r, ref, "options");
  expect_axis_aligned_placement(r, ref, "options");
  EXPECT_THROW(read_volume(b.string()), fleet::error);  // no layout at all
  o.raw_dims = std::array<std::int64_t, 3>{13, 11, 10};
  EXPECT_THROW(read_volume(b.string(), o), fleet::error);  // size does not match
  // A broken sidecar: the error names the sidecar, the key and what it needs.
  std::ofstream(d / "c.raw") << "x";
  const auto sidecar_error = [&](const std::string& json, const std::string& words) {
    std::ofstream(d / "c.raw.json", std::ios::trunc) << json;
    expect_read_error(d / "c.raw", "the sidecar '" + (d / "c.raw.json").string() + "': " + words);
  };
  sidecar_error("{\"dims\": [1, 2], \"type\": \"int16\"}", "'dims' needs 3 numbers");
  sidecar_error("{\"dims\": [1, 1, 1], \"type\": \"complex\"}", "unsupported type 'complex'");
  sidecar_error("{\"dims\": [1, 1.5, 1], \"type\": \"uint8\"}", "'dims' needs integers");
  sidecar_error("{\"dims\": [1, 1, 1], \"type\": 8}", "'type' needs a string");
  sidecar_error("{\"dims\": [1, 1, 1], \"type\": \"uint8\", \"offset\": -1}",
                "'offset' must be a non-negative integer");
  sidecar_error("{\"dims\": [1, 1, 1], \"type\": \"uint8\", \"byte_order\": \"middle\"}", "byte_order");
  sidecar_error("{\"type\": \"uint8\"}", "it needs \"dims\" and \"type\"");
  sidecar_error("{\"dims\": [1, 1, 1], \"type\": \"uint8\"", "not valid JSON");
  sidecar_error("[1, 1, 1]", "not a JSON object");
  // Unknown keys are skipped; a one-byte sample reads.
  std::ofstream(d / "c.raw.json", std::ios::trunc)
      << "{\"dims\": [1, 1, 1], \"type\": \"uint8\", \"comment\": {\"by\": \"hand\"}}";
  EXPECT_EQ(read_volume((d / "c.raw").string()).view.dims[0], 1);
  fs::remove_all(d);
}

TEST(VolumeReader, LargeRawReadsInPiecesOnEveryThread) {
  // Over 16 MiB: read in 4 MiB pieces on the SMP backend's threads. The samples are their own
  // indices, so a piece read to the wrong place shows; a header before them (the sidecar's
  // offset) and a box of whole slices move the pieces' file offsets.
  const fs::path d = fresh_dir("rawlarge");
  const std::int64_t nx = 200, ny = 190, nz = 120;  // 4.56 M int32 samples, 18.2 MB
  const std::size_t n = std::size_t(nx * ny * nz), header = 1000;
  for (bool big_endian : {false, true}) {
    const fs::path f = d / (big_endian ? "b.raw" : "l.raw");
    {
      std::vector<std::int32_t> v(n);
      for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t x = static_cast<std::uint32_t>(i * 2654435761u);
        if (big_endian) x = __builtin_bswap32(x);
        v[i] = static_cast<std::int32_t>(x);
      }
      std::ofstream o(f, std::ios::binary);
      o << std::string(header, 'h');
      o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(n * 4));
      std::ofstream(f.string() + ".json")
          << "{\"dims\": [200, 190, 120], \"type\": \"int32\", \"offset\": 1000, \"byte_order\": \""
          << (big_endian ? "big" : "little") << "\"}";
    }
    for (int threads : {1, 3}) {
      fleet::smp::scoped_backend on(fleet::smp::backend::tbb, threads);
      const auto r = read_volume(f.string());
      ASSERT_EQ(r.view.dims, (std::array<std::int64_t, 3>{nx, ny, nz}));
      const auto* s = static_cast<const std::int32_t*>(r.view.data);
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(static_cast<std::uint32_t>(s[i]), static_cast<std::uint32_t>(i * 2654435761u))
            << f << " sample " << i << ", " << threads << " threads";
      // Slices 30 .. 110: 14.6 MB from a file offset inside the samples (under the split size:
      // one read), then 7 .. 119 (20.4 MB: pieces).
      for (const std::int64_t k0 : {std::int64_t(30), std::int64_t(7)}) {
        const std::int64_t k1 = k0 == 30 ? 110 : 119;
        const auto b = fleet::io::read_volume_box(f.string(), {}, {0, 0, k0}, {nx, ny, k1});
        ASSERT_EQ(b.view.dims[2], k1 - k0);
        const auto* bs = static_cast<const std::int32_t*>(b.view.data);
        const std::size_t first = std::size_t(k0 * nx * ny);
        for (std::size_t i = 0; i < std::size_t((k1 - k0) * nx * ny); ++i)
          ASSERT_EQ(static_cast<std::uint32_t>(bs[i]), static_cast<std::uint32_t>((first + i) * 2654435761u))
              << f << " box from slice " << k0 << ", sample " << i;
      }
    }
  }
  fs::remove_all(d);
}

#if defined(__SANITIZE_THREAD__)
#define FLEET_SKIP_OPENVDB_UNDER_TSAN() \
  GTEST_SKIP() << "OpenVDB and oneTBB are not built with ThreadSanitizer (see test_volume_writer)"
#else
#define FLEET_SKIP_OPENVDB_UNDER_TSAN() (void)0
#endif

template <class GridT>
void vdb_round_trip(const fs::path& f) {
  using T = typename GridT::ValueType;
  openvdb::initialize();
  auto grid = GridT::create(T(-1));
  grid->setName("phi");
  // An affine transform: scale 0.5, 30 degrees about z, a shift.
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  // OpenVDB multiplies row vectors: world = index * M.
  m(0, 0) = 0.5 * c; m(0, 1) = 0.5 * s;
  m(1, 0) = -0.5 * s; m(1, 1) = 0.5 * c;
  m(2, 2) = 0.5;
  m(3, 0) = 1; m(3, 1) = 2; m(3, 2) = 3;
  grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  auto acc = grid->getAccessor();
  auto value = [](int i, int j, int k) { return T(i * 100 + j * 10 + k) + T(0.25); };
  // Active voxels in [-3, 4] x [2, 7] x [5, 9], but one left inactive (it reads as background).
  for (int i = -3; i <= 4; ++i)
    for (int j = 2; j <= 7; ++j)
      for (int k = 5; k <= 9; ++k)
        if (!(i == 0 && j == 4 && k == 7)) acc.setValue(openvdb::Coord(i, j, k), value(i, j, k));
  auto other = openvdb::Int32Grid::create(0);
  other->setName("labels");
  openvdb::io::File out(f.string());
  out.write({other, grid});
  out.close();

  const auto r = read_volume(f.string());
  EXPECT_EQ(r.array_name, "phi");
  ASSERT_EQ(r.view.type, fleet::scalar_type_of<T>());
  ASSERT_EQ(r.view.dims, (std::array<std::int64_t, 3>{8, 6, 5}));
  const T* data = static_cast<const T*>(r.view.data);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 8; ++i) {
        const T want = (i - 3 == 0 && j + 2 == 4 && k + 5 == 7) ? T(-1) : value(i - 3, j + 2, k + 5);
        ASSERT_EQ(data[i + 8 * (j + 6 * k)], want) << i << "," << j << "," << k;
        if ((i + j + k) % 5) continue;
        const openvdb::Vec3d w = grid->transform().indexToWorld(openvdb::Coord(i - 3, j + 2, k + 5));
        const auto p = world(r.view, i, j, k);
        for (int a = 0; a < 3; ++a) ASSERT_NEAR(p[a], w[a], 1e-9);
      }
  // A grid asked by name that is not float or double: unsupported type.
  fleet::io::read_options o;
  o.array = "labels";
  EXPECT_THROW(read_volume(f.string(), o), fleet::error);
  o.array = "nope";
  EXPECT_THROW(read_volume(f.string(), o), fleet::error);
}

TEST(VolumeReader, OpenVdbFloatAndDoubleGridsActiveBoxAndTransform) {
  FLEET_SKIP_OPENVDB_UNDER_TSAN();
  const fs::path d = fresh_dir("vdb");
  vdb_round_trip<openvdb::FloatGrid>(d / "f.vdb");
  vdb_round_trip<openvdb::DoubleGrid>(d / "d.vdb");
  // fleet gen's grid reads back too.
  const auto ref = make(fleet::scalar_type::float32);
  fleet::io::write_volume((d / "g.vdb").string(), ref.view());
  const auto r = read_volume((d / "g.vdb").string());
  EXPECT_EQ(r.view.type, fleet::scalar_type::float32);
  // Only Int32 grids: unsupported type.
  {
    auto g = openvdb::Int32Grid::create(0);
    g->tree().setValue(openvdb::Coord(1, 1, 1), 5);
    openvdb::io::File out((d / "i.vdb").string());
    out.write({g});
  }
  EXPECT_THROW(read_volume((d / "i.vdb").string()), fleet::error);
  // Truncated.
  fs::copy_file(d / "f.vdb", d / "t.vdb");
  fs::resize_file(d / "t.vdb", fs::file_size(d / "f.vdb") / 2);
#if !defined(__SANITIZE_ADDRESS__)
  // Not under ASan: cut in its compressed blocks, OpenVDB 10 reads a block size the stream never
  // gave and asks for terabytes (std::bad_alloc here, which Fleet reports; ASan aborts instead),
  // and leaks the node it was reading when the read throws. Both are OpenVDB's, not Fleet's.
  EXPECT_THROW(read_volume((d / "t.vdb").string()), fleet::error);
#endif
  fs::remove_all(d);
}

/// The bytes of @p f.
/// Expects read_volume() on @p bytes (written as a .vdb) to throw a fleet::error that mentions
/// @p words, and to do so at once: OpenVDB 10 itself spends minutes on some of these files.
void expect_vdb_refused(const fs::path& dir, const std::string& name, const std::string& bytes,
                        const std::string& words) {
  const fs::path f = dir / (name + ".vdb");
  std::ofstream(f, std::ios::binary) << bytes;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    read_volume(f.string());
    ADD_FAILURE() << name << ": no error";
  } catch (const fleet::error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << name << ": " << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0) << name;
}

template <class T>
void put(std::string& s, std::size_t at, T v) {
  std::memcpy(s.data() + at, &v, sizeof v);
}

TEST(VolumeReader, CorruptVdbIsRefusedBeforeOpenVdbReadsIt) {
  FLEET_SKIP_OPENVDB_UNDER_TSAN();
  const fs::path d = fresh_dir("vdb_corrupt");
  fleet::io::write_volume((d / "g.vdb").string(), make(fleet::scalar_type::float32).view());
  const std::string good = fleet::test::file_bytes(d / "g.vdb");
  ASSERT_NO_THROW(read_volume((d / "g.vdb").string()));
  // The layout, from OpenVDB's file format: magic (8), file version (4), library version (8),
  // grid-offsets flag (1), UUID (36), file metadata count (4, Fleet writes none), grid count (4),
  // then the first descriptor: name, type, parent (32-bit length + bytes each), three offsets.
  ASSERT_EQ(0, good.compare(0, 4, "\x20\x42\x44\x56", 4));
  const std::size_t grid_count = 8 + 4 + 8 + 1 + 36 + 4;
  ASSERT_EQ(good.substr(grid_count + 8, 7), "density");
  std::string s = good;
  s[1] = 'X';
  expect_vdb_refused(d, "magic", s, "magic");
  s = good;
  put<std::uint32_t>(s, 8, 300);
  expect_vdb_refused(d, "version", s, "file version 300");
  s = good;
  put<std::uint32_t>(s, 12, 0);
  expect_vdb_refused(d, "library", s, "library version 0");
  s = good;
  s[20] = 0;
  expect_vdb_refused(d, "no_offsets", s, "without grid offsets");
  s = good;
  s[30] = 'g';
  expect_vdb_refused(d, "uuid", s, "UUID");
  s = good;
  put<std::uint32_t>(s, grid_count - 4, 1000000);
  expect_vdb_refused(d, "file_metadata", s, "metadata entries");
  s = good;
  put<std::int32_t>(s, grid_count, 1 << 30);
  expect_vdb_refused(d, "grid_count", s, "grid count");
  s = good;
  put<std::uint32_t>(s, grid_count + 4, 1u << 31);  // the grid name's length
  expect_vdb_refused(d, "grid_name", s, "name in grid descriptor 0");
  // Offsets: the end past the file, and the block before the grid.
  const std::size_t offsets = grid_count + 4 + (4 + 7) + (4 + 16) + 4;
  ASSERT_EQ(good.substr(offsets - 4 - 16, 16), "Tree_float_5_4_3");
  s = good;
  put<std::int64_t>(s, offsets + 16, std::int64_t(good.size()) + 1);
  expect_vdb_refused(d, "end_offset", s, "offsets");
  s = good;
  put<std::int64_t>(s, offsets + 8, 10);
  expect_vdb_refused(d, "block_offset", s, "offsets");
  expect_vdb_refused(d, "truncated", good.substr(0, good.size() - 100), "offsets");
  // The bit flip fuzzing found (fuzz/regressions/fuzz_read_vdb/openvdb-hang-*): the 4 of the
  // grid metadata name "name" made 0x14, so that its type name's length comes from the text
  // after it (1.9 GB). OpenVDB 10 then allocates string after string of that size.
  const std::size_t meta = good.find(std::string("\x04\0\0\0name", 8));
  ASSERT_NE(meta, std::string::npos);
  s = good;
  s[meta] = 0x14;
  expect_vdb_refused(d, "name_length", s, "bytes long");
  // A metadata value of a fixed-size type with another size: OpenVDB reads the type's size and
  // the rest out of step.
  const std::size_t bbox = good.find("file_bbox_max");
  ASSERT_NE(bbox, std::string::npos);
  s = good;
  put<std::uint32_t>(s, bbox + 13 + 4 + 5, 13);  // vec3i: 12 bytes
  expect_vdb_refused(d, "fixed_size", s, "its type has 12");
  // The root's tile and child counts, after the transform (the map type's name, then its
  // doubles), the buffer count and the background value.
  std::size_t map = std::string::npos, map_bytes = 0;
  for (const auto& [name, bytes] : {std::pair<std::string, std::size_t>{"UniformScaleTranslateMap", 144},
                                    {"ScaleTranslateMap", 144}, {"UniformScaleMap", 120},
                                    {"ScaleMap", 120}, {"TranslationMap", 24}, {"AffineMap", 128}})
    if (map == std::string::npos && (map = good.find(name)) != std::string::npos) map_bytes = name.size() + bytes;
  ASSERT_NE(map, std::string::npos);
  const std::size_t tiles = map + map_bytes + 4 + 4;
  s = good;
  put<std::uint32_t>(s, tiles, 0x7fffffff);
  expect_vdb_refused(d, "root_tiles", s, "tiles");
  s = good;
  put<std::uint32_t>(s, tiles + 4, 100000);
  expect_vdb_refused(d, "root_children", s, "children");
  // The first internal node's value chunk (after its two 4096-byte masks and a metadata
  // byte): a size of 2^40 bytes, which OpenVDB would allocate before reading.
  s = good;
  put<std::int64_t>(s, tiles + 8 + 12 + 8192 + 1, std::int64_t(1) << 40);
  expect_vdb_refused(d, "chunk_size", s, "compressed chunk");
  fs::remove_all(d);
}

/// Writes slice k of @p ref (int16) as one DICOM file of a series in @p dir.
void write_dicom_slice(const fs::path& dir, const fleet::data_gen::volume& ref, int k) {
  std::ofstream f(dir / ("slice" + std::to_string(100 + k) + ".dcm"), std::ios::binary);
  f << fleet::test::dicom_slice(ref.view(), k);
}

TEST(VolumeReader, DicomSlicesOfAnotherSizeOrShortPixelDataAreRefused) {
  // vtkDICOMImageReader 9.1 copies every slice with the first slice's byte count: a smaller
  // slice would be read past its end (heap overflow), a larger one written past the image.
  const fs::path d = fresh_dir("dicom_bad");
  const auto ref = make();
  fleet::data_gen::field_params p;
  p.type = fleet::scalar_type::int16;
  p.dims = {5, 4, 1};
  const auto small = fleet::data_gen::make_field(p);
  write_dicom_slice(d, small, 0);  // as slice100.dcm: renamed, then the series' slices
  fs::rename(d / "slice100.dcm", d / "small.dcm");
  write_dicom_slice(d, ref, 0);
  write_dicom_slice(d, ref, 1);
  EXPECT_THROW(read_volume(d.string()), fleet::error);
  // The same with the larger slice first: the smaller one would be read past its end.
  fs::rename(d / "small.dcm", d / "zz-small.dcm");
  expect_read_error(d, "image size");
  fs::remove_all(d);
}

TEST(VolumeReader, DicomSliceCutInsideItsPixelDataIsRefused) {
  // DICOMParser would read the short slice and the reader copy what memory held for the rest.
  const fs::path d = fresh_dir("dicom_cut");
  const auto ref = make();
  for (int k = 0; k < 3; ++k) write_dicom_slice(d, ref, k);
  EXPECT_NO_THROW(read_volume(d.string()));
  const fs::path victim = d / "slice101.dcm";
  ASSERT_TRUE(fs::exists(victim));
  fs::resize_file(victim, fs::file_size(victim) - 7);
  expect_read_error(d, "pixel data");
  fs::remove_all(d);
}

TEST(VolumeReader, DicomSeriesDirectory) {
  const fs::path d = fresh_dir("dicom");
  const auto ref = make();
  const fleet::volume_view w = ref.view();
  for (int k = 0; k < int(w.dims[2]); ++k) write_dicom_slice(d, ref, k);
  const auto r = read_volume(d.string());
  EXPECT_EQ(r.format, fleet::io::input_format::dicom);
  ASSERT_EQ(r.view.type, fleet::scalar_type::int16);
  ASSERT_EQ(r.view.dims, w.dims);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.view.spacing[a], w.spacing[a], 1e-6) << a;
  // vtkDICOMImageReader puts the last row of each slice first (VTK's bottom-up image order) and
  // the last slice first: rows and slices both reversed, a rotation by 180 degrees about x (not a
  // mirror), so the surface keeps its shape and orientation.
  const auto* s = static_cast<const std::int16_t*>(r.view.data);
  const auto inc = r.view.effective_increments();
  for (std::int64_t k = 0; k < w.dims[2]; ++k)
    for (std::int64_t j = 0; j < w.dims[1]; ++j)
      for (std::int64_t i = 0; i < w.dims[0]; ++i)
        ASSERT_EQ(s[i * inc[0] + j * inc[1] + k * inc[2]], ref.value(i, w.dims[1] - 1 - j, w.dims[2] - 1 - k))
            << i << "," << j << "," << k;
  fs::remove_all(d);
}

TEST(VolumeReader, BadInputsGiveClearErrors) {
  const fs::path d = fresh_dir("bad");
  const auto ref = make();
  expect_read_error(d / "missing.vti", "does not exist");
  std::ofstream(d / "a.xyz") << "hello";
  expect_read_error(d / "a.xyz", "cannot tell the format");
  for (const char* ext : {".vti", ".vtk", ".mha", ".nrrd", ".nii", ".nii.gz", ".vdb"}) {
    std::ofstream(d / (std::string("garbage") + ext)) << "this is not a volume\n";
    expect_read_error(d / (std::string("garbage") + ext), "cannot read");
    std::ofstream(d / (std::string("empty") + ext));
    expect_read_error(d / (std::string("empty") + ext), "cannot read");
  }
  // Truncated files from every writer: each cut to half its size.
  const auto img = to_image(ref);
  {
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetFileName((d / "full.vti").c_str());
    w->SetInputData(img);
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    w->SetCompressorTypeToNone();
    w->Write();
    vtkNew<vtkStructuredPointsWriter> l;
    l->SetFileName((d / "full.vtk").c_str());
    l->SetInputData(img);
    l->SetFileTypeToBinary();
    l->Write();
    for (bool compress : {true, false}) {
      vtkNew<vtkMetaImageWriter> m;
      m->SetFileName((d / (compress ? "full.mha" : "fullu.mha")).c_str());
      m->SetCompression(compress);
      m->SetInputData(img);
      m->Write();
    }
  }
  fleet::io::write_volume((d / "full.nii").string(), ref.view());
  fleet::io::write_volume((d / "full.nii.gz").string(), ref.view());
  for (const char* name : {"full.vti", "full.vtk", "full.mha", "fullu.mha", "full.nii", "full.nii.gz"}) {
    const std::string cut = std::string("cut_") + name;
    fs::copy_file(d / name, d / cut);
    fs::resize_file(d / cut, fs::file_size(d / name) / 2);
    expect_read_error(d / cut, "cannot read");
  }
  // A .nii.gz whose stream is damaged past its header: an error (zlib's checks), not garbage.
  {
    std::string bytes = fleet::test::file_bytes(d / "full.nii.gz");
    for (std::size_t i = bytes.size() / 2; i + 8 < bytes.size(); ++i) bytes[i] = char(bytes[i] ^ 0x5a);
    std::ofstream(d / "damaged.nii.gz", std::ios::binary) << bytes;
    expect_read_error(d / "damaged.nii.gz", "cannot read");
  }
  // An array of an unsupported type (strings are not numbers); an array that is not there.
  {
    auto simg = vtkSmartPointer<vtkImageData>::New();
    simg->SetDimensions(3, 3, 3);
    vtkNew<vtkStringArray> sa;
    sa->SetName("names");
    sa->SetNumberOfValues(27);
    simg->GetPointData()->AddArray(sa);
    vtkNew<vtkXMLImageDataWriter> w;
    w->SetFileName((d / "strings.vti").c_str());
    w->SetInputData(simg);
    w->Write();
  }
  expect_read_error(d / "strings.vti", "no point data array");
  fleet::io::read_options o;
  o.array = "nope";
  expect_read_error(d / "full.vti", "no point array named 'nope'", o);
  // A DICOM "series" that is a file, and an empty directory.
  fleet::io::read_options dicom;
  dicom.format = fleet::io::input_format::dicom;
  expect_read_error(d / "full.vti", "directory", dicom);
  fs::create_directories(d / "empty_series");
  expect_read_error(d / "empty_series", "no files");
  fs::create_directories(d / "bad_series");
  std::ofstream(d / "bad_series" / "x.dcm") << "not DICOM";
  expect_read_error(d / "bad_series", "none of the directory's 1 file(s) is a DICOM file");
  // A folder of other volumes (a user's slip): the same, not the reader's "Couldn't get sorted
  // files".
  fs::copy_file(d / "full.vti", d / "bad_series" / "full.vti");
  expect_read_error(d / "bad_series", "none of the directory's 2 file(s) is a DICOM file");
  // Only the files this test made are there (nothing half-read was written anywhere).
  fs::remove_all(d);
}

/// @p ref written by VTK as a zlib-compressed .vti at @p f, base64-encoded: appended (after
/// <AppendedData>, 32-bit headers) or inline (inside each DataArray tag, 64-bit headers); the
/// file's text.
std::string compressed_vti(const fs::path& f, const fleet::data_gen::volume& ref, bool inline_arrays) {
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetFileName(f.c_str());
  w->SetInputData(to_image(ref));
  if (inline_arrays) {
    w->SetDataModeToBinary();
    w->SetHeaderTypeToUInt64();
  } else {
    w->SetDataModeToAppended();
    w->SetHeaderTypeToUInt32();
  }
  w->SetCompressorTypeToZLib();
  EXPECT_EQ(w->Write(), 1) << f;
  return fleet::test::file_bytes(f);
}

/// @p text with its 4 characters at @p at replaced by @p with, written as @p f: read_volume must
/// refuse it with @p words.
void expect_edit_refused(std::string text, std::size_t at, const char* with, const fs::path& f,
                         const std::string& words) {
  text.replace(at, 4, with);
  std::ofstream(f, std::ios::binary) << text;
  expect_read_error(f, words);
}

TEST(VolumeReader, AnArrayWithAnOffsetIsCheckedAsAppendedWhateverItsFormatSays) {
  // VTK 9.1 reads an array as appended when it has an offset attribute, whatever its format
  // attribute says; its compression header must be checked then too (fuzz_read_vti: a mangled
  // format and a huge block count made VTK allocate and fill gigabytes, a timeout).
  const fs::path d = fresh_dir("offset_format");
  const auto ref = make();
  std::string text = compressed_vti(d / "z.vti", ref, false);
  const std::size_t fmt = text.find("format=\"appended\"");
  ASSERT_NE(fmt, std::string::npos);
  text.replace(fmt, 17, "format=\"apUended\"");
  std::ofstream(d / "mangled.vti", std::ios::binary) << text;
  // The format's name is not what VTK goes by: the file still reads, with the same samples.
  expect_same_samples(read_volume((d / "mangled.vti").string()), ref, "mangled format");
  // The first 3 bytes of the block count set (base64 "////"): 16777215 blocks claimed.
  const std::size_t data = text.find('_', text.find("<AppendedData"));
  ASSERT_NE(data, std::string::npos);
  expect_edit_refused(text, data + 1, "////", d / "huge.vti", "16777215 compressed blocks");
  fs::remove_all(d);
}

TEST(VolumeReader, InlineBase64CompressionHeadersAreCheckedToo) {
  // An inline ("binary") array is base64 after white space inside its DataArray tag; its
  // compression header is decoded (VTK's base64) and checked like an appended one's.
  const fs::path d = fresh_dir("inline_base64");
  const auto ref = make();
  std::string text = compressed_vti(d / "i.vti", ref, true);
  expect_same_samples(read_volume((d / "i.vti").string()), ref, "inline base64");
  const std::size_t tag = text.find("<DataArray");
  ASSERT_NE(tag, std::string::npos);
  const std::size_t first = text.find_first_not_of(" \t\r\n", text.find('>', tag) + 1);
  ASSERT_NE(first, std::string::npos);
  // The low 3 bytes of the block count set; then a header that ends before its three words.
  expect_edit_refused(text, first, "////", d / "huge.vti", "16777215 compressed blocks");
  expect_edit_refused(text, first, "A===", d / "short.vti", "no complete compression header");
  fs::remove_all(d);
}

TEST(VolumeReader, LegacyFieldBlocksWithoutAnArrayCountAreRefusedBeforeVtkReadsThem) {
  // VTK 9.1's vtkStructuredPointsReader crashes (a null field data used) on a dataset-level FIELD
  // block whose array count cannot be read (fuzz_read_vtk). A well-formed block still reads.
  const fs::path d = fresh_dir("legacy_field");
  const auto ref = make();
  {
    auto image = to_image(ref);
    vtkNew<vtkDoubleArray> time;
    time->SetName("TIME");
    time->InsertNextValue(0.5);
    image->GetFieldData()->AddArray(time);
    vtkNew<vtkStructuredPointsWriter> w;
    w->SetFileName((d / "field.vtk").c_str());
    w->SetInputData(image);
    w->SetFileTypeToASCII();
    w->Write();
  }
  std::string text = fleet::test::file_bytes(d / "field.vtk");
  const std::size_t field = text.find("FIELD FieldData 1");
  ASSERT_NE(field, std::string::npos) << text.substr(0, 400);
  expect_same_samples(read_volume((d / "field.vtk").string()), ref, "dataset-level FIELD block");
  text.replace(field, 17, "FIELD FieldData x");
  std::ofstream(d / "uncounted.vtk", std::ios::binary) << text;
  expect_read_error(d / "uncounted.vtk", "a FIELD block without a name and an array count");
  fs::remove_all(d);
}

TEST(VolumeReader, ValueRangeMatchesBruteForce) {
  const auto ref = make(fleet::scalar_type::float32);
  const fleet::volume_view v = ref.view();
  double lo = 1e300, hi = -1e300;
  for (std::int64_t k = 0; k < v.dims[2]; ++k)
    for (std::int64_t j = 0; j < v.dims[1]; ++j)
      for (std::int64_t i = 0; i < v.dims[0]; ++i) {
        lo = std::min(lo, ref.value(i, j, k));
        hi = std::max(hi, ref.value(i, j, k));
      }
  const auto r = fleet::io::value_range(v);
  EXPECT_EQ(r[0], lo);
  EXPECT_EQ(r[1], hi);
  std::vector<float> nan(8, std::nanf(""));
  nan[3] = 2.5f;
  fleet::volume_view n;
  n.data = nan.data();
  n.dims = {2, 2, 2};
  const auto rn = fleet::io::value_range(n);
  EXPECT_EQ(rn[0], 2.5);
  EXPECT_EQ(rn[1], 2.5);
}

TEST(VolumeReader, FormatNames) {
  using fleet::io::input_format;
  EXPECT_EQ(fleet::io::input_format_for_path("x.NII.GZ"), input_format::nifti);
  EXPECT_EQ(fleet::io::input_format_for_path("x.nhdr"), input_format::nrrd);
  EXPECT_EQ(fleet::io::parse_input_format("vtk"), input_format::vtk_legacy);
  EXPECT_THROW(fleet::io::parse_input_format("png"), fleet::error);
}

}  // namespace

namespace {

/// read_volume_box() against the whole file read and cut: the same samples, bitwise, the same
/// placement (origin, spacing, direction; extent_begin moved by the box's begin).
void expect_box_is_crop_of_whole(const fs::path& f, const std::array<std::int64_t, 3>& b,
                                 const std::array<std::int64_t, 3>& e) {
  SCOPED_TRACE(f.string());
  const auto whole = read_volume(f.string());
  const auto box = fleet::io::read_volume_box(f.string(), {}, b, e);
  const fleet::volume_view& w = whole.view;
  const fleet::volume_view& v = box.view;
  ASSERT_EQ(v.type, w.type);
  for (int a = 0; a < 3; ++a) {
    ASSERT_EQ(v.dims[a], e[a] - b[a]);
    EXPECT_EQ(v.extent_begin[a], w.extent_begin[a] + b[a]);
    EXPECT_EQ(v.spacing[a], w.spacing[a]);
    EXPECT_EQ(v.origin[a], w.origin[a]);
  }
  EXPECT_EQ(v.direction, w.direction);
  const auto wi = w.effective_increments(), vi = v.effective_increments();
  const auto size = std::int64_t(fleet::scalar_type_size(v.type));
  for (std::int64_t k = 0; k < v.dims[2]; ++k)
    for (std::int64_t j = 0; j < v.dims[1]; ++j)
      for (std::int64_t i = 0; i < v.dims[0]; ++i) {
        const auto* p = static_cast<const unsigned char*>(v.data) +
                        (i * vi[0] + j * vi[1] + k * vi[2] + v.component) * size;
        const auto* q = static_cast<const unsigned char*>(w.data) +
                        ((i + b[0]) * wi[0] + (j + b[1]) * wi[1] + (k + b[2]) * wi[2] + w.component) * size;
        ASSERT_EQ(std::memcmp(p, q, std::size_t(size)), 0) << i << "," << j << "," << k;
      }
}

}  // namespace

TEST(VolumeReader, BoxesAreExactlyTheCropOfTheWholeVolume) {
  const fs::path d = fresh_dir("box");
  const auto ref = make();
  fleet::io::write_volume((d / "g.raw").string(), ref.view());
  fleet::io::write_volume((d / "g.vti").string(), ref.view());
  fleet::io::write_volume((d / "g.nii").string(), ref.view());
  fleet::io::write_volume((d / "g.mha").string(), ref.view());
  {  // a NIfTI file placed by a rotated qform
    const auto img = to_image(ref, false);
    img->SetSpacing(ref.spacing().data());
    const double c = std::cos(0.3), s = std::sin(0.3);
    vtkNew<vtkMatrix4x4> q;
    const double qe[16] = {c, -s, 0, 10, s, c, 0, -20, 0, 0, 1, 5, 0, 0, 0, 1};
    q->DeepCopy(qe);
    vtkNew<vtkNIFTIImageWriter> w;
    w->SetFileName((d / "q.nii").c_str());
    w->SetInputData(img);
    w->SetQFormMatrix(q);
    w->Write();
  }
  for (const char* name : {"g.raw", "g.vti", "g.nii", "q.nii", "g.mha"}) {
    expect_box_is_crop_of_whole(d / name, {0, 0, 0}, {13, 11, 9});  // the whole
    expect_box_is_crop_of_whole(d / name, {2, 3, 4}, {9, 11, 7});   // inside, x cut too
    expect_box_is_crop_of_whole(d / name, {0, 0, 5}, {13, 11, 9});  // a slab
  }
  const auto info = fleet::io::probe_volume((d / "g.raw").string());
  EXPECT_EQ(info.dims, (std::array<std::int64_t, 3>{13, 11, 9}));
  EXPECT_TRUE(info.partial_reads);
  EXPECT_FALSE(fleet::io::probe_volume((d / "g.mha").string()).partial_reads);
  EXPECT_THROW(fleet::io::read_volume_box((d / "g.raw").string(), {}, {0, 0, 0}, {14, 11, 9}),
               fleet::error);
  EXPECT_THROW(fleet::io::read_volume_box((d / "g.vti").string(), {}, {3, 0, 0}, {3, 11, 9}),
               fleet::error);
  fs::remove_all(d);
}
