// fleet._fleet: the core's Flying Edges on numpy arrays. The Python API (fleet.marching_cubes,
// fleet.contour) is in python/fleet/_api.py; this module does the array handling and the call.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <new>
#include <stdexcept>

#include "cut_and_pick.h"
#include "extract.h"
#include "labels.h"
#include "fleet/flying_edges.h"
#include "fleet/smp.h"
#include "fleet/version.h"

namespace py = pybind11;

namespace fleet::python {
void set_main_thread(unsigned long ident);
}

PYBIND11_MODULE(_fleet, m) {
  using namespace fleet::python;
  m.doc() = "Fleet's Flying Edges core on numpy arrays (use fleet.contour, fleet.marching_cubes)";
  m.attr("__version__") = fleet::version_string();
  // The backend's threads start, and memory for the first call is faulted in, now, while the
  // script makes or loads its arrays: the first call then waits for neither.
  fleet::prepare_first_extraction();

  static py::exception<fleet::cancelled> cancelled_type(m, "Cancelled", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fleet::memory_limit_error& e) {
      PyErr_SetString(PyExc_MemoryError, e.what());
    } catch (const fleet::cancelled& e) {
      PyErr_SetString(cancelled_type.ptr(), e.what());
    } catch (const fleet::error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  set_main_thread(
      py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>());

  m.def(
      "extract",
      [](const py::handle& volume, std::vector<double> values, std::array<double, 9> matrix,
         std::array<double, 3> offset, int winding, std::array<int, 3> sample_rate,
         bool normals, bool gradients, bool scalars, int threads, std::string backend,
         py::object progress, std::uint64_t memory_limit) {
        const array_volume v = read_array(volume);
        request r;
        r.values = std::move(values);
        r.matrix = matrix;
        r.offset = offset;
        r.winding = winding >= 0 ? 1 : -1;
        r.sample_rate = sample_rate;
        r.normals = normals;
        r.gradients = gradients;
        r.scalars = scalars;
        r.threads = threads;
        r.backend = std::move(backend);
        r.progress = std::move(progress);
        r.memory_limit = memory_limit;
        return extract(v, r);
      },
      py::arg("volume"), py::arg("values"), py::arg("matrix"), py::arg("offset"),
      py::arg("winding"), py::arg("sample_rate"), py::arg("normals"),
      py::arg("gradients"), py::arg("scalars"), py::arg("threads"), py::arg("backend"),
      py::arg("progress"), py::arg("memory_limit"),
      "One contouring call on an array read in place; see fleet.contour. World = matrix (3x3, "
      "row-major) @ (array index, axis 0 first) + offset. winding: +1 right-hand normals towards "
      "decreasing values in the world, -1 towards increasing ones.");
  m.def(
      "label_surfaces",
      [](const py::handle& volume, std::string select, std::vector<double> labels,
         std::array<double, 2> range, double background, std::array<double, 9> matrix,
         std::array<double, 3> offset, bool normals, bool gradients, bool scalars, bool shared,
         int threads, std::string backend, py::object progress, std::uint64_t memory_limit) {
        const array_volume v = read_array(volume);
        label_request r;
        r.shared = shared;
        r.select = std::move(select);
        r.labels = std::move(labels);
        r.range = range;
        r.background = background;
        r.matrix = matrix;
        r.offset = offset;
        r.normals = normals;
        r.gradients = gradients;
        r.scalars = scalars;
        r.call = {threads, std::move(backend), std::move(progress)};
        r.memory_limit = memory_limit;
        return label_surfaces(v, r);
      },
      py::arg("volume"), py::arg("select"), py::arg("labels"), py::arg("range"),
      py::arg("background"), py::arg("matrix"), py::arg("offset"), py::arg("normals"),
      py::arg("gradients"), py::arg("scalars"), py::arg("shared"), py::arg("threads"),
      py::arg("backend"), py::arg("progress"), py::arg("memory_limit"),
      "Every requested label's surface of a label map read in place; see fleet.label_surfaces.");
  m.def(
      "cut_plane",
      [](const py::handle& volume, std::array<double, 3> point, std::array<double, 3> normal,
         std::array<double, 9> matrix, std::array<double, 3> offset,
         std::array<int, 3> sample_rate, bool normals, bool scalars, int threads,
         std::string backend, py::object progress, std::uint64_t memory_limit) {
        const array_volume v = read_array(volume);
        cut_request r;
        r.point = point;
        r.normal = normal;
        r.matrix = matrix;
        r.offset = offset;
        r.sample_rate = sample_rate;
        r.normals = normals;
        r.scalars = scalars;
        r.call = {threads, std::move(backend), std::move(progress)};
        r.memory_limit = memory_limit;
        return cut_plane(v, r);
      },
      py::arg("volume"), py::arg("point"), py::arg("normal"), py::arg("matrix"),
      py::arg("offset"), py::arg("sample_rate"), py::arg("normals"), py::arg("scalars"),
      py::arg("threads"), py::arg("backend"), py::arg("progress"), py::arg("memory_limit"),
      "The triangles where a plane cuts an array's cells; see fleet.cut_plane.");
  m.def(
      "pick",
      [](const py::handle& volume, double value, std::array<double, 3> origin,
         std::array<double, 3> direction, double max_distance, std::array<double, 9> matrix,
         std::array<double, 3> offset) {
        const array_volume v = read_array(volume);
        return pick(v, value, origin, direction, max_distance, matrix, offset);
      },
      py::arg("volume"), py::arg("value"), py::arg("origin"), py::arg("direction"),
      py::arg("max_distance"), py::arg("matrix"), py::arg("offset"),
      "The first hit of a ray on the iso-surface; see fleet.pick.");
  m.def(
      "pick_label",
      [](const py::handle& volume, std::string select, std::vector<double> labels,
         std::array<double, 2> range, double background, std::array<double, 3> origin,
         std::array<double, 3> direction, double max_distance, std::array<double, 9> matrix,
         std::array<double, 3> offset) {
        const array_volume v = read_array(volume);
        label_request r;
        r.select = std::move(select);
        r.labels = std::move(labels);
        r.range = range;
        r.background = background;
        r.matrix = matrix;
        r.offset = offset;
        return pick_label(v, r, origin, direction, max_distance);
      },
      py::arg("volume"), py::arg("select"), py::arg("labels"), py::arg("range"),
      py::arg("background"), py::arg("origin"), py::arg("direction"), py::arg("max_distance"),
      py::arg("matrix"), py::arg("offset"),
      "The first hit of a ray on a label map's surfaces; see fleet.pick_label.");
  m.def(
      "finite_range",
      [](const py::handle& volume) {
        const array_volume v = read_array(volume);
        return finite_range(v);
      },
      py::arg("volume"), "(min, max) of the finite samples, in parallel; (nan, nan) if none.");
  m.def("release_memory", &release_memory,
        "Frees the scratch memory kept between calls and Fleet's cache of freed mesh buffers.");
  m.def(
      "backends",
      [] {
        std::vector<std::string> names;
        for (auto b : fleet::smp::available_backends()) names.emplace_back(fleet::smp::backend_name(b));
        return names;
      },
      "The SMP backends compiled in, sequential first.");
  m.def("instruction_set", &fleet::instruction_set_name,
        "The instruction set the core's passes run with on this machine.");
}
