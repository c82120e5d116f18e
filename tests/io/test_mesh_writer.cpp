// fleet::io::write_mesh, read back with VTK's own readers (vtkXMLPolyDataReader, vtkPolyDataReader,
// vtkPLYReader, vtkSTLReader, vtkOBJReader) and, for glTF, its JSON read with nlohmann-json and
// its buffer decoded with VTK's base64 (.gltf) or taken from the GLB container (.glb): the same
// points, triangles and normals as the mesh in memory. Failures leave no file.
#include <gtest/gtest.h>

#include <vtkBase64Utilities.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSTLReader.h>
#include <vtkXMLPolyDataReader.h>

#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "io_test_files.h"
#include "io/mesh_writer.h"

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return fleet::test::fresh_dir("meshw", name); }

/// A sphere of radius 6 in a 20^3 float volume with an origin off zero, contoured with every
/// optional array.
fleet::triangle_mesh make_mesh(bool ids64, double iso = 6.0) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::sphere;
  p.dims = {20, 20, 20};
  p.origin = {1.5, -2.0, 0.25};
  static fleet::data_gen::volume vol = fleet::data_gen::make_field(p);
  fleet::contour_options o;
  o.values = {iso};
  o.compute_normals = true;
  o.compute_gradients = true;
  o.compute_scalars = true;
  fleet::triangle_mesh m;
  m.use_64bit_ids = ids64;
  fleet::flying_edges_3d(vol.view(), o, m);
  return m;
}

/// A gyroid in a 64^3 volume, with normals when asked: its PLY faces, STL facets and glTF
/// buffer fill many of the writers' 1 MiB buffers, written behind on the writer thread.
fleet::triangle_mesh make_large_mesh(bool normals, bool ids64 = false) {
  fleet::data_gen::field_params p;
  p.kind = fleet::data_gen::field_kind::gyroid;
  p.dims = {64, 64, 64};
  static fleet::data_gen::volume vol = fleet::data_gen::make_field(p);
  fleet::contour_options o;
  o.values = {0.3};
  o.compute_normals = normals;
  fleet::triangle_mesh m;
  m.use_64bit_ids = ids64;
  fleet::flying_edges_3d(vol.view(), o, m);
  return m;
}

void expect_points_and_triangles(vtkPolyData* pd, const fleet::triangle_mesh& m, const std::string& what) {
  ASSERT_NE(pd, nullptr) << what;
  ASSERT_EQ(pd->GetNumberOfPoints(), m.point_count()) << what;
  ASSERT_EQ(pd->GetNumberOfPolys(), m.cell_count()) << what;
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
    double x[3];
    pd->GetPoint(i, x);
    for (int c = 0; c < 3; ++c) ASSERT_EQ(float(x[c]), m.points[3 * i + c]) << what << " point " << i;
  }
  vtkNew<vtkIdList> ids;
  vtkCellArray* polys = pd->GetPolys();
  for (vtkIdType t = 0; t < m.cell_count(); ++t) {
    polys->GetCellAtId(t, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 3) << what;
    for (int c = 0; c < 3; ++c) ASSERT_EQ(ids->GetId(c), m.cell_vertex(t, c)) << what << " triangle " << t;
  }
}

void expect_array(vtkDataArray* a, const float* want, std::int64_t n, const std::string& what) {
  ASSERT_NE(a, nullptr) << what;
  ASSERT_EQ(a->GetNumberOfTuples(), n) << what;
  ASSERT_EQ(a->GetNumberOfComponents(), 3) << what;
  for (std::int64_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(float(a->GetComponent(i, c)), want[3 * i + c]) << what << " " << i;
}

template <class Reader>
vtkSmartPointer<vtkPolyData> read_with(const fs::path& f) {
  vtkNew<Reader> r;
  r->SetFileName(f.c_str());
  r->Update();
  return r->GetOutput();
}

TEST(MeshWriter, VtpAndLegacyVtkHoldEveryArray) {
  const fs::path d = fresh_dir("vtk");
  for (bool ids64 : {false, true}) {
    const auto m = make_mesh(ids64);
    ASSERT_GT(m.cell_count(), 100);
    fleet::io::mesh_write_options o;
    o.scalars_name = "distance";
    fleet::io::write_mesh((d / "m.vtp").string(), m, std::nullopt, o);
    fleet::io::write_mesh((d / "m.vtk").string(), m, std::nullopt, o);
    for (const auto& pd : {read_with<vtkXMLPolyDataReader>(d / "m.vtp"), read_with<vtkPolyDataReader>(d / "m.vtk")}) {
      expect_points_and_triangles(pd, m, "vtk formats");
      expect_array(pd->GetPointData()->GetArray("Normals"), m.normals.data(), m.point_count(), "normals");
      expect_array(pd->GetPointData()->GetArray("Gradients"), m.gradients.data(), m.point_count(), "gradients");
      vtkDataArray* s = pd->GetPointData()->GetArray("distance");
      ASSERT_NE(s, nullptr);
      const float* want = reinterpret_cast<const float*>(m.scalars.data());
      for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i) ASSERT_EQ(float(s->GetComponent(i, 0)), want[i]);
    }
  }
  fs::remove_all(d);
}

