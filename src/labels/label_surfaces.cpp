// label_surfaces: the public entry point and the driver. Checks the input, picks the labels,
// then runs the four passes (label_pass*.h) on the volume's scalar type.
#include "fleet/label_surfaces.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "core/memory_limit.h"
#include "core/point_arrays.h"
#include "core/scalar_dispatch.h"
#include "fleet/smp.h"
#include "labels/label_context.h"
#include "labels/label_pass1_classify.h"
#include "labels/label_pass2_count.h"
#include "labels/label_pass3_prefix.h"
#include "labels/label_pass4_generate.h"
#include "labels/label_pass_2d.h"
#include "labels/label_selection_check.h"
#include "labels/label_shared.h"
#include "flying_edges/image_plane.h"
#include "fleet/flying_edges_2d.h"

namespace fleet {

struct label_workspace::impl {
  buffer<detail::label_row_changes> changes;
  std::vector<std::vector<std::int32_t>> change_lists;  // per pass-1 chunk
  buffer<detail::label_row_span> row_entries;
  detail::pass2_list_pool<detail::label_row_entry, detail::label_cell_item> pass2;
  buffer<detail::label_row_items> row_items;
  buffer<detail::shared_row> shared_rows;  // the shared-boundary form's per-row counts
};

label_workspace::label_workspace() : impl_(std::make_unique<impl>()) {}
label_workspace::~label_workspace() = default;
label_workspace::label_workspace(label_workspace&&) noexcept = default;
label_workspace& label_workspace::operator=(label_workspace&&) noexcept = default;
void label_workspace::release() noexcept {
  impl_->changes.release();
  std::vector<std::vector<std::int32_t>>().swap(impl_->change_lists);
  impl_->row_entries.release();
  impl_->pass2.release();
  impl_->row_items.release();
  impl_->shared_rows.release();
}
std::size_t label_workspace::bytes() const noexcept {
  std::size_t lists = 0;
  for (const auto& l : impl_->change_lists) lists += l.capacity() * sizeof(std::int32_t);
  lists += impl_->pass2.bytes();
  return lists + impl_->changes.capacity() * sizeof(detail::label_row_changes) +
         impl_->row_entries.capacity() * sizeof(detail::label_row_span) +
         impl_->row_items.capacity() * sizeof(detail::label_row_items) +
         impl_->shared_rows.capacity() * sizeof(detail::shared_row);
}

namespace detail {
namespace {

using clock = std::chrono::steady_clock;
double seconds_since(clock::time_point t0) {
  return std::chrono::duration<double>(clock::now() - t0).count();
}

void check_options(const volume_view& v, const label_options& opt, bool image = false) {
  v.validate();
  if (!image)
    for (int a = 0; a < 3; ++a)
      if (v.dims[a] < 2)
        throw error("fleet: label_surfaces needs at least 2 samples along every axis (axis " +
                    std::to_string(a) + " has " + std::to_string(v.dims[a]) + ")");
  if ((v.dims[image && image_normal_axis(v) == 0 ? 1 : 0] - 1) >
      std::numeric_limits<std::int32_t>::max() / 8)
    throw error("fleet: x dimension too large for 32-bit per-row counts");
  check_label_selection(opt);
  check_point_arrays(opt.interpolate);
  if (!opt.interpolate.empty() && (image || opt.shared_boundaries))
    throw error(image ? "fleet: label_contours_2d does not interpolate point arrays"
                      : "fleet: label_surfaces interpolates point arrays onto per-label surfaces "
                        "only, not in the shared-boundary form");
}

/// @p d as a T when a T holds it exactly.
template <class T>
bool exact_label(double d, T& out) {
  if constexpr (std::is_floating_point_v<T>) {
    out = static_cast<T>(d);
    return static_cast<double>(out) == d;
  } else {
    if (d != std::floor(d)) return false;
    if (d < static_cast<double>(std::numeric_limits<T>::min())) return false;
    if (d >= std::ldexp(1.0, std::numeric_limits<T>::digits)) return false;
    out = static_cast<T>(d);
    return true;
  }
}


/// Passes 2 to 4 of the shared-boundary form (label_shared.h), after pass 1 and the selection.
template <class T, class ChunkRows, class Report>
void run_shared(label_context<T>& c, const volume_view& v, const label_options& opt,
                mesh_sink& sink, label_workspace::impl& ws, label_surfaces_result& res,
                std::int64_t chunks, std::int64_t grain, const ChunkRows& chunk_rows,
                const Report& report) {
  contour_stats& st = res.stats;
  const std::int64_t rows = c.rows();
  check_memory(saturating_mul(std::uint64_t(rows), sizeof(shared_row)), opt.memory_limit,
               "the scratch memory", "label_options::memory_limit");
  ws.shared_rows.resize(std::size_t(rows));
  shared_row* sr = ws.shared_rows.data();

  // Pass 2: per row, its points and its row of cells' triangles.
  auto t0 = clock::now();
  smp::parallel_for(0, chunks, 1, [&](std::int64_t cb, std::int64_t ce) {
    for (std::int64_t ch = cb; ch < ce; ++ch) {
      if (c.cancelled()) return;
      std::int64_t b, e;
      chunk_rows(ch, b, e);
      shared_count_rows(c, b, e, sr);
    }
  });
  if (c.cancelled()) throw cancelled();
  // Pass 3: first ids, in row order.
  std::int64_t points = 0, tris = 0;
  for (std::int64_t r = 0; r < rows; ++r) {
    sr[r].point_base = points;
    sr[r].tri_base = tris;
    points += sr[r].points();
    tris += sr[r].tris;
  }
  st.seconds_count = seconds_since(t0);
  report(0.5);

  t0 = clock::now();
  mesh_layout layout;
  layout.points = points;
  layout.cells = tris;
  layout.vertices_per_cell = 3;
  layout.normals = opt.compute_normals;
  layout.gradients = opt.compute_gradients;
  layout.cell_labels = true;
  layout.cell_labels_type = v.type;
  st.points = points;
  st.cells = tris;
  check_memory(output_bytes(layout), opt.memory_limit,
               "the output (" + std::to_string(points) + " points, " + std::to_string(tris) +
                   " cells)",
               "label_options::memory_limit");
  mesh_buffers out = sink.allocate(layout);
  if (points > 0 &&
      (!out.points || (layout.normals && !out.normals) || (layout.gradients && !out.gradients) ||
       !out.cell_labels || (!out.cells32 && !out.cells64)))
    throw error("fleet: mesh sink returned incomplete buffers (the shared-boundary form needs "
                "mesh_buffers::cell_labels)");
  if (!out.cells64 && points > std::numeric_limits<std::int32_t>::max())
    throw error("fleet: " + std::to_string(points) +
                " points need 64-bit connectivity, but the sink gave 32-bit ids");
  if (out.cells64) out.cells32 = nullptr;
  c.out = out;
  c.scalars = false;
  st.seconds_allocate = seconds_since(t0);
  report(0.6);

  // Pass 4.
  t0 = clock::now();
  if (points > 0) {
    smp::parallel_for(0, rows, grain,
                      [&](std::int64_t b, std::int64_t e) { shared_generate_rows(c, b, e, sr); });
    if (c.cancelled()) throw cancelled();
  }
  st.seconds_generate = seconds_since(t0);
}

template <class T>
label_surfaces_result run(const volume_view& v, const label_options& opt, mesh_sink& sink,
                          label_workspace::impl& ws, bool image) {
  const auto t_start = clock::now();
  label_surfaces_result res;
  contour_stats& st = res.stats;
  auto report = [&](double f) {
    if (opt.progress && !opt.progress(f)) throw cancelled();
  };

  label_context<T> c;
  const auto inc = v.effective_increments();
  c.s = static_cast<const T*>(v.data) + v.component;
  c.nx = v.dims[0];
  c.ny = v.dims[1];
  c.nz = v.dims[2];
  for (int a = 0; a < 3; ++a) c.inc[a] = inc[a];
  c.geo = make_grid_geometry(v);
  c.normals = opt.compute_normals && !image;
  c.gradients = opt.compute_gradients && !image;
  c.scalars = opt.compute_scalars;
  c.cancel = opt.cancel;
  auto check_cancel = [&] {
    if (c.cancelled()) throw cancelled();
  };

  const std::int64_t rows = c.rows();
  check_memory(saturating_mul(std::uint64_t(rows), sizeof(label_row_changes) +
                                                       sizeof(label_row_span)),
               opt.memory_limit, "the scratch memory", "label_options::memory_limit");
  ws.changes.resize(std::size_t(rows));
  ws.row_entries.resize(std::size_t(rows));
  c.changes = ws.changes.data();
  c.row_entries = ws.row_entries.data();
  const std::int64_t grain = std::max<std::int64_t>(1, 16384 / c.nx);
  const std::int64_t chunks = smp::detail::chunk_count(rows, grain);
  auto chunk_rows = [&](std::int64_t ch, std::int64_t& b, std::int64_t& e) {
    b = smp::detail::chunk_begin(rows, chunks, ch);
    e = smp::detail::chunk_begin(rows, chunks, ch + 1);
  };

  // Pass 1: classify the x-edges of every row (and gather the labels present, when needed).
  auto t0 = clock::now();
  const bool need_present = opt.select != label_selection::list;
  label_presence<T> present(need_present ? std::size_t(chunks) : 0);
  if (ws.change_lists.size() < std::size_t(chunks)) ws.change_lists.resize(std::size_t(chunks));
  smp::parallel_for(0, chunks, 1, [&](std::int64_t cb, std::int64_t ce) {
    for (std::int64_t ch = cb; ch < ce; ++ch) {
      if (c.cancelled()) return;
      std::int64_t b, e;
      chunk_rows(ch, b, e);
      auto adder = present.for_chunk(std::size_t(ch));
      label_classify_rows(c, b, e, ws.change_lists[std::size_t(ch)],
                          need_present ? &adder : nullptr);
    }
  });
  check_cancel();
  {
    std::uint64_t changes = 0;
    for (std::int64_t ch = 0; ch < chunks; ++ch) changes += ws.change_lists[std::size_t(ch)].size();
    check_memory(saturating_mul(changes, sizeof(std::int32_t)), opt.memory_limit,
                 "the scratch memory (the label changes along x)", "label_options::memory_limit");
  }

  // The labels, in output order.
  std::vector<T> known;   // the labels that a T can hold, with their output position
  std::vector<std::int32_t> known_pos;
  if (need_present) {
    const std::vector<T> all = present.values();
    T bg{};
    const bool has_bg = exact_label(opt.background, bg);
    for (T l : all) {
      if (opt.select == label_selection::all) {
        if (has_bg && l == bg) continue;
      } else if (!(double(l) >= opt.range_first && double(l) <= opt.range_last)) {
        continue;
      }
      known_pos.push_back(std::int32_t(res.labels.size()));
      known.push_back(l);
      res.labels.push_back(double(l));
    }
  } else {
    std::vector<double> seen;
    for (double d : opt.labels) {
      T l{};
      const bool exact = exact_label(d, l);
      bool repeat = false;
      for (double s : seen) repeat = repeat || s == d;
      for (std::size_t n = 0; exact && !repeat && n < known.size(); ++n) repeat = known[n] == l;
      if (repeat) continue;
      seen.push_back(d);
      if (exact) {
        known.push_back(l);
        known_pos.push_back(std::int32_t(res.labels.size()));
      }
      res.labels.push_back(d);
    }
  }
  if (res.labels.size() > std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw error("fleet: more than 2^31 - 1 labels");
  const std::size_t nlabels = res.labels.size();
  // Labels a T cannot hold keep their output position but never match a sample.
  c.lookup.build(known, known_pos);
  st.seconds_classify = seconds_since(t0);
  report(0.25);

  if (opt.shared_boundaries) {
    run_shared(c, v, opt, sink, ws, res, chunks, grain, chunk_rows, report);
    st.seconds_total = seconds_since(t_start);
    report(1.0);
    return res;
  }

  // Per-task scratch of passes 2 and 4: about 100 bytes a label.
  const std::uint64_t tasks = std::uint64_t(std::max(1, smp::max_threads())) * 2;
  check_memory(saturating_mul(tasks, saturating_mul(nlabels, 4 + 8 * kSlots)), opt.memory_limit,
               "the per-task label counters", "label_options::memory_limit");

  // Pass 2: count each row's crossings and triangles, label by label, into sparse lists.
  t0 = clock::now();
  // Each chunk's entries and items are a list of one of the workspace's writers (label_lists.h),
  // which the rows point into.
  ws.pass2.reset();
  if (!image) {
    check_memory(saturating_mul(std::uint64_t(rows), sizeof(label_row_items)), opt.memory_limit,
                 "the scratch memory", "label_options::memory_limit");
    ws.row_items.resize(std::size_t(rows));
    c.cell_items = ws.row_items.data();
  }
  smp::parallel_for(0, chunks, 1, [&](std::int64_t cb, std::int64_t ce) {
    label_counter acc(nlabels);
    label_pass2_lists& lists = ws.pass2.take();
    struct give_back {
      decltype(ws.pass2)& pool;
      label_pass2_lists& lists;
      ~give_back() { pool.give_back(lists); }
    } given{ws.pass2, lists};
    for (std::int64_t ch = cb; ch < ce; ++ch) {
      if (c.cancelled()) return;
      std::int64_t b, e;
      chunk_rows(ch, b, e);
      if (image)
        label_count_rows_2d(c, b, e, acc, lists.entries);
      else
        label_count_rows(c, b, e, acc, lists);
    }
  });
  check_cancel();
  check_memory(saturating_mul(ws.pass2.total_items(), sizeof(label_cell_item)), opt.memory_limit,
               "the scratch memory (the cells' labels)", "label_options::memory_limit");
  check_memory(saturating_mul(ws.pass2.total_entries(), sizeof(label_row_entry)),
               opt.memory_limit, "the scratch memory (the rows' labels)",
               "label_options::memory_limit");

  // Pass 3: prefix sums, label by label, in blocks of whole chunks: as many as threads while
  // their per-label sums stay small.
  std::int64_t blocks = std::min<std::int64_t>(chunks, std::max(1, smp::max_threads()));
  while (blocks > 1 && std::uint64_t(blocks) * nlabels > (std::uint64_t(1) << 21)) --blocks;
  std::vector<std::int64_t> block_begin(std::size_t(blocks) + 1);
  for (std::int64_t bl = 0; bl <= blocks; ++bl)
    block_begin[std::size_t(bl)] = smp::detail::chunk_begin(rows, chunks, bl * chunks / blocks);
  label_number_entries(c.row_entries, block_begin, nlabels, res.point_offsets, res.cell_offsets);
  const std::vector<std::int64_t>& pts = res.point_offsets;
  const std::vector<std::int64_t>& tris = res.cell_offsets;
  st.seconds_count = seconds_since(t0);
  report(0.5);

  // The allocation, once.
  t0 = clock::now();
  mesh_layout layout;
  layout.points = pts[nlabels];
  layout.cells = tris[nlabels];
  layout.vertices_per_cell = image ? 2 : 3;
  layout.normals = c.normals;
  layout.gradients = c.gradients;
  layout.scalars = opt.compute_scalars;
  layout.scalars_type = v.type;
  bind_point_arrays(opt.interpolate, c.nx, c.ny, layout.attributes, c.attributes);
  st.points = layout.points;
  st.cells = layout.cells;
  check_memory(output_bytes(layout), opt.memory_limit,
               "the output (" + std::to_string(layout.points) + " points, " +
                   std::to_string(layout.cells) + " cells)",
               "label_options::memory_limit");
  mesh_buffers out = sink.allocate(layout);
  if (layout.points > 0 &&
      (!out.points || (layout.normals && !out.normals) || (layout.gradients && !out.gradients) ||
       (layout.scalars && !out.scalars) || out.attributes.size() < layout.attributes.size() ||
       (!out.cells32 && !out.cells64)))
    throw error("fleet: mesh sink returned incomplete buffers");
  if (!out.cells64 && layout.points > std::numeric_limits<std::int32_t>::max())
    throw error("fleet: " + std::to_string(layout.points) +
                " points need 64-bit connectivity, but the sink gave 32-bit ids");
  if (out.cells64) out.cells32 = nullptr;
  c.out = out;
  st.seconds_allocate = seconds_since(t0);
  report(0.6);

  // Pass 4: generate the points and triangles of every row.
  t0 = clock::now();
  if (layout.points > 0) {
    smp::parallel_for(0, rows, grain, [&](std::int64_t b, std::int64_t e) {
      label_slots sl(nlabels);
      if (image)
        label_generate_rows_2d(c, b, e, sl);
      else
        label_generate_rows(c, b, e, sl);
    });
    check_cancel();
  }
  st.seconds_generate = seconds_since(t0);
  st.seconds_total = seconds_since(t_start);
  report(1.0);
  return res;
}

}  // namespace
}  // namespace detail

label_surfaces_result label_surfaces(const volume_view& labels, const label_options& options,
                                     mesh_sink& sink, label_workspace* workspace) {
  detail::check_options(labels, options);
  label_workspace temporary;
  label_workspace::impl& ws = workspace ? workspace->get() : temporary.get();
  return detail::visit_scalar_type(labels.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    return detail::run<T>(labels, options, sink, ws, false);
  });
}

label_surfaces_result label_contours_2d(const volume_view& image, const label_options& options,
                                        mesh_sink& sink, label_workspace* workspace) {
  detail::check_options(image, options, true);
  const int normal = image_normal_axis(image);
  if (normal < 0)
    throw error("fleet: label_contours_2d needs an image one sample thick along exactly one axis "
                "and at least 2 samples along the other two (dims " +
                std::to_string(image.dims[0]) + " x " + std::to_string(image.dims[1]) + " x " +
                std::to_string(image.dims[2]) + ")");
  if (options.shared_boundaries)
    throw error("fleet: label_contours_2d has no shared-boundary form");
  label_workspace temporary;
  label_workspace::impl& ws = workspace ? workspace->get() : temporary.get();
  const volume_view plane = detail::image_as_plane(image, normal);
  return detail::visit_scalar_type(image.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    return detail::run<T>(plane, options, sink, ws, true);
  });
}

}  // namespace fleet
