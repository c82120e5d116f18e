// Pass 2 of label_surfaces: for each row of a range, every requested label's crossings on the
// row's x-, y- and z-edges (each edge whose ends differ gives a point to each requested label at
// its ends) and its triangles in the row of cells that the row starts, as a sparse list of
// label_row_entry: a row holds only the labels it meets, so thousands of labels cost no more
// than ten. Each (mixed cell, requested label) is kept as a label_cell_item for pass 4, which so
// never reads the cells' corners again. Internal.
#pragma once

#include <cstdlib>
#include <memory>
#include <vector>

#include "flying_edges/case_tables.h"
#include "labels/label_context.h"
#include "labels/label_lists.h"

namespace fleet::detail {

/// A task's sparse accumulator: slot[label] is 1 + the label's position in list, 0 when absent.
struct label_counter {
  explicit label_counter(std::size_t labels)
      : slot(static_cast<std::int32_t*>(std::calloc(labels ? labels : 1, sizeof(std::int32_t)))) {
    if (!slot) throw std::bad_alloc();
  }
  ~label_counter() { std::free(slot); }
  label_counter(const label_counter&) = delete;
  label_counter& operator=(const label_counter&) = delete;

  label_row_entry& at(std::int32_t l) {
    std::int32_t& s = slot[l];
    if (s == 0) {
      list.push_back({l, {0, 0, 0}, 0, 0, 0, 0});
      s = std::int32_t(list.size());
    }
    return list[std::size_t(s - 1)];
  }
  /// Appends the row's entries to @p out and empties the accumulator.
  void flush(block_lists<label_row_entry>& out) {
    for (const label_row_entry& e : list) {
      slot[e.label] = 0;
      out.push_back(e);
    }
    list.clear();
  }

  std::int32_t* slot;  // calloc: a large label count costs only the pages it touches
  std::vector<label_row_entry> list;
};

/// Counts the crossings on the edges from row @p ra to row @p rb (axis 1 or 2) into @p acc.
template <class T>
void label_count_pair(const label_context<T>& c, std::int64_t ra, std::int64_t rb, int axis,
                      label_counter& acc) {
  const T* a = c.row(ra);
  const T* b = c.row(rb);
  c.for_each_pair_difference(ra, rb, [&](std::int64_t i) {
    const T va = c.at(a, i), vb = c.at(b, i);
    if (va == vb) return;
    const std::int32_t la = c.lookup(va), lb = c.lookup(vb);
    if (la >= 0) ++acc.at(la).n[axis];
    if (lb >= 0) ++acc.at(lb).n[axis];
  });
}

using label_pass2_lists = pass2_lists<label_row_entry, label_cell_item>;

/// Rows [r0, r1): their entries, in row order, as one list of @p lists.entries (c.row_entries
/// point into it), their rows of cells' items as one list of @p lists.items (c.cell_items point
/// into it). Both stay in place until the workspace's next call.
template <class T>
void label_count_rows(const label_context<T>& c, std::int64_t r0, std::int64_t r1,
                      label_counter& acc, label_pass2_lists& lists) {
  const auto& cases = cube_cases();
  block_lists<label_cell_item>& items = lists.items;
  for (std::int64_t r = r0; r < r1; ++r) {
    const std::size_t first_item = items.size();
    if (c.cancelled()) return;
    const std::int64_t j = r % c.ny, k = r / c.ny;
    // The row of cells reads the row a slice on and one up first here, and only at changes
    // (too sparse for the hardware prefetcher): ask for it a few rows ahead.
    if (r + 5 + c.ny < c.rows()) prefetch_row(c, r + 5 + c.ny);
    const T* p = c.row(r);
    c.for_each_x_change(r, [&](std::int64_t i) {
      const T va = c.at(p, i), vb = c.at(p, i + 1);
      const std::int32_t la = c.lookup(va), lb = c.lookup(vb);
      if (la >= 0) ++acc.at(la).n[0];
      if (lb >= 0) ++acc.at(lb).n[0];
    });
    if (j + 1 < c.ny) label_count_pair(c, r, r + 1, 1, acc);
    if (k + 1 < c.nz) label_count_pair(c, r, r + c.ny, 2, acc);
    if (j + 1 < c.ny && k + 1 < c.nz) {
      const std::int64_t rr[4] = {r, r + 1, r + c.ny, r + c.ny + 1};
      const T* q[4];
      for (int n = 0; n < 4; ++n) q[n] = c.row(rr[n]);
      T v[8];
      c.for_each_mixed_cell(rr, q, [&](std::int64_t i) {
        load_corners(c, q, i, v);
        for_each_cell_label(c, v, [&](std::int32_t l, unsigned mask) {
          acc.at(l).tris += cases[mask].triangles;
          items.push_back({std::int32_t(i), l, mask});
        });
      });
    }
    c.cell_items[r].n = std::int64_t(items.size() - first_item);
    c.row_entries[r].n = std::int64_t(acc.list.size());
    acc.flush(lists.entries);
  }
  // The lists are complete: the rows may point into them now.
  point_rows_at(c.row_entries, r0, r1, lists.entries.finish());
  point_rows_at(c.cell_items, r0, r1, static_cast<const label_cell_item*>(items.finish()));
}

}  // namespace fleet::detail
