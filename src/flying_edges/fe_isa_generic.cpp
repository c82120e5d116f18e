// Flying Edges 2D and 3D for baseline x86-64 (SSE2), every scalar type. The classification loop gets an
// AVX2 clone chosen at load time (target_clones), which is safe: a clone is only ever called on a
// CPU that has it.
#define FLEET_FE_ISA generic
#if defined(__clang__)
#define FLEET_FE_CLONES  // clang 14 has no target_clones on templates (the fuzz build is clang)
#else
#define FLEET_FE_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#define FLEET_FE_AVX2 0
#define FLEET_FE_AVX512 0
#include "flying_edges/fe3d_driver_impl.h"
#include "flying_edges/fe2d_driver_impl.h"
#include "flying_edges/fe_pass_bench_impl.h"  // the passes alone, for the per-pass benchmarks