TEST(MeshWriter, PlyAndObjReadBackThroughVtk) {
  const fs::path d = fresh_dir("plyobj");
  const auto m = make_mesh(false);
  fleet::io::write_mesh((d / "m.ply").string(), m);
  fleet::io::write_mesh((d / "m.obj").string(), m);
  auto ply = read_with<vtkPLYReader>(d / "m.ply");
  expect_points_and_triangles(ply, m, "ply");
  expect_array(ply->GetPointData()->GetNormals(), m.normals.data(), m.point_count(), "ply normals");
  auto obj = read_with<vtkOBJReader>(d / "m.obj");
  expect_points_and_triangles(obj, m, "obj");
  expect_array(obj->GetPointData()->GetNormals(), m.normals.data(), m.point_count(), "obj normals");
  fs::remove_all(d);
}

TEST(MeshWriter, StlHoldsEveryTriangleAndItsFacetNormal) {
  const fs::path d = fresh_dir("stl");
  const auto m = make_mesh(false);
  fleet::io::write_mesh((d / "m.stl").string(), m);
  vtkNew<vtkSTLReader> r;
  r->SetFileName((d / "m.stl").c_str());
  r->MergingOff();  // STL has no shared points: each triangle's three corners, in order
  r->Update();
  vtkPolyData* pd = r->GetOutput();
  ASSERT_EQ(pd->GetNumberOfPolys(), m.cell_count());
  vtkNew<vtkIdList> ids;
  for (vtkIdType t = 0; t < m.cell_count(); ++t) {
    pd->GetPolys()->GetCellAtId(t, ids);
    for (int c = 0; c < 3; ++c) {
      double x[3];
      pd->GetPoint(ids->GetId(c), x);
      for (int a = 0; a < 3; ++a) ASSERT_EQ(float(x[a]), m.points[3 * m.cell_vertex(t, c) + a]);
    }
  }
  // The facet normals (not read by VTK): unit vectors on the side the vertex normals point to.
  std::ifstream f(d / "m.stl", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), 84 + 50 * std::size_t(m.cell_count()));
  EXPECT_NE(std::string(bytes.data(), 5), "solid");
  for (std::int64_t t = 0; t < m.cell_count(); ++t) {
    float n[3];
    std::memcpy(n, bytes.data() + 84 + 50 * t, 12);
    const float* vn = &m.normals[3 * m.cell_vertex(t, 0)];
    EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-5);
    EXPECT_GT(n[0] * vn[0] + n[1] * vn[1] + n[2] * vn[2], 0.0f) << "triangle " << t;
  }
  fs::remove_all(d);
}

using json = nlohmann::json;

/// A .glb container split into its JSON chunk (parsed) and its binary chunk; fails the test
/// unless the header and the chunk headers agree with the file.
std::pair<json, std::vector<unsigned char>> read_glb(const fs::path& f) {
  const std::string bytes = fleet::test::file_bytes(f);
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    if (at + 4 <= bytes.size()) std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  EXPECT_EQ(bytes.compare(0, 4, "glTF"), 0);
  EXPECT_EQ(u32(4), 2u);            // version
  EXPECT_EQ(u32(8), bytes.size());  // total length
  const std::uint32_t json_len = u32(12);
  EXPECT_EQ(u32(16), 0x4E4F534Au);  // "JSON"
  EXPECT_EQ(json_len % 4, 0u);
  EXPECT_LE(20 + std::size_t(json_len), bytes.size());
  const json g = json::parse(bytes.substr(20, json_len));
  std::vector<unsigned char> bin;
  const std::size_t at = 20 + json_len;
  if (at < bytes.size()) {
    const std::uint32_t bin_len = u32(at);
    EXPECT_EQ(u32(at + 4), 0x004E4942u);  // "BIN"
    EXPECT_EQ(at + 8 + bin_len, bytes.size());
    bin.assign(bytes.begin() + std::ptrdiff_t(at + 8), bytes.end());
  }
  return {g, bin};
}

