// .vdb out (fleet gen): an OpenVDB FloatGrid "density" through OpenVDB's dense-to-sparse copy; in
// fleet_io_vdb_objects (vdb_module.h).
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include "core/scalar_dispatch.h"
#include "io/vdb_module.h"

namespace fleet::io::detail {

void write_vdb_file(const std::string& path, const volume_view& v,
                    const std::vector<std::byte>& data) {
  openvdb::initialize();
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  for (int a = 0; a < 3; ++a) {
    m(a, a) = v.spacing[a];
    m(3, a) = v.origin[a] + v.spacing[a] * double(v.extent_begin[a]);
  }
  grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  // Samples as float, x fastest, then OpenVDB's own parallel dense-to-sparse copy.
  std::vector<float> f(static_cast<std::size_t>(v.sample_count()));
  fleet::detail::visit_scalar_type(v.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    const T* s = reinterpret_cast<const T*>(data.data());
    for (std::size_t n = 0; n < f.size(); ++n) f[n] = static_cast<float>(s[n]);
  });
  const openvdb::CoordBBox box(
      openvdb::Coord(0, 0, 0),
      openvdb::Coord(int(v.dims[0] - 1), int(v.dims[1] - 1), int(v.dims[2] - 1)));
  openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box, f.data());
  openvdb::tools::copyFromDense(dense, *grid, 0.0f);  // exact zeros stay inactive background
  openvdb::io::File file(path);
  file.write({grid});
  file.close();
}

}  // namespace fleet::io::detail
