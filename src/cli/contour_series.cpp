// fleet contour on a series: one mesh per step and a ParaView collection (.pvd) that plays them
// as a time series. A reader thread reads the steps in order, at most two ahead of the one being
// contoured, so reading overlaps contouring and writing and memory stays at a few steps; with one
// contour value each step after the first is extracted from the rows that changed since the step
// before (fleet/changed_rows.h: the same mesh, bitwise); a failure anywhere removes every file
// the run wrote.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "fleet/changed_rows.h"
#include "fleet/flying_edges.h"
#include "fleet/smp.h"
#include "input_options.h"
#include "io/mesh_writer.h"
#include "io/series.h"
#include "options.h"
#include "series_commands.h"

namespace fleet::cli {
namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

/// Samples along an axis of @p n at every @p k-th (strided_view's count).
std::int64_t strided_dims_ok(std::int64_t n, int k) { return (n - 1) / k + 1; }

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

/// Reads the steps of a series in order on its own thread, into a queue of at most @p depth
/// steps; the consumer takes them in order. A read error is handed over in the step's place.
class step_reader {
public:
  step_reader(const io::series& s, std::size_t depth) : s_(s), depth_(depth) {
    thread_ = std::thread([this] { run(); });
  }
  ~step_reader() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  /// The next step's volume; rethrows its read error.
  io::volume next() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [this] { return !queue_.empty(); });
    item it = std::move(queue_.front());
    queue_.pop_front();
    cv_.notify_all();
    if (it.failure) std::rethrow_exception(it.failure);
    return std::move(it.v);
  }
  double read_seconds() const {
    std::lock_guard lock(mutex_);
    return read_s_;
  }

private:
  struct item {
    io::volume v;
    std::exception_ptr failure;
  };
  void run() {
    // One thread: the extraction of the step before has the others.
    smp::scoped_backend alone(smp::backend::sequential, 1);
    for (std::int64_t t = 0; t < s_.steps(); ++t) {
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [this] { return stop_ || queue_.size() < depth_; });
        if (stop_) return;
      }
      item it;
      const auto t0 = clock_type::now();
      try {
        it.v = io::read_step(s_, t);
      } catch (...) {
        it.failure = std::current_exception();
      }
      std::lock_guard lock(mutex_);
      read_s_ += seconds_since(t0);
      const bool failed = bool(it.failure);
      queue_.push_back(std::move(it));
      cv_.notify_all();
      if (failed) return;  // nothing after a failed step is read
    }
  }

  const io::series& s_;
  std::size_t depth_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<item> queue_;
  bool stop_ = false;
  double read_s_ = 0;
  std::thread thread_;
};

/// The name of step @p t's mesh: OUT_0000.vtp beside OUT.pvd.
std::string step_file(const std::string& stem, std::int64_t t) {
  char num[32];
  std::snprintf(num, sizeof num, "_%04lld.vtp", static_cast<long long>(t));
  return stem + num;
}

/// The collection ParaView opens as a time series: one DataSet per step, with its time.
std::string pvd_text(const std::vector<std::string>& files, const std::vector<double>& times) {
  std::string s =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (std::size_t n = 0; n < files.size(); ++n) {
    std::string name;
    for (char c : fs::path(files[n]).filename().string()) {
      if (c == '&') name += "&amp;";
      else if (c == '"') name += "&quot;";
      else if (c == '<') name += "&lt;";
      else name += c;
    }
    char t[64];
    std::snprintf(t, sizeof t, "%.17g", times[n]);
    s += "    <DataSet timestep=\"" + std::string(t) + "\" group=\"\" part=\"0\" file=\"" + name +
         "\"/>\n";
  }
  s += "  </Collection>\n</VTKFile>\n";
  return s;
}

}  // namespace

