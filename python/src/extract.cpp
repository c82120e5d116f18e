#include "extract.h"

#include <Python.h>
#include <pythread.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <optional>
#include <utility>

#include "fleet/flying_edges_2d.h"
#include "fleet/interactive.h"
#include "fleet/smp.h"

namespace fleet::python {

namespace {

template <class F>
decltype(auto) visit_type(scalar_type t, F&& f) {
  switch (t) {
    case scalar_type::int8: return f(std::int8_t{});
    case scalar_type::uint8: return f(std::uint8_t{});
    case scalar_type::int16: return f(std::int16_t{});
    case scalar_type::uint16: return f(std::uint16_t{});
    case scalar_type::int32: return f(std::int32_t{});
    case scalar_type::uint32: return f(std::uint32_t{});
    case scalar_type::int64: return f(std::int64_t{});
    case scalar_type::uint64: return f(std::uint64_t{});
    case scalar_type::float32: return f(float{});
    case scalar_type::float64: return f(double{});
  }
  throw error("fleet: unknown scalar type");
}

scalar_type scalar_type_of_dtype(const py::dtype& dt) {
  const char kind = dt.kind();
  const auto size = dt.itemsize();
  const std::string name = dt.attr("name").cast<std::string>();
  if (!dt.attr("isnative").cast<bool>())
    throw py::type_error("fleet: dtype " + name +
                         " is not in this machine's byte order; use volume.astype(volume.dtype."
                         "newbyteorder('='))");
  // A bool is one byte holding 0 or 1: read in place as uint8.
  if (kind == 'b' && size == 1) return scalar_type::uint8;
  if (kind == 'i' || kind == 'u') {
    const bool u = kind == 'u';
    switch (size) {
      case 1: return u ? scalar_type::uint8 : scalar_type::int8;
      case 2: return u ? scalar_type::uint16 : scalar_type::int16;
      case 4: return u ? scalar_type::uint32 : scalar_type::int32;
      case 8: return u ? scalar_type::uint64 : scalar_type::int64;
      default: break;
    }
  }
  if (kind == 'f' && size == 4) return scalar_type::float32;
  if (kind == 'f' && size == 8) return scalar_type::float64;
  throw py::type_error("fleet: dtype " + name +
                       " is not supported (int8 ... uint64, float32, float64 and bool are); "
                       "convert with volume.astype(numpy.float32)");
}

double determinant(const std::array<double, 9>& m) {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
         m[2] * (m[3] * m[7] - m[4] * m[6]);
}

int permutation_sign(const std::array<int, 3>& p) {
  int inversions = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) inversions += p[a] > p[b];
  return inversions % 2 ? -1 : 1;
}

/// Reverses the winding of @p n triangles in place, in parallel.
template <class Id>
void swap_last_two(Id* tris, std::int64_t n) {
  smp::parallel_for(0, n, 1 << 16, [tris](std::int64_t b, std::int64_t e) {
    for (std::int64_t t = b; t < e; ++t) std::swap(tris[3 * t + 1], tris[3 * t + 2]);
  });
}

// --- Ctrl-C ---------------------------------------------------------------------------------
// While the core runs, the GIL is released and Python's own SIGINT handler only trips a flag
// that nobody reads until the call returns. A C handler chained in front of it also sets the
// core's cancel flag, which every task reads between slices of work: the call stops within a
// slice, and PyErr_CheckSignals() then raises the KeyboardInterrupt Python's handler recorded.
std::atomic<std::atomic<bool>*> g_sigint_flag{nullptr};
PyOS_sighandler_t g_previous_handler = nullptr;
unsigned long g_main_thread = 0;

extern "C" void on_sigint(int sig) {
  if (std::atomic<bool>* flag = g_sigint_flag.load()) flag->store(true, std::memory_order_relaxed);
  if (g_previous_handler) g_previous_handler(sig);
}

/// Chains on_sigint in front of Python's handler for its lifetime; only on the main thread
/// (where Python handles signals) and only when Python has a handler installed.
class sigint_hook {
public:
  explicit sigint_hook(std::atomic<bool>& flag) {
    if (g_main_thread == 0 || PyThread_get_thread_ident() != g_main_thread) return;
    PyOS_sighandler_t prev = PyOS_getsig(SIGINT);
    if (prev == SIG_DFL || prev == SIG_IGN || prev == SIG_ERR || prev == on_sigint) return;
    g_previous_handler = prev;
    g_sigint_flag.store(&flag);
    PyOS_setsig(SIGINT, on_sigint);
    installed_ = true;
  }
  ~sigint_hook() {
    if (!installed_) return;
    PyOS_setsig(SIGINT, g_previous_handler);
    g_sigint_flag.store(nullptr);
  }
  sigint_hook(const sigint_hook&) = delete;
  sigint_hook& operator=(const sigint_hook&) = delete;

private:
  bool installed_ = false;
};

// --- scratch memory kept between calls ----------------------------------------------------------
std::mutex g_pool_mutex;
std::vector<std::unique_ptr<contour_workspace>> g_pool;

/// A workspace from the pool (or a new one), back to the pool at the end of the call: a second
/// call on a volume of the same size faults no scratch page in. One per concurrent call.
class pooled_workspace {
public:
  pooled_workspace() {
    std::lock_guard<std::mutex> lock(g_pool_mutex);
    if (!g_pool.empty()) {
      ws_ = std::move(g_pool.back());
      g_pool.pop_back();
    }
    if (!ws_) ws_ = std::make_unique<contour_workspace>();
  }
  ~pooled_workspace() {
    std::lock_guard<std::mutex> lock(g_pool_mutex);
    if (g_pool.size() < 4) g_pool.push_back(std::move(ws_));
  }
  pooled_workspace(const pooled_workspace&) = delete;
  pooled_workspace& operator=(const pooled_workspace&) = delete;
  contour_workspace* get() { return ws_.get(); }

private:
  std::unique_ptr<contour_workspace> ws_;
};

/// An array of @p shape over @p data, owned by @p owner (no copy); a fresh empty one for no data.
template <class T>
py::array view_of(T* data, std::int64_t rows, std::int64_t cols, const py::capsule& owner) {
  std::vector<py::ssize_t> shape{py::ssize_t(rows)};
  if (cols > 0) shape.push_back(py::ssize_t(cols));
  if (rows == 0 || data == nullptr) return py::array_t<T>(shape);
  return py::array_t<T>(shape, data, owner);
}

py::array scalars_of(const triangle_mesh& m, const py::dtype& dt, const py::capsule& owner) {
  const auto n = py::ssize_t(m.point_count());
  if (n == 0) return py::array(dt, std::vector<py::ssize_t>{0});
  // Same itemsize as the input: a bool input's uint8 scalars come back as bool.
  return py::array(dt, std::vector<py::ssize_t>{n}, m.scalars.data(), owner);
}

}  // namespace