/// The buffer of a .gltf: its data URI decoded with VTK's base64.
std::vector<unsigned char> gltf_buffer(const json& g) {
  const std::string uri = g["buffers"][0]["uri"];
  const std::string prefix = "data:application/octet-stream;base64,";
  EXPECT_EQ(uri.compare(0, prefix.size(), prefix), 0);
  const std::string b64 = uri.substr(prefix.size());
  std::vector<unsigned char> buf(b64.size());
  buf.resize(vtkBase64Utilities::DecodeSafely(reinterpret_cast<const unsigned char*>(b64.data()),
                                              b64.size(), buf.data(), buf.size()));
  return buf;
}

/// The glTF document @p g with its buffer @p buf holds the points, normals and triangles of @p m.
void expect_gltf_holds(const json& g, const std::vector<unsigned char>& buf,
                       const fleet::triangle_mesh& m) {
  EXPECT_EQ(g["asset"]["version"], "2.0");
  const json& prim = g["meshes"][0]["primitives"][0];
  EXPECT_EQ(prim["mode"], 4);  // triangles
  ASSERT_GE(buf.size(), g["buffers"][0]["byteLength"].get<std::size_t>());
  ASSERT_LE(buf.size(),
            g["buffers"][0]["byteLength"].get<std::size_t>() + 3);  // GLB pads to 4 bytes
  auto accessor_bytes = [&](const json& acc, std::size_t elem) {
    const json& bv = g["bufferViews"][acc["bufferView"].get<std::size_t>()];
    const std::size_t off =
        bv["byteOffset"].get<std::size_t>() + acc.value("byteOffset", std::size_t(0));
    EXPECT_LE(off + acc["count"].get<std::size_t>() * elem, buf.size());
    return buf.data() + off;
  };
  const json& pos = g["accessors"][prim["attributes"]["POSITION"].get<std::size_t>()];
  ASSERT_EQ(pos["count"], m.point_count());
  EXPECT_EQ(pos["componentType"], 5126);
  EXPECT_EQ(pos["type"], "VEC3");
  const unsigned char* p = accessor_bytes(pos, 12);
  EXPECT_EQ(0, std::memcmp(p, m.points.data(), std::size_t(m.point_count()) * 12));
  for (int c = 0; c < 3; ++c) {
    float lo = m.points[c], hi = m.points[c];
    for (std::int64_t k = 0; k < m.point_count(); ++k) {
      lo = std::min(lo, m.points[3 * k + c]);
      hi = std::max(hi, m.points[3 * k + c]);
    }
    EXPECT_EQ(pos["min"][std::size_t(c)].get<float>(), lo);
    EXPECT_EQ(pos["max"][std::size_t(c)].get<float>(), hi);
  }
  ASSERT_EQ(prim["attributes"].contains("NORMAL"), m.layout.normals);
  if (m.layout.normals) {
    const json& nrm = g["accessors"][prim["attributes"]["NORMAL"].get<std::size_t>()];
    EXPECT_EQ(0, std::memcmp(accessor_bytes(nrm, 12), m.normals.data(),
                             std::size_t(m.point_count()) * 12));
  }
  const json& idx = g["accessors"][prim["indices"].get<std::size_t>()];
  ASSERT_EQ(idx["count"], 3 * m.cell_count());
  EXPECT_EQ(idx["componentType"], 5125);  // UNSIGNED_INT
  const unsigned char* ib = accessor_bytes(idx, 4);
  for (std::int64_t t = 0; t < m.cell_count(); ++t)
    for (int c = 0; c < 3; ++c) {
      std::uint32_t id;
      std::memcpy(&id, ib + 4 * (3 * t + c), 4);
      ASSERT_EQ(id, std::uint32_t(m.cell_vertex(t, c)));
    }
}

