// A type-erased door to vtkSMPTools::For for the benchmarks.
//
// Why: VTK 9.1's vtkSMPTools.h does not compile as C++20 (it declares constructors with a
// template-id, "vtkSMPTools_FunctorInternal<Functor, false>(const ...&)", which C++20 forbids and
// GCC 11+ rejects), while Fleet is C++20. So vtk_smp_shim.cpp is compiled as C++17 in its own
// library and the benchmarks reach VTK only through this header. The body is called through a
// function pointer, exactly as Fleet's own trampoline does, so both libraries pay the same
// per-chunk indirection.
#pragma once

namespace fleet_bench {

/// Selects VTK's SMP backend ("TBB", "STDThread", "Sequential") and its thread count.
/// @return false if this VTK build lacks the backend.
bool vtk_smp_use(const char* backend, int threads);

using vtk_range_fn = void (*)(void* ctx, long long b, long long e);

/// vtkSMPTools::For(first, last, grain, f) with f(b, e) = fn(ctx, b, e).
void vtk_smp_for(long long first, long long last, long long grain, vtk_range_fn fn, void* ctx);

template <class F>
void vtk_for(long long first, long long last, long long grain, F& f) {
  vtk_smp_for(
      first, last, grain,
      [](void* ctx, long long b, long long e) { (*static_cast<F*>(ctx))(b, e); }, &f);
}

}  // namespace fleet_bench
