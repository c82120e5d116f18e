// The changed-rows path of Flying Edges 3D (fleet/changed_rows.h), for one instruction set: pass 1
// on the changed x-rows only, passes 2 and 4 on the rows of cells they reach, pass 3 on every
// row (its scans are cheap), and the other rows of cells' points and triangles copied from the
// previous output at their new first ids. Included at the end of fe3d_driver_impl.h. Internal.
#pragma once

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <vector>

namespace fleet::detail::FLEET_FE_ISA {
namespace {

/// Marks in @p dirty (one byte per row of cells, index k * (ny - 1) + j) the rows of cells of a
/// volume of ny x nz x-rows that a changed row (@p changed, index k * ny + j) reaches: the row
/// of cells (j, k) classifies its cells from x-rows j .. j+1, k .. k+1; the ids of its triangles'
/// points on the z-edges of x-row (j+1, k) follow that row's y-edges, which reach x-row j+2; and
/// with gradients it places its points from x-rows j-1 .. j+2, k-1 .. k+2. @p along_y:
/// (ny - 1) * nz bytes of scratch. Returns how many are marked.
inline std::int64_t mark_dirty_cell_rows(const std::uint8_t* changed, std::int64_t ny,
                                         std::int64_t nz, bool gradients, std::uint8_t* along_y,
                                         std::uint8_t* dirty) {
  const std::int64_t below = gradients ? 1 : 0, above_y = 2, above_z = gradients ? 2 : 1;
  const std::int64_t cy = ny - 1, cz = nz - 1;
  // Separably: first along y within each slice of x-rows, then along z.
  smp::parallel_for(0, nz, 16, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t k = b; k < e; ++k)
      for (std::int64_t j = 0; j < cy; ++j) {
        std::uint8_t any = 0;
        for (std::int64_t q = std::max<std::int64_t>(0, j - below); q <= std::min(ny - 1, j + above_y); ++q)
          any |= changed[k * ny + q] != 0;
        along_y[k * cy + j] = any;
      }
  });
  std::atomic<std::int64_t> marked{0};
  smp::parallel_for(0, cz, 16, [&](std::int64_t b, std::int64_t e) {
    std::int64_t n = 0;
    for (std::int64_t k = b; k < e; ++k) {
      const std::int64_t k0 = std::max<std::int64_t>(0, k - below), k1 = std::min(nz - 1, k + above_z);
      for (std::int64_t j = 0; j < cy; ++j) {
        std::uint8_t any = 0;
        for (std::int64_t q = k0; q <= k1; ++q) any |= along_y[q * cy + j];
        dirty[k * cy + j] = any;
        n += any;
      }
    }
    marked.fetch_add(n, std::memory_order_relaxed);
  });
  return marked.load();
}

/// Calls @p f(b, e) for each run [b, e) of consecutive marked entries of @p marks in [begin, end).
template <class F>
void for_each_marked_run(const std::uint8_t* marks, std::int64_t begin, std::int64_t end, F&& f) {
  for (std::int64_t r = begin; r < end;) {
    if (!marks[r]) {
      ++r;
      continue;
    }
    std::int64_t q = r + 1;
    while (q < end && marks[q]) ++q;
    f(r, q);
    r = q;
  }
}

/// Below this many bytes a copy takes memcpy; from it, the streaming stores below.
inline constexpr std::size_t kStreamBytes = 4096;

#if FLEET_FE_AVX2
using stream_vec = __m256i;
inline stream_vec stream_load(const void* p) { return _mm256_loadu_si256(static_cast<const __m256i*>(p)); }
inline void stream_store(void* p, stream_vec v) { _mm256_stream_si256(static_cast<__m256i*>(p), v); }
inline stream_vec add_lanes(stream_vec v, std::int32_t s) { return _mm256_add_epi32(v, _mm256_set1_epi32(s)); }
inline stream_vec add_lanes(stream_vec v, std::int64_t s) { return _mm256_add_epi64(v, _mm256_set1_epi64x(s)); }
#else
using stream_vec = __m128i;
inline stream_vec stream_load(const void* p) { return _mm_loadu_si128(static_cast<const __m128i*>(p)); }
inline void stream_store(void* p, stream_vec v) { _mm_stream_si128(static_cast<__m128i*>(p), v); }
inline stream_vec add_lanes(stream_vec v, std::int32_t s) { return _mm_add_epi32(v, _mm_set1_epi32(s)); }
inline stream_vec add_lanes(stream_vec v, std::int64_t s) { return _mm_add_epi64(v, _mm_set1_epi64x(s)); }
#endif

