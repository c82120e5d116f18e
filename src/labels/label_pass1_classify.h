// Pass 1 of label_surfaces: classify the x-edges of a range of rows. Each row gets the list of
// its x-edges where the label changes (label_row_changes), appended to the range's own buffer;
// when asked, the values the rows hold are gathered too (label_presence), for the selections
// that need to know which labels the volume holds. Internal.
#pragma once

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cstring>
#include <memory>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "labels/label_context.h"

namespace fleet::detail {

/// The values that pass 1's tasks saw, as a set. 8- and 16-bit integers: one bit a value,
/// shared by the tasks (a value is set once, so the bits are written rarely after the first
/// rows); wider types: a list per chunk, sorted and deduplicated at the end of the chunk.
template <class T>
class label_presence {
public:
  static constexpr bool bitmap = std::is_integral_v<T> && sizeof(T) <= 2;
  static constexpr std::size_t kWords = bitmap ? (std::size_t(1) << (8 * sizeof(T))) / 64 : 0;

  explicit label_presence(std::size_t chunks) {
    if constexpr (bitmap) {
      bits_ = std::make_unique<std::atomic<std::uint64_t>[]>(kWords);
      for (std::size_t w = 0; w < kWords; ++w) bits_[w].store(0, std::memory_order_relaxed);
    } else {
      lists_.resize(chunks);
    }
  }

  /// Adds the values of one chunk's rows.
  class adder {
  public:
    void add(T v) {
      if (!(v == v)) return;  // NaN is no label
      if constexpr (bitmap) {
        const auto u = static_cast<std::make_unsigned_t<T>>(v);
        const std::uint64_t bit = std::uint64_t(1) << (u & 63);
        std::atomic<std::uint64_t>& w = bits_[u >> 6];
        if (!(w.load(std::memory_order_relaxed) & bit)) w.fetch_or(bit, std::memory_order_relaxed);
      } else {
        // A row's runs often alternate between two labels: keep the sort short.
        const std::size_t m = list_->size();
        if ((m > 0 && (*list_)[m - 1] == v) || (m > 1 && (*list_)[m - 2] == v)) return;
        list_->push_back(v);
      }
    }
    void finish() {
      if constexpr (!bitmap) {
        std::sort(list_->begin(), list_->end());
        list_->erase(std::unique(list_->begin(), list_->end()), list_->end());
      }
    }

  private:
    friend class label_presence;
    std::atomic<std::uint64_t>* bits_ = nullptr;
    std::vector<T>* list_ = nullptr;
  };

  /// What chunk @p ch's task adds to (nothing when the set was made for no chunks).
  adder for_chunk(std::size_t ch) {
    adder a;
    if constexpr (bitmap)
      a.bits_ = bits_.get();
    else if (ch < lists_.size())
      a.list_ = &lists_[ch];
    return a;
  }

  /// Every value seen, increasing. Call once the tasks are done.
  std::vector<T> values() {
    std::vector<T> all;
    if constexpr (bitmap) {
      for (std::size_t w = 0; w < kWords; ++w)
        for (std::uint64_t b = bits_[w].load(std::memory_order_relaxed); b; b &= b - 1)
          all.push_back(static_cast<T>(
              static_cast<std::make_unsigned_t<T>>(w * 64 + std::size_t(std::countr_zero(b)))));
    } else {
      for (auto& l : lists_) all.insert(all.end(), l.begin(), l.end());
      lists_.clear();
    }
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    return all;
  }

private:
  std::unique_ptr<std::atomic<std::uint64_t>[]> bits_;
  std::vector<std::vector<T>> lists_;
};

/// Bit l set where samples l and l + 1 of @p p differ, for the 16 / sizeof(T) lanes of one SSE2
/// vector (NaN differs from everything); @p p must have one more sample readable.
template <class T>
inline unsigned label_lane_changes(const T* p) noexcept {
#if defined(__SSE2__)
  const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 1));
  if constexpr (std::is_same_v<T, float>) {
    const __m128 e = _mm_cmpeq_ps(_mm_castsi128_ps(a), _mm_castsi128_ps(b));
    return ~unsigned(_mm_movemask_ps(e)) & 0xfu;
  } else if constexpr (std::is_same_v<T, double>) {
    const __m128d e = _mm_cmpeq_pd(_mm_castsi128_pd(a), _mm_castsi128_pd(b));
    return ~unsigned(_mm_movemask_pd(e)) & 0x3u;
  } else if constexpr (sizeof(T) == 1) {
    return ~unsigned(_mm_movemask_epi8(_mm_cmpeq_epi8(a, b))) & 0xffffu;
  } else if constexpr (sizeof(T) == 2) {
    const __m128i e = _mm_cmpeq_epi16(a, b);
    return ~unsigned(_mm_movemask_epi8(_mm_packs_epi16(e, _mm_setzero_si128()))) & 0xffu;
  } else if constexpr (sizeof(T) == 4) {
    return ~unsigned(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(a, b)))) & 0xfu;
  } else {
    // 64-bit integers: SSE2 has no 64-bit compare; two 32-bit halves must both match.
    const __m128i e = _mm_cmpeq_epi32(a, b);
    const __m128i both = _mm_and_si128(e, _mm_shuffle_epi32(e, _MM_SHUFFLE(2, 3, 0, 1)));
    return ~unsigned(_mm_movemask_pd(_mm_castsi128_pd(both))) & 0x3u;
  }
#else
  unsigned m = 0;
  for (std::size_t l = 0; l < 16 / sizeof(T); ++l) m |= unsigned(!(p[l] == p[l + 1])) << l;
  return m;
#endif
}

/// Rows [r0, r1): their changes into @p buffer (cleared first; the rows point into it, so it
/// must not change until pass 4 is done), the values they hold into @p present when not null.
template <class T>
void label_classify_rows(const label_context<T>& c, std::int64_t r0, std::int64_t r1,
                         std::vector<std::int32_t>& buffer,
                         typename label_presence<T>::adder* present) {
  constexpr std::int64_t lanes = 16 / sizeof(T);
  const std::int64_t nx = c.nx, step = c.inc[0];
  buffer.clear();
  for (std::int64_t r = r0; r < r1; ++r) {
    const T* p = c.row(r);
    const std::size_t first = buffer.size();
    if (present) present->add(p[0]);
    std::int64_t i = 1;  // the next sample to compare with the one before it
    if (step == 1) {
      // Edges [i - 1, i - 1 + lanes) a vector at a time while both loads stay in the row.
      for (; i - 1 + lanes < nx; i += lanes)
        for (unsigned m = label_lane_changes(p + i - 1); m; m &= m - 1) {
          const std::int64_t e = i - 1 + std::countr_zero(m);
          buffer.push_back(std::int32_t(e));
          if (present) present->add(p[e + 1]);
        }
    }
    for (; i < nx; ++i) {
      const T v = p[i * step];
      if (!(v == p[(i - 1) * step])) {
        buffer.push_back(std::int32_t(i - 1));
        if (present) present->add(v);
      }
    }
    c.changes[r].n = std::int32_t(buffer.size() - first);
  }
  // The buffer has stopped growing: the rows may point into it now.
  const std::int32_t* at = buffer.data();
  for (std::int64_t r = r0; r < r1; ++r) {
    c.changes[r].at = at;
    at += c.changes[r].n;
  }
  if (present) present->finish();
}

}  // namespace fleet::detail
