// Flying Edges 2D and 3D cores alone, per pass (Google Benchmark). Each run reports the wall time
// of the whole call and, as counters, the time of each pass (classify, count, generate) from
// fleet::contour_stats, with samples and bytes of input processed per second.
//
//   bench_flying_edges --benchmark_filter='field:gyroid' --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <tuple>

#include "fleet/data_gen.h"
#include "fleet/flying_edges.h"
#include "fleet/flying_edges_2d.h"
#include "fleet/smp.h"

namespace {

const fleet::data_gen::field_kind kFields[] = {
    fleet::data_gen::field_kind::sphere, fleet::data_gen::field_kind::gyroid,
    fleet::data_gen::field_kind::wavelet, fleet::data_gen::field_kind::tangle};

/// Volumes are generated once per (field, size) and kept for the whole run.
/// (An image, n x n x 1, when @p image.)
const fleet::data_gen::volume& volume_for(int field, int n, double* iso, bool image = false) {
  static std::map<std::tuple<int, int, bool>,
                  std::pair<std::unique_ptr<fleet::data_gen::volume>, double>>
      cache;
  auto& slot = cache[{field, n, image}];
  if (!slot.first) {
    fleet::data_gen::field_params p;
    p.kind = kFields[field];
    p.dims = {n, n, image ? 1 : n};
    p.periods = image ? 32 : 8;
    slot.first = std::make_unique<fleet::data_gen::volume>(fleet::data_gen::make_field(p));
    slot.second = fleet::data_gen::suggested_iso_value(p);
  }
  *iso = slot.second;
  return *slot.first;
}

void BM_FlyingEdges3D(benchmark::State& state) {
  const int field = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const bool normals = state.range(3) != 0;
  double iso = 0;
  const fleet::data_gen::volume& vol = volume_for(field, n, &iso);
  fleet::smp::scoped_backend scope(fleet::smp::Backend::tbb, threads);
  fleet::contour_options opt;
  opt.values = {iso};
  opt.compute_normals = normals;
  opt.compute_scalars = false;
  fleet::triangle_mesh mesh;
  fleet::contour_workspace ws;
  fleet::flying_edges_3d(vol.view(), opt, mesh, &ws);  // warm: buffers faulted in
  double classify = 0, count = 0, generate = 0;
  for (auto _ : state) {
    const fleet::contour_stats st = fleet::flying_edges_3d(vol.view(), opt, mesh, &ws);
    classify += st.seconds_classify;
    count += st.seconds_count;
    generate += st.seconds_generate;
  }
  const double iters = static_cast<double>(state.iterations());
  state.counters["classify_ms"] = classify / iters * 1e3;
  state.counters["count_ms"] = count / iters * 1e3;
  state.counters["generate_ms"] = generate / iters * 1e3;
  state.counters["triangles"] = static_cast<double>(mesh.cell_count());
  state.SetItemsProcessed(state.iterations() * std::int64_t(n) * n * n);
  state.SetBytesProcessed(state.iterations() * std::int64_t(vol.size_bytes()));
  state.SetLabel(fleet::data_gen::field_kind_name(kFields[field]));
}

BENCHMARK(BM_FlyingEdges3D)
    ->ArgNames({"field", "size", "threads", "normals"})
    ->ArgsProduct({{0, 1, 2, 3}, {256}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FlyingEdges2D(benchmark::State& state) {
  const int field = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  double iso = 0;
  const fleet::data_gen::volume& img = volume_for(field, n, &iso, true);
  fleet::smp::scoped_backend scope(fleet::smp::Backend::tbb, threads);
  fleet::contour_2d_options opt;
  opt.values = {iso};
  fleet::triangle_mesh lines;
  fleet::contour_workspace ws;
  fleet::flying_edges_2d(img.view(), opt, lines, &ws);
  double classify = 0, count = 0, generate = 0;
  for (auto _ : state) {
    const fleet::contour_stats st = fleet::flying_edges_2d(img.view(), opt, lines, &ws);
    classify += st.seconds_classify;
    count += st.seconds_count;
    generate += st.seconds_generate;
  }
  const double iters = static_cast<double>(state.iterations());
  state.counters["classify_ms"] = classify / iters * 1e3;
  state.counters["count_ms"] = count / iters * 1e3;
  state.counters["generate_ms"] = generate / iters * 1e3;
  state.counters["segments"] = static_cast<double>(lines.cell_count());
  state.SetItemsProcessed(state.iterations() * std::int64_t(n) * n);
  state.SetBytesProcessed(state.iterations() * std::int64_t(img.size_bytes()));
  state.SetLabel(fleet::data_gen::field_kind_name(kFields[field]));
}

BENCHMARK(BM_FlyingEdges2D)
    ->ArgNames({"field", "size", "threads"})
    ->ArgsProduct({{0, 1, 2, 3}, {4096}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