/// dst[i] = src[i] + shift for @p n ids of one width, the stores non-temporal from the first
/// aligned one: the output is far larger than the caches and this call does not read it again,
/// so the stores need not read each line first. The caller fences (_mm_sfence) before the
/// output is handed on.
template <class Id>
void stream_shifted(const Id* src, Id* dst, std::int64_t n, Id shift) {
  std::int64_t i = 0;
  for (; i < n && (reinterpret_cast<std::uintptr_t>(dst + i) % sizeof(stream_vec)) != 0; ++i)
    dst[i] = static_cast<Id>(src[i] + shift);
  constexpr std::int64_t lanes = sizeof(stream_vec) / sizeof(Id);
  for (; i + lanes <= n; i += lanes) {
    const stream_vec v = stream_load(src + i);
    stream_store(dst + i, shift ? add_lanes(v, shift) : v);
  }
  for (; i < n; ++i) dst[i] = static_cast<Id>(src[i] + shift);
}

/// memcpy, with stream_shifted's stores for a large copy.
inline void copy_bytes(void* dst, const void* src, std::size_t bytes) {
  if (bytes < kStreamBytes || bytes % 4 != 0 || reinterpret_cast<std::uintptr_t>(dst) % 4 != 0) {
    std::memcpy(dst, src, bytes);
    return;
  }
  stream_shifted(static_cast<const std::int32_t*>(src), static_cast<std::int32_t*>(dst),
                 std::int64_t(bytes / 4), std::int32_t{0});
}

/// Copies @p n triangles' ids from @p src to @p dst, each id moved by the shift of the x-row it
/// belongs to: ids below @p bound[0] by shift[0], then below bound[1] by shift[1], below
/// bound[2] by shift[2], the rest by shift[3] (the four x-rows of a row of cells, in id order).
template <class Src, class Dst>
void copy_shifted_ids(const Src* src, Dst* dst, std::int64_t n, const std::int64_t bound[3],
                      const std::int64_t shift[4]) {
  const std::int64_t ids = 3 * n;
  if (shift[0] == shift[1] && shift[1] == shift[2] && shift[2] == shift[3]) {
    const std::int64_t s = shift[0];
    if constexpr (std::is_same_v<Src, Dst>) {
      // One width: the shift fits it (every id before and after does).
      if (ids * std::int64_t(sizeof(Dst)) >= std::int64_t(kStreamBytes))
        return stream_shifted(src, dst, ids, static_cast<Dst>(s));
    }
    for (std::int64_t i = 0; i < ids; ++i) dst[i] = static_cast<Dst>(std::int64_t{src[i]} + s);
    return;
  }
  for (std::int64_t i = 0; i < ids; ++i) {
    const std::int64_t v = src[i];
    const std::int64_t s = v < bound[0] ? shift[0] : v < bound[1] ? shift[1] : v < bound[2] ? shift[2] : shift[3];
    dst[i] = static_cast<Dst>(v + s);
  }
}

