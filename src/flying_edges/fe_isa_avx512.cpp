// Flying Edges 2D and 3D for CPUs with AVX-512 (F, BW, VL, VBMI, VBMI2) beside AVX2, BMI1/2, LZCNT
// and POPCNT: the AVX2 copy's code, plus pass 2's cut cells 64 at a time in byte lanes (their
// cases compressed into the row's list, their triangles counted from a table, no loop per cell).
// FMA stays off, so the arithmetic, and the output, are those of the other copies.
// flying_edges_3d.cpp calls this copy only on a CPU (and OS) that has these.
#define FLEET_FE_ISA avx512
#define FLEET_FE_TARGET \
  _Pragma("GCC target(\"avx2,bmi,bmi2,lzcnt,popcnt,avx512f,avx512bw,avx512vl,avx512vbmi,avx512vbmi2\")")
#define FLEET_FE_CLONES
#define FLEET_FE_AVX2 1
#define FLEET_FE_AVX512 1
#include "flying_edges/fe3d_driver_impl.h"
#include "flying_edges/fe2d_driver_impl.h"
#include "flying_edges/fe_pass_bench_impl.h"  // the passes alone, for the per-pass benchmarks
