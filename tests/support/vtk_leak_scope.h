// A scope in which LeakSanitizer does not report what is allocated, for calls to VTK's own
// reference filters that leak (VTK 9.1's vtkFlyingEdgesPlaneCutter loses arrays of its own when
// it computes normals or interpolates attributes). Fleet's own code never runs inside one.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace fleet::test {

class vtk_leak_scope {
public:
#if defined(__SANITIZE_ADDRESS__)
  vtk_leak_scope() { __lsan_disable(); }
  ~vtk_leak_scope() { __lsan_enable(); }
#else
  vtk_leak_scope() {}  // user-provided: a scope object is not an unused variable
#endif
  vtk_leak_scope(const vtk_leak_scope&) = delete;
  vtk_leak_scope& operator=(const vtk_leak_scope&) = delete;
};

}  // namespace fleet::test