template <class T>
contour_stats run_changed_typed(const volume_view& v, const contour_options& opt,
                                const std::uint8_t* changed, const triangle_mesh& prev,
                                mesh_sink& sink, contour_workspace::impl& ws) {
  const auto t_start = clock::now();
  contour_stats st;
  ws.previous.valid = false;  // until this call has finished
  fe3d_driver<T> d;
  d.total = 4;  // pass 1, passes 2 and 3, and the generation (twice their weight)
  mesh_layout layout = d.bind_input(v, opt);
  fe3d_context<T>& c = d.c;

  auto t0 = clock::now();
  d.bind_scratch(ws);  // the sizes of the last call: the scratch keeps what that call left
  const std::int64_t rows = d.rows, cell_rows = d.cell_rows, ny = c.ny, nz = c.nz, cy = ny - 1;
  ws.previous_point_base.resize(static_cast<std::size_t>(rows + 1));
  ws.previous_tri_base.resize(static_cast<std::size_t>(rows + 1));
  ws.dirty.resize(static_cast<std::size_t>(cy * nz + cell_rows));
  std::int64_t* const old_pb = ws.previous_point_base.data();
  std::int64_t* const old_tb = ws.previous_tri_base.data();
  std::uint8_t* const dirty = ws.dirty.data() + cy * nz;
  st.seconds_allocate += seconds_since(t0);

  // The rows of cells to extract again. All of them: the whole extraction does less.
  t0 = clock::now();
  const std::int64_t redone = mark_dirty_cell_rows(changed, ny, nz, opt.compute_normals || opt.compute_gradients,
                                                   ws.dirty.data(), dirty);
  if (redone == cell_rows) {
    st.seconds_count += seconds_since(t0);
    count_allocate_generate(d, opt.values, opt.progress, sink, layout, st);
    remember_extraction(d, layout, ws.previous);
    st.seconds_total = seconds_since(t_start);
    return st;
  }
  st.rows_reused = cell_rows - redone;
  st.seconds_count += seconds_since(t0);

  // The last call's first ids aside, and its triangle counts back from them.
  t0 = clock::now();
  smp::parallel_for(0, rows, 4096, [&](std::int64_t b, std::int64_t e) {
    std::memcpy(old_pb + b, c.point_base + b, std::size_t(e - b) * sizeof(std::int64_t));
    std::memcpy(old_tb + b, c.tri_base + b, std::size_t(e - b) * sizeof(std::int64_t));
  });
  old_pb[rows] = prev.layout.points;
  old_tb[rows] = prev.layout.cells;
  smp::parallel_for(0, rows, 4096, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t r = b; r < e; ++r) c.tri_base[r] = old_tb[r + 1] - old_tb[r];
  });

  // Pass 1 on the changed rows (c.ranges, when given, are this volume's: checked).
  set_threshold<T>(c, opt.values[0]);
  d.sliced_for(0, rows, row_grain(c.nx), [&](std::int64_t b, std::int64_t e) {
    for_each_marked_run(changed, b, e, [&](std::int64_t rb, std::int64_t re) { pass1_classify(c, rb, re); });
  });
  st.seconds_classify += seconds_since(t0);
  d.report(1);

  // Pass 2 on the rows of cells they reach, each row's own counts cleared first (pass 1 cleared
  // only the changed rows'), then pass 3 on every row.
  t0 = clock::now();
  std::uint64_t lists_limit = 0;
  if (opt.memory_limit != 0) {
    const std::uint64_t fixed = row_scratch_bytes(rows, c.row_words);
    lists_limit = opt.memory_limit > fixed ? opt.memory_limit - fixed : 1;
  }
  c.case_pool->reset(lists_limit, case_lists::estimate(redone, redone * (c.nx - 1)));
  const std::int64_t grain = row_grain(c.nx);
  d.sliced_for_with(
      0, cell_rows, grain, [&] { return case_writer(*c.case_pool, grain, c.nx); },
      [&](case_writer& cases, std::int64_t b, std::int64_t e) {
        for_each_marked_run(dirty, b, e, [&](std::int64_t rb, std::int64_t re) {
          for (std::int64_t cr = rb; cr < re; ++cr) {
            const std::int64_t j = cr % cy, k = cr / cy, r0 = c.row_index(j, k);
            row_meta& own = c.rows[r0];
            own.ypts = own.zpts = 0;
            own.cell_xl = own.cell_xr = 0;
            c.tri_base[r0] = 0;
            if (k == nz - 2) c.rows[r0 + ny].ypts = 0;
            if (j == ny - 2) c.rows[r0 + 1].zpts = 0;
          }
          pass2_count(c, rb, re, cases);
        });
        cases.end_slice(c.row_cases);
      },
      [&](case_writer& cases) { cases.commit(c.row_cases); });
  const auto totals = d.prefix_sums();
  const std::int64_t points = totals.first, tris = totals.second;  // captured below (not a binding: clang 14)
  st.points = layout.points = points;
  st.cells = layout.cells = tris;
  st.seconds_count += seconds_since(t0);
  d.report(1);

  t0 = clock::now();
  c.out = allocate_checked(sink, layout, opt.memory_limit);
  c.point_offset = c.tri_offset = 0;
  st.seconds_allocate += seconds_since(t0);
  if (points == 0) {
    remember_extraction(d, layout, ws.previous);
    if (opt.progress) opt.progress(1.0);
    st.seconds_total = seconds_since(t_start);
    return st;
  }

  // Pass 4 on the rows of cells redone: runs of whole slices in the full pass's tiles (which
  // keep the sample rows that gradients read again within a tile in the caches), the rest a run
  // within one slice at a time.
  t0 = clock::now();
  const cell_tiles tiles(c.nx, ny, nz, sizeof(T), c.out.normals || c.out.gradients);
  std::vector<std::array<std::int64_t, 4>> boxes;  // j0, j1, k0, k1
  for (std::int64_t k = 0; k < nz - 1;) {
    const std::uint8_t* slice = dirty + k * cy;
    if (std::all_of(slice, slice + cy, [](std::uint8_t x) { return x != 0; })) {
      std::int64_t k1 = k + 1;
      while (k1 < nz - 1 && std::all_of(dirty + k1 * cy, dirty + (k1 + 1) * cy, [](std::uint8_t x) { return x != 0; }))
        ++k1;
      for (std::int64_t kb = k; kb < k1; kb += tiles.depth)
        for (std::int64_t jb = 0; jb < cy; jb += tiles.height)
          boxes.push_back({jb, std::min(cy, jb + tiles.height), kb, std::min(k1, kb + tiles.depth)});
      k = k1;
      continue;
    }
    for_each_marked_run(slice, 0, cy, [&](std::int64_t j0, std::int64_t j1) { boxes.push_back({j0, j1, k, k + 1}); });
    ++k;
  }
  d.sliced_for(0, std::int64_t(boxes.size()), 1, [&](std::int64_t b, std::int64_t e) {
    for (std::int64_t n = b; n < e; ++n) {
      const auto& x = boxes[std::size_t(n)];
      pass4_generate_box(c, x[0], x[1], x[2], x[3]);
    }
  });

  // The others' points: each x-row's, where the row of cells that writes them (the one it
  // starts, or on the +y and +z faces the one below) was not redone; consecutive such rows that
  // moved by the same shift are one copy.
  const std::size_t scalar_bytes = scalar_type_size(layout.scalars_type);
  const mesh_buffers& out = c.out;
  auto copy_points = [&](std::int64_t from, std::int64_t to, std::int64_t n) {
    if (n == 0) return;
    const std::size_t n3 = std::size_t(3 * n) * sizeof(float);
    copy_bytes(out.points + 3 * to, prev.points.data() + 3 * from, n3);
    if (out.normals) copy_bytes(out.normals + 3 * to, prev.normals.data() + 3 * from, n3);
    if (out.gradients) copy_bytes(out.gradients + 3 * to, prev.gradients.data() + 3 * from, n3);
    if (out.scalars)
      copy_bytes(static_cast<std::byte*>(out.scalars) + std::size_t(to) * scalar_bytes,
                 prev.scalars.data() + std::size_t(from) * scalar_bytes, std::size_t(n) * scalar_bytes);
    if (out.edge_ids)
      copy_bytes(out.edge_ids + to, prev.edge_ids.data() + from, std::size_t(n) * sizeof(std::int64_t));
  };
  d.sliced_for(0, rows, 1024, [&](std::int64_t b, std::int64_t e) {
    std::int64_t run_from = 0, run_to = 0, run_n = 0;
    for (std::int64_t r = b; r < e; ++r) {
      const std::int64_t j = r % ny, k = r / ny;
      if (dirty[std::min(k, nz - 2) * cy + std::min(j, ny - 2)]) continue;
      const std::int64_t to = c.point_base[r], n = (r + 1 < rows ? c.point_base[r + 1] : points) - to;
      if (n == 0) continue;
      const std::int64_t from = old_pb[r];
      if (run_n && from == run_from + run_n && to == run_to + run_n) {
        run_n += n;
        continue;
      }
      copy_points(run_from, run_to, run_n);
      run_from = from, run_to = to, run_n = n;
    }
    copy_points(run_from, run_to, run_n);
    _mm_sfence();  // the streamed stores are seen before the task ends
  });

  // ... and their triangles, each id moved as far as its x-row's first id moved; consecutive rows
  // of cells whose four x-rows all moved by one shift are one loop.
  auto copy_ids = [&](std::int64_t from, std::int64_t to, std::int64_t n, const std::int64_t bound[3],
                      const std::int64_t shift[4]) {
    if (n == 0) return;
    if (prev.use_64bit_ids) {
      const std::int64_t* src = prev.cells64.data() + 3 * from;
      if (out.cells64) copy_shifted_ids(src, out.cells64 + 3 * to, n, bound, shift);
      else copy_shifted_ids(src, out.cells32 + 3 * to, n, bound, shift);
    } else {
      const std::int32_t* src = prev.cells.data() + 3 * from;
      if (out.cells64) copy_shifted_ids(src, out.cells64 + 3 * to, n, bound, shift);
      else copy_shifted_ids(src, out.cells32 + 3 * to, n, bound, shift);
    }
  };
  d.sliced_for(0, cell_rows, 1024, [&](std::int64_t b, std::int64_t e) {
    const std::int64_t none[3] = {0, 0, 0};
    std::int64_t run_from = 0, run_to = 0, run_n = 0, run_shift[4] = {0, 0, 0, 0};
    for (std::int64_t cr = b; cr < e; ++cr) {
      if (dirty[cr]) continue;
      const std::int64_t r0 = c.row_index(cr % cy, cr / cy);
      const std::int64_t to = c.tri_base[r0], n = c.tri_base[r0 + 1] - to;
      if (n == 0) continue;
      const std::int64_t from = old_tb[r0];
      const std::int64_t r[4] = {r0, r0 + 1, r0 + ny, r0 + ny + 1};
      std::int64_t shift[4];
      for (int q = 0; q < 4; ++q) shift[q] = c.point_base[r[q]] - old_pb[r[q]];
      const bool one_shift = shift[0] == shift[1] && shift[1] == shift[2] && shift[2] == shift[3];
      if (one_shift && run_n && shift[0] == run_shift[0] && from == run_from + run_n && to == run_to + run_n) {
        run_n += n;
        continue;
      }
      copy_ids(run_from, run_to, run_n, none, run_shift);
      run_n = 0;
      if (one_shift) {
        run_from = from, run_to = to, run_n = n;
        for (int q = 0; q < 4; ++q) run_shift[q] = shift[0];
      } else {
        const std::int64_t bound[3] = {old_pb[r[1]], old_pb[r0 + 2], old_pb[r[3]]};
        copy_ids(from, to, n, bound, shift);
      }
    }
    copy_ids(run_from, run_to, run_n, none, run_shift);
    _mm_sfence();
  });
  st.seconds_generate += seconds_since(t0);
  d.report(2);
  remember_extraction(d, layout, ws.previous);
  st.seconds_total = seconds_since(t_start);
  return st;
}

}  // namespace

contour_stats run_3d_changed(const volume_view& volume, const contour_options& options,
                             const std::uint8_t* changed, const triangle_mesh& previous,
                             mesh_sink& sink, contour_workspace::impl& ws) {
  return visit_scalar_type(volume.type, [&](auto tag) {
    return run_changed_typed<typename decltype(tag)::type>(volume, options, changed, previous, sink, ws);
  });
}

}  // namespace fleet::detail::FLEET_FE_ISA