void set_main_thread(unsigned long ident) { g_main_thread = ident; }

array_volume read_array(const py::handle& obj) {
  array_volume out;
  out.array = py::array::ensure(obj);
  if (!out.array) {
    PyErr_Clear();
    throw py::type_error("fleet: the volume must be a numpy array (or support the buffer "
                         "protocol), not " +
                         py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
  }
  const py::array& a = out.array;
  const scalar_type type = scalar_type_of_dtype(a.dtype());
  if (a.ndim() != 3 && a.ndim() != 2)
    throw py::value_error("fleet: the volume must be a 3D array (or a 2D image), not " +
                          std::to_string(a.ndim()) + "D");
  const auto item = a.itemsize();
  std::array<std::int64_t, 3> n{1, 1, 1}, inc{0, 0, 0};
  for (int d = 0; d < a.ndim(); ++d) {
    n[d] = a.shape(d);
    const auto s = a.strides(d);
    if (s % item != 0)
      throw py::value_error("fleet: the stride of axis " + std::to_string(d) + " (" +
                            std::to_string(s) + " bytes) is not a multiple of the item size (" +
                            std::to_string(item) + " bytes); copy the array first "
                            "(numpy.ascontiguousarray)");
    inc[d] = s / item;
  }
  // A 2D image is a volume one sample thick along its third axis (whose stride is never read).
  if (a.ndim() == 2) inc[2] = 1;
  // Fleet's x, y, z: the array's axes by increasing stride (the last one first on ties; axes of
  // one sample last), so that rows are read along memory: C order gives (2, 1, 0).
  std::array<int, 3> order{2, 1, 0};
  auto key = [&](int d) { return n[d] > 1 ? std::llabs(inc[d]) : std::numeric_limits<std::int64_t>::max(); };
  std::stable_sort(order.begin(), order.end(), [&](int p, int q) { return key(p) < key(q); });
  out.perm = order;

  volume_view& v = out.view;
  v.data = a.data();
  v.type = type;
  for (int f = 0; f < 3; ++f) {
    v.dims[f] = n[out.perm[f]];
    v.increments[f] = n[out.perm[f]] > 1 ? inc[out.perm[f]] : 1;
  }
  // Broadcast: more than one sample, all at one address. (An empty or one-sample array is not:
  // the core refuses it, as it has no cells.)
  out.constant = v.sample_count() > 1;
  for (int f = 0; f < 3; ++f)
    if (v.dims[f] > 1 && v.increments[f] != 0) out.constant = false;
  if (out.constant) v.increments = {1, 1, 1};  // never read beyond the first sample
  return out;
}

void refuse_broadcast(const array_volume& v, const char* what) {
  if (v.constant)
    throw py::value_error(std::string("fleet: ") + what +
                          ": the array is one value broadcast (every stride is 0); give "
                          "numpy.ascontiguousarray(volume)");
}

std::array<double, 2> finite_range(const array_volume& av) {
  const volume_view v = av.view;
  if (v.sample_count() == 0) return {NAN, NAN};
  py::gil_scoped_release nogil;
  using range = std::array<double, 2>;
  const range empty{std::numeric_limits<double>::infinity(),
                    -std::numeric_limits<double>::infinity()};
  const std::int64_t rows = av.constant ? 1 : v.dims[1] * v.dims[2];
  const std::int64_t nx = av.constant ? 1 : v.dims[0];
  const range r = visit_type(v.type, [&](auto tag) {
    using T = decltype(tag);
    const T* base = static_cast<const T*>(v.data);
    return smp::parallel_reduce(
        std::int64_t(0), rows, std::max<std::int64_t>(1, 65536 / nx), empty,
        [&](std::int64_t b, std::int64_t e, range acc) {
          for (std::int64_t row = b; row < e; ++row) {
            const std::int64_t j = row % v.dims[1], k = row / v.dims[1];
            const T* p = base + j * v.increments[1] + k * v.increments[2];
            T lo = std::numeric_limits<T>::max(), hi = std::numeric_limits<T>::lowest();
            bool any = false;
            for (std::int64_t i = 0; i < nx; ++i) {
              const T s = p[i * v.increments[0]];
              if constexpr (std::is_floating_point_v<T>) {
                if (!std::isfinite(s)) continue;
              }
              lo = s < lo ? s : lo;
              hi = s > hi ? s : hi;
              any = true;
            }
            if (any) {
              acc[0] = std::min(acc[0], double(lo));
              acc[1] = std::max(acc[1], double(hi));
            }
          }
          return acc;
        },
        [](range a, range b) { return range{std::min(a[0], b[0]), std::max(a[1], b[1])}; });
  });
  if (r[0] > r[1]) return {NAN, NAN};
  return r;
}

volume_view placed_view(const array_volume& av, const std::array<double, 9>& matrix,
                        const std::array<double, 3>& offset) {
  // Placement: world = M * (array index) + offset, and array axis perm[f] is Fleet's axis f, so
  // Fleet's direction * spacing is M's columns in Fleet's axis order.
  volume_view v = av.view;
  for (int f = 0; f < 3; ++f) {
    const int a = av.perm[f];
    double len = 0;
    for (int row = 0; row < 3; ++row) len += matrix[3 * row + a] * matrix[3 * row + a];
    len = std::sqrt(len);
    if (!(len > 0) || !std::isfinite(len))
      throw py::value_error("fleet: the spacing along array axis " + std::to_string(a) +
                            " is zero or not finite");
    v.spacing[f] = len;
    for (int row = 0; row < 3; ++row) v.direction[3 * row + f] = matrix[3 * row + a] / len;
  }
  v.origin = offset;
  return v;
}

bool mirrored(const array_volume& av, const std::array<double, 9>& matrix) {
  return determinant(matrix) * permutation_sign(av.perm) < 0;
}

void reverse_winding(triangle_mesh& m) {
  if (m.layout.vertices_per_cell != 3) return;
  if (m.use_64bit_ids) swap_last_two(m.cells64.data(), m.cell_count());
  else swap_last_two(m.cells.data(), m.cell_count());
}

void run_core_call(const call_settings& s, const core_body& body) {
  std::atomic<bool> cancel{false};
  std::optional<py::error_already_set> progress_error;
  std::function<bool(double)> progress;
  if (!s.progress.is_none()) {
    progress = [&](double fraction) {
      py::gil_scoped_acquire gil;
      try {
        py::object answer = s.progress(fraction);
        if (answer.ptr() == Py_False) return false;
      } catch (py::error_already_set& e) {
        progress_error.emplace(std::move(e));
        return false;
      }
      return true;
    };
  }
  sigint_hook hook(cancel);
  try {
    py::gil_scoped_release nogil;
    std::optional<smp::scoped_backend> scope;
    if (!s.backend.empty()) scope.emplace(std::string_view(s.backend), s.threads);
    else if (s.threads > 0) scope.emplace(smp::current_backend(), s.threads);
    body(progress, &cancel);
  } catch (const cancelled&) {
    if (progress_error) throw std::move(*progress_error);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    throw;  // progress returned False, or a Python SIGINT handler that did not raise
  }
}

py::dict stats_dict(const contour_stats& stats) {
  py::dict s;
  s["points"] = stats.points;
  s["cells"] = stats.cells;
  s["seconds_classify"] = stats.seconds_classify;
  s["seconds_count"] = stats.seconds_count;
  s["seconds_allocate"] = stats.seconds_allocate;
  s["seconds_generate"] = stats.seconds_generate;
  s["seconds_total"] = stats.seconds_total;
  return s;
}

py::dict mesh_dict(std::unique_ptr<triangle_mesh> mesh, const py::dtype& scalars_dtype,
                   const contour_stats& stats) {
  const mesh_layout& l = mesh->layout;
  const std::int64_t np = l.points, nc = l.cells;
  const int vpc = l.vertices_per_cell;
  triangle_mesh* m = mesh.release();
  py::capsule owner(m, [](void* p) { delete static_cast<triangle_mesh*>(p); });
  py::dict out;
  out["points"] = view_of(m->points.data(), np, 3, owner);
  out["cells"] = m->use_64bit_ids ? view_of(m->cells64.data(), nc, vpc, owner)
                                  : view_of(m->cells.data(), nc, vpc, owner);
  out["vertices_per_cell"] = vpc;
  out["normals"] = l.normals ? py::object(view_of(m->normals.data(), np, 3, owner)) : py::none();
  out["gradients"] =
      l.gradients ? py::object(view_of(m->gradients.data(), np, 3, owner)) : py::none();
  out["scalars"] = l.scalars ? py::object(scalars_of(*m, scalars_dtype, owner)) : py::none();
  out["stats"] = stats_dict(stats);
  return out;
}

py::dict extract(const array_volume& av, const request& r) {
  volume_view v = placed_view(av, r.matrix, r.offset);
  sample_rate rate{};
  for (int f = 0; f < 3; ++f) rate[f] = r.sample_rate[av.perm[f]];
  if (rate != sample_rate{1, 1, 1}) v = strided_view(v, rate);
  const bool image = image_normal_axis(v) >= 0;
  // The core winds triangles towards decreasing values in its index space, which the axis
  // permutation and the placement may mirror in the world: then the core writes each
  // triangle's last two vertices swapped. (Reading the volume mirrored instead would cost
  // nothing, but the mirrored cases would then be triangulated unlike VTK's.)
  const bool flip = !image && (mirrored(av, r.matrix) ? -1 : 1) != r.winding;
  auto mesh = std::make_unique<triangle_mesh>();
  contour_stats stats;
  if (!av.constant) {
    run_core_call({r.threads, r.backend, r.progress},
                  [&](const std::function<bool(double)>& progress, const std::atomic<bool>* cancel) {
                    pooled_workspace ws;
                    if (image) {
                      contour_2d_options o;
                      o.values = r.values;
                      o.compute_scalars = r.scalars;
                      o.progress = progress;
                      o.memory_limit = r.memory_limit;
                      stats = flying_edges_2d(v, o, *mesh, ws.get());
                    } else {
                      contour_options o;
                      o.values = r.values;
                      o.compute_normals = r.normals;
                      o.compute_gradients = r.gradients;
                      o.compute_scalars = r.scalars;
                      o.progress = progress;
                      o.cancel = cancel;
                      o.memory_limit = r.memory_limit;
                      o.reverse_winding = flip;
                      stats = flying_edges_3d(v, o, *mesh, ws.get());
                    }
                  });
  } else {
    // One value everywhere: every sample on the same side of any level, no surface. The checks
    // the core would make still apply.
    for (double value : r.values)
      if (!std::isfinite(value)) throw py::value_error("fleet: contour values must be finite");
    if (r.values.empty()) throw py::value_error("fleet: no contour values");
    mesh->layout.vertices_per_cell = image ? 2 : 3;
  }
  return mesh_dict(std::move(mesh), av.array.dtype(), stats);
}

void release_memory() {
  {
    std::lock_guard<std::mutex> lock(g_pool_mutex);
    g_pool.clear();
  }
  detail::trim_block_cache();
}

}  // namespace fleet::python