TEST(MeshWriter, GltfJsonAndEmbeddedBufferHoldTheMesh) {
  const fs::path d = fresh_dir("gltf");
  const auto m = make_mesh(true);  // 64-bit ids in memory, 32-bit in the file
  fleet::io::write_mesh((d / "m.gltf").string(), m);
  const json g = json::parse(fleet::test::file_bytes(d / "m.gltf"));
  const auto buf = gltf_buffer(g);
  ASSERT_EQ(buf.size(), g["buffers"][0]["byteLength"].get<std::size_t>());
  expect_gltf_holds(g, buf, m);
  fs::remove_all(d);
}

TEST(MeshWriter, GlbContainerHoldsTheSameDocumentAndBuffer) {
  const fs::path d = fresh_dir("glb");
  const auto m = make_mesh(false);
  fleet::io::write_mesh((d / "m.glb").string(), m);
  const auto [g, bin] = read_glb(d / "m.glb");
  EXPECT_FALSE(g["buffers"][0].contains("uri"));  // the binary chunk is the buffer
  expect_gltf_holds(g, bin, m);
  // The same document and bytes as the .gltf, but for the URI.
  fleet::io::write_mesh((d / "m.gltf").string(), m);
  json embedded = json::parse(fleet::test::file_bytes(d / "m.gltf"));
  const auto buf = gltf_buffer(embedded);
  embedded["buffers"][0].erase("uri");
  EXPECT_EQ(g, embedded);
  EXPECT_TRUE(std::equal(buf.begin(), buf.end(), bin.begin()));
  fs::remove_all(d);
}

TEST(MeshWriter, LargeMeshesSpanningManyBuffersReadBackWhole) {
  const fs::path d = fresh_dir("large");
  for (bool normals : {false, true}) {
    const auto m = make_large_mesh(normals);
    ASSERT_GT(13 * m.cell_count(), std::int64_t(3) << 20) << "the faces must span several buffers";
    fleet::io::write_mesh((d / "m.ply").string(), m);
    auto ply = read_with<vtkPLYReader>(d / "m.ply");
    expect_points_and_triangles(ply, m, normals ? "ply with normals" : "ply");
    if (normals)
      expect_array(ply->GetPointData()->GetNormals(), m.normals.data(), m.point_count(), "ply normals");
    // OBJ's text made in blocks on every thread, written in order.
    fleet::io::write_mesh((d / "m.obj").string(), m);
    auto obj = read_with<vtkOBJReader>(d / "m.obj");
    expect_points_and_triangles(obj, m, normals ? "obj with normals" : "obj");
    if (normals)
      expect_array(obj->GetPointData()->GetNormals(), m.normals.data(), m.point_count(), "obj normals");
    // glTF from the mesh's own arrays (32-bit ids) or from ids made 32-bit a block at a time.
    for (bool ids64 : {false, true}) {
      const auto mg = make_large_mesh(normals, ids64);
      fleet::io::write_mesh((d / "m.glb").string(), mg);
      const auto [g, bin] = read_glb(d / "m.glb");
      ASSERT_EQ(bin.size(), std::size_t(mg.point_count()) * 12 * (normals ? 2 : 1) +
                                std::size_t(mg.cell_count()) * 12);
      expect_gltf_holds(g, bin, mg);
      fleet::io::write_mesh((d / "m.gltf").string(), mg);
      const json embedded = json::parse(fleet::test::file_bytes(d / "m.gltf"));
      const auto buf = gltf_buffer(embedded);
      EXPECT_TRUE(buf.size() == bin.size() && std::equal(buf.begin(), buf.end(), bin.begin()));
    }
  }
  const auto m = make_large_mesh(false);
  fleet::io::write_mesh((d / "m.stl").string(), m);
  EXPECT_EQ(fs::file_size(d / "m.stl"), 84 + 50 * std::uintmax_t(m.cell_count()));
  vtkNew<vtkSTLReader> r;
  r->SetFileName((d / "m.stl").c_str());
  r->MergingOff();
  r->Update();
  ASSERT_EQ(r->GetOutput()->GetNumberOfPolys(), m.cell_count());
  double last[3];
  r->GetOutput()->GetPoint(3 * m.cell_count() - 1, last);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(float(last[a]), m.points[3 * m.cell_vertex(m.cell_count() - 1, 2) + a]);
  fs::remove_all(d);
}

