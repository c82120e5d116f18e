// Flying Edges 2D and 3D for CPUs with AVX2, BMI1/2, LZCNT and POPCNT, every scalar type: the driver and
// passes are compiled for them (FMA stays off, so the arithmetic, and the output, are those of
// the baseline copy). flying_edges_3d.cpp calls this copy only on a CPU that has them.
#define FLEET_FE_ISA avx2
#define FLEET_FE_TARGET _Pragma("GCC target(\"avx2,bmi,bmi2,lzcnt,popcnt\")")
#define FLEET_FE_CLONES
#define FLEET_FE_AVX2 1
#define FLEET_FE_AVX512 0
#include "flying_edges/fe3d_driver_impl.h"
#include "flying_edges/fe2d_driver_impl.h"
#include "flying_edges/fe_pass_bench_impl.h"  // the passes alone, for the per-pass benchmarks
