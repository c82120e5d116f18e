// The module library's one source: VTK's module machinery needs a library to attach the wrapped
// classes to; their code is in fleet_vtk, linked publicly.
#include "vtkFleetFiltersModule.h"

extern "C" VTKFLEETFILTERS_EXPORT int vtkFleetFiltersModuleVersion() { return 1; }
