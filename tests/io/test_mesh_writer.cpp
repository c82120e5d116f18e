// fleet::io::write_mesh, read back with VTK's own readers (vtkXMLPolyDataReader, vtkPolyDataReader,
// vtkPLYReader, vtkSTLReader, vtkOBJReader) and, for glTF, by parsing its JSON and base64 buffer
// here: the same points, triangles and normals as the mesh in memory. Failures leave no file.
#include <gtest/gtest.h>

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

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <variant>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "io/mesh_writer.h"

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("fleet_meshw_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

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

// A small JSON reader for the test (objects, arrays, strings, numbers, true/false/null).
struct json {
  std::variant<std::nullptr_t, double, std::string, std::vector<json>, std::map<std::string, json>, bool> v;
  const json& operator[](const std::string& k) const { return std::get<4>(v).at(k); }
  const json& operator[](std::size_t i) const { return std::get<3>(v).at(i); }
  double num() const { return std::get<1>(v); }
  const std::string& str() const { return std::get<2>(v); }
  bool has(const std::string& k) const { return std::get<4>(v).count(k) != 0; }
  std::size_t size() const { return std::get<3>(v).size(); }
};

json parse_json(const std::string& s, std::size_t& i) {
  auto ws = [&] { while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i; };
  ws();
  json out;
  if (s[i] == '{') {
    std::map<std::string, json> m;
    ++i;
    ws();
    if (s[i] == '}') { ++i; out.v = m; return out; }
    for (;;) {
      json k = parse_json(s, i);
      ws();
      EXPECT_EQ(s[i], ':');
      ++i;
      m[k.str()] = parse_json(s, i);
      ws();
      if (s[i++] == '}') break;
    }
    out.v = m;
  } else if (s[i] == '[') {
    std::vector<json> a;
    ++i;
    ws();
    if (s[i] == ']') { ++i; out.v = a; return out; }
    for (;;) {
      a.push_back(parse_json(s, i));
      ws();
      if (s[i++] == ']') break;
    }
    out.v = a;
  } else if (s[i] == '"') {
    const std::size_t e = s.find('"', i + 1);
    out.v = s.substr(i + 1, e - i - 1);
    i = e + 1;
  } else if (s.compare(i, 4, "true") == 0) { out.v = true; i += 4; }
  else if (s.compare(i, 5, "false") == 0) { out.v = false; i += 5; }
  else if (s.compare(i, 4, "null") == 0) { out.v = nullptr; i += 4; }
  else {
    char* e = nullptr;
    out.v = std::strtod(s.c_str() + i, &e);
    i = std::size_t(e - s.c_str());
  }
  return out;
}

std::vector<unsigned char> base64_decode(const std::string& s) {
  std::vector<unsigned char> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char ch : s) {
    int v;
    if (ch >= 'A' && ch <= 'Z') v = ch - 'A';
    else if (ch >= 'a' && ch <= 'z') v = ch - 'a' + 26;
    else if (ch >= '0' && ch <= '9') v = ch - '0' + 52;
    else if (ch == '+') v = 62;
    else if (ch == '/') v = 63;
    else break;  // '='
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

TEST(MeshWriter, GltfJsonAndEmbeddedBufferHoldTheMesh) {
  const fs::path d = fresh_dir("gltf");
  const auto m = make_mesh(true);  // 64-bit ids in memory, 32-bit in the file
  fleet::io::write_mesh((d / "m.gltf").string(), m);
  std::ifstream f(d / "m.gltf");
  std::stringstream ss;
  ss << f.rdbuf();
  std::size_t i = 0;
  const json g = parse_json(ss.str(), i);
  EXPECT_EQ(g["asset"]["version"].str(), "2.0");
  const json& prim = g["meshes"][0]["primitives"][0];
  EXPECT_EQ(prim["mode"].num(), 4);  // triangles
  const std::string uri = g["buffers"][0]["uri"].str();
  const std::string prefix = "data:application/octet-stream;base64,";
  ASSERT_EQ(uri.compare(0, prefix.size(), prefix), 0);
  const auto buf = base64_decode(uri.substr(prefix.size()));
  ASSERT_EQ(double(buf.size()), g["buffers"][0]["byteLength"].num());
  auto accessor_bytes = [&](const json& acc, std::size_t elem) {
    const json& bv = g["bufferViews"][std::size_t(acc["bufferView"].num())];
    const std::size_t off = std::size_t(bv["byteOffset"].num()) + (acc.has("byteOffset") ? std::size_t(acc["byteOffset"].num()) : 0);
    EXPECT_LE(off + std::size_t(acc["count"].num()) * elem, buf.size());
    return buf.data() + off;
  };
  const json& pos = g["accessors"][std::size_t(prim["attributes"]["POSITION"].num())];
  ASSERT_EQ(pos["count"].num(), double(m.point_count()));
  EXPECT_EQ(pos["componentType"].num(), 5126);
  EXPECT_EQ(pos["type"].str(), "VEC3");
  const unsigned char* p = accessor_bytes(pos, 12);
  EXPECT_EQ(0, std::memcmp(p, m.points.data(), std::size_t(m.point_count()) * 12));
  for (int c = 0; c < 3; ++c) {
    float lo = m.points[c], hi = m.points[c];
    for (std::int64_t k = 0; k < m.point_count(); ++k) {
      lo = std::min(lo, m.points[3 * k + c]);
      hi = std::max(hi, m.points[3 * k + c]);
    }
    EXPECT_EQ(float(pos["min"][std::size_t(c)].num()), lo);
    EXPECT_EQ(float(pos["max"][std::size_t(c)].num()), hi);
  }
  const json& nrm = g["accessors"][std::size_t(prim["attributes"]["NORMAL"].num())];
  EXPECT_EQ(0, std::memcmp(accessor_bytes(nrm, 12), m.normals.data(), std::size_t(m.point_count()) * 12));
  const json& idx = g["accessors"][std::size_t(prim["indices"].num())];
  ASSERT_EQ(idx["count"].num(), double(3 * m.cell_count()));
  EXPECT_EQ(idx["componentType"].num(), 5125);  // UNSIGNED_INT
  const unsigned char* ib = accessor_bytes(idx, 4);
  for (std::int64_t t = 0; t < m.cell_count(); ++t)
    for (int c = 0; c < 3; ++c) {
      std::uint32_t id;
      std::memcpy(&id, ib + 4 * (3 * t + c), 4);
      ASSERT_EQ(id, std::uint32_t(m.cell_vertex(t, c)));
    }
  fs::remove_all(d);
}

TEST(MeshWriter, EmptyMeshGivesValidFiles) {
  const fs::path d = fresh_dir("empty");
  const auto m = make_mesh(false, 1000.0);  // above every sample: no surface
  ASSERT_EQ(m.cell_count(), 0);
  for (const char* ext : {"vtp", "ply", "stl", "obj", "vtk", "gltf"}) {
    const fs::path f = d / (std::string("e.") + ext);
    fleet::io::write_mesh(f.string(), m);
    EXPECT_TRUE(fs::exists(f)) << f;
  }
  EXPECT_EQ(read_with<vtkXMLPolyDataReader>(d / "e.vtp")->GetNumberOfPolys(), 0);
  EXPECT_EQ(read_with<vtkPolyDataReader>(d / "e.vtk")->GetNumberOfPolys(), 0);
  std::ifstream f(d / "e.gltf");
  std::stringstream ss;
  ss << f.rdbuf();
  std::size_t i = 0;
  const json g = parse_json(ss.str(), i);
  EXPECT_EQ(g["asset"]["version"].str(), "2.0");
  fs::remove_all(d);
}

TEST(MeshWriter, FailuresAreClearAndLeaveNoFile) {
  const fs::path d = fresh_dir("bad");
  const auto m = make_mesh(false);
  EXPECT_THROW(fleet::io::write_mesh((d / "m.xyz").string(), m), fleet::error);
  for (const char* ext : {"vtp", "ply", "stl", "obj", "vtk", "gltf"})
    EXPECT_THROW(fleet::io::write_mesh((d / "no" / "such" / (std::string("m.") + ext)).string(), m),
                 fleet::error)
        << ext;
  EXPECT_THROW(fleet::io::parse_mesh_format("fbx"), fleet::error);
  EXPECT_EQ(fleet::io::mesh_format_for_path("A.GLTF"), fleet::io::mesh_format::gltf);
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
