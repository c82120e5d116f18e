// Compiled as C++17: see vtk_smp_shim.h.
#include "vtk_smp_shim.h"

#include <vtkSMPTools.h>

namespace fleet_bench {

bool vtk_smp_use(const char* backend, int threads) {
  if (!vtkSMPTools::SetBackend(backend)) return false;
  vtkSMPTools::Initialize(threads);
  return true;
}

void vtk_smp_for(long long first, long long last, long long grain, vtk_range_fn fn, void* ctx) {
  vtkSMPTools::For(static_cast<vtkIdType>(first), static_cast<vtkIdType>(last),
                   static_cast<vtkIdType>(grain),
                   [fn, ctx](vtkIdType b, vtkIdType e) { fn(ctx, b, e); });
}

}  // namespace fleet_bench