/// The file size limit of this process set to @p bytes (writes past it fail with EFBIG instead of
/// raising SIGXFSZ) for the scope's life.
class file_size_limit {
public:
  explicit file_size_limit(rlim_t bytes) {
    old_handler_ = ::signal(SIGXFSZ, SIG_IGN);
    ::getrlimit(RLIMIT_FSIZE, &old_);
    rlimit l = old_;
    l.rlim_cur = bytes;
    ok_ = ::setrlimit(RLIMIT_FSIZE, &l) == 0;
  }
  ~file_size_limit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    ::signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
  bool ok_ = false;
};

TEST(MeshWriter, AWriteThatFailsMidwayThrowsAndLeavesTheOldFile) {
  const fs::path d = fresh_dir("full");
  const auto small = make_mesh(false);
  const auto large = make_large_mesh(true);
  for (const char* ext : {"ply", "stl", "obj", "glb"}) {
    const fs::path f = d / (std::string("m.") + ext);
    fleet::io::write_mesh(f.string(), small);
    const std::string before = fleet::test::file_bytes(f);
    {
      // Past the small mesh's file, within the large one's first buffers: the failure comes
      // from the writer thread, several buffers in.
      file_size_limit limit(3 << 20);
      ASSERT_TRUE(limit.ok());
      try {
        fleet::io::write_mesh(f.string(), large);
        ADD_FAILURE() << ext << ": no error";
      } catch (const fleet::error& e) {
        EXPECT_NE(std::string(e.what()).find("failed"), std::string::npos) << e.what();
      }
    }
    EXPECT_EQ(fleet::test::file_bytes(f), before) << ext;
  }
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    ++n;
    EXPECT_EQ(e.path().stem(), "m") << e.path();  // no temporary file left
  }
  EXPECT_EQ(n, 4u);
  fs::remove_all(d);
}

TEST(MeshWriter, EmptyMeshGivesValidFiles) {
  const fs::path d = fresh_dir("empty");
  const auto m = make_mesh(false, 1000.0);  // above every sample: no surface
  ASSERT_EQ(m.cell_count(), 0);
  for (const char* ext : {"vtp", "ply", "stl", "obj", "vtk", "gltf", "glb"}) {
    const fs::path f = d / (std::string("e.") + ext);
    fleet::io::write_mesh(f.string(), m);
    EXPECT_TRUE(fs::exists(f)) << f;
  }
  EXPECT_EQ(read_with<vtkXMLPolyDataReader>(d / "e.vtp")->GetNumberOfPolys(), 0);
  EXPECT_EQ(read_with<vtkPolyDataReader>(d / "e.vtk")->GetNumberOfPolys(), 0);
  EXPECT_EQ(json::parse(fleet::test::file_bytes(d / "e.gltf"))["asset"]["version"], "2.0");
  const auto [g, bin] = read_glb(d / "e.glb");
  EXPECT_EQ(g["asset"]["version"], "2.0");
  EXPECT_FALSE(g.contains("meshes"));
  EXPECT_TRUE(bin.empty());
  fs::remove_all(d);
}

TEST(MeshWriter, FailuresAreClearAndLeaveNoFile) {
  const fs::path d = fresh_dir("bad");
  const auto m = make_mesh(false);
  EXPECT_THROW(fleet::io::write_mesh((d / "m.xyz").string(), m), fleet::error);
  for (const char* ext : {"vtp", "ply", "stl", "obj", "vtk", "gltf", "glb"})
    EXPECT_THROW(fleet::io::write_mesh((d / "no" / "such" / (std::string("m.") + ext)).string(), m),
                 fleet::error)
        << ext;
  EXPECT_THROW(fleet::io::parse_mesh_format("fbx"), fleet::error);
  EXPECT_EQ(fleet::io::mesh_format_for_path("A.GLTF"), fleet::io::mesh_format::gltf);
  EXPECT_EQ(fleet::io::mesh_format_for_path("a.glb"), fleet::io::mesh_format::glb);
  EXPECT_EQ(fleet::io::parse_mesh_format("glb"), fleet::io::mesh_format::glb);
  // --format overrides the extension.
  fleet::io::write_mesh((d / "as_ply.dat").string(), m, fleet::io::mesh_format::ply);
  EXPECT_EQ(read_with<vtkPLYReader>(d / "as_ply.dat")->GetNumberOfPolys(), m.cell_count());
  // Nothing else: no temporary names left behind.
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    ++n;
    EXPECT_EQ(e.path().filename(), "as_ply.dat");
  }
  EXPECT_EQ(n, 1u);
  fs::remove_all(d);
}

}  // namespace