int run_contour_series(const series_contour_args& a) {
  if (a.values.empty()) throw usage_error("no iso value (-v VALUE)");
  if (a.output.empty()) throw usage_error("no output file (-o OUT.pvd)");
  if (a.output.size() < 5 || a.output.compare(a.output.size() - 4, 4, ".pvd") != 0)
    throw usage_error("a series writes a ParaView collection: -o OUT.pvd (one OUT_NNNN.vtp per step)");
  {
    const fs::path p(a.output);
    const auto dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw error("output folder '" + dir.string() + "' does not exist");
  }
  std::optional<smp::scoped_backend> scope;
  if (!a.backend.empty() || a.threads > 0)
    scope.emplace(a.backend.empty() ? smp::current_backend() : smp::parse_backend(a.backend),
                  a.threads);
  prepare_first_extraction();  // threads and memory made ready while the first step is read
  const auto t_start = clock_type::now();
  const io::series s = io::open_series(a.input, a.read);
  if (a.component >= s.layout.components)
    throw error("--component " + std::to_string(a.component) + " is out of range: '" + a.input +
                "' has " + std::to_string(s.layout.components) + " component(s)");
  for (int ax = 0; ax < 3; ++ax)
    if (strided_dims_ok(s.layout.dims[ax], a.sample_rate) < 2)
      throw error("the steps of '" + a.input + "' are " + std::to_string(s.layout.dims[0]) + "x" +
                  std::to_string(s.layout.dims[1]) + "x" + std::to_string(s.layout.dims[2]) +
                  (a.sample_rate > 1 ? " (with --sample-rate " + std::to_string(a.sample_rate) + ")"
                                     : std::string()) +
                  ": a series is contoured in 3D, at least 2 samples per axis");
  const std::string stem = a.output.substr(0, a.output.size() - 4);
  const bool bar = !a.quiet && ::isatty(STDERR_FILENO);

  contour_options opt;
  opt.values = a.values;
  opt.compute_normals = a.normals;
  opt.compute_gradients = a.gradients;
  opt.compute_scalars = a.scalars;
  io::mesh_write_options wopt;
  if (!s.array_name.empty()) wopt.scalars_name = s.array_name;

  std::vector<std::string> written;
  std::int64_t cells = 0, points = 0;
  double contour_s = 0, write_s = 0, read_s = 0;
  try {
    io::keep_step_memory_warm();
    step_reader reader(s, 2);
    // Two meshes in turn, each reused (every step's output fits in the memory of the largest so
    // far): the step before's, which the changed rows are taken from, and this step's.
    triangle_mesh meshes[2];
    contour_workspace ws;
    io::volume before;  // the step before's samples, for its changed rows
    volume_view before_view{};
    std::vector<std::uint8_t> changed;
    for (std::int64_t t = 0; t < s.steps(); ++t) {
      io::volume vol = reader.next();
      volume_view v = vol.view;
      v.component = a.component;
      v = strided_view(v, a.sample_rate);
      triangle_mesh& mesh = meshes[t % 2];
      auto t0 = clock_type::now();
      contour_stats st;
      if (t > 0 && opt.values.size() == 1) {
        changed.resize(std::size_t(v.dims[1] * v.dims[2]));
        find_changed_rows(before_view, v, changed.data());
        st = flying_edges_3d_changed_rows(v, opt, changed.data(), meshes[(t + 1) % 2], mesh, ws);
      } else {
        st = flying_edges_3d(v, opt, mesh, &ws);
      }
      contour_s += seconds_since(t0);
      before = std::move(vol);  // a move keeps the samples where v points
      before_view = v;
      cells += st.cells;
      points += st.points;
      t0 = clock_type::now();
      const std::string name = step_file(stem, t);
      io::write_mesh(name, mesh, io::mesh_format::vtp, wopt);
      written.push_back(name);
      write_s += seconds_since(t0);
      if (bar) {
        const int done = int((t + 1) * 30 / s.steps());
        std::fprintf(stderr, "\rstep %lld/%lld [%s%s]", static_cast<long long>(t + 1),
                     static_cast<long long>(s.steps()), std::string(std::size_t(done), '#').c_str(),
                     std::string(std::size_t(30 - done), '.').c_str());
        std::fflush(stderr);
      }
      if (a.verbose)
        std::fprintf(stderr,
                     "fleet contour: step %lld (time %g): %lld triangles, contour %.2f ms (%lld rows of "
                     "cells reused from the step before)\n",
                     static_cast<long long>(t), s.times[std::size_t(t)],
                     static_cast<long long>(st.cells), st.seconds_total * 1e3,
                     static_cast<long long>(st.rows_reused));
    }
    read_s = reader.read_seconds();
    // The collection last, under a temporary name: it exists only once every step does.
    const std::string tmp = a.output + ".tmp" + std::to_string(::getpid());
    {
      std::ofstream f(tmp, std::ios::binary);
      f << pvd_text(written, s.times);
      f.close();
      if (!f) {
        fs::remove(tmp);
        throw error("cannot write '" + a.output + "'");
      }
    }
    fs::rename(tmp, a.output);
  } catch (...) {
    if (bar) std::fputs("\r\033[K", stderr);
    for (const auto& w : written) {
      std::error_code ec;
      fs::remove(w, ec);
    }
    throw;
  }
  if (bar) std::fputs("\r\033[K", stderr);
  const double wall = seconds_since(t_start);
  if (a.verbose)
    std::fprintf(stderr,
                 "fleet contour: %lld steps in %.2f s: read %.2f s (on the reader thread), contour "
                 "%.2f s, write %.2f s; backend %s, %d thread(s)\n",
                 static_cast<long long>(s.steps()), wall, read_s, contour_s, write_s,
                 smp::backend_name(smp::current_backend()), smp::max_threads());
  if (!a.quiet)
    std::printf("fleet contour: %s %lld steps of %lldx%lldx%lld %s -> %lld triangles, %lld points "
                "in all, wrote %s and %zu .vtp files\n",
                a.input.c_str(), static_cast<long long>(s.steps()),
                static_cast<long long>(s.layout.dims[0]), static_cast<long long>(s.layout.dims[1]),
                static_cast<long long>(s.layout.dims[2]), scalar_type_name(s.layout.type),
                static_cast<long long>(cells), static_cast<long long>(points), a.output.c_str(),
                written.size());
  return 0;
}

}  // namespace fleet::cli
