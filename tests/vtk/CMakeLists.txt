# The VTK filters against VTK's own filters.
fleet_add_test(test_vtk_filter SOURCES test_vtk_filter.cpp
  LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::IOImage VTK::FiltersCore)
# SetSampleRate and the interaction helper against vtkExtractVOI + vtkFlyingEdges3D.
fleet_add_test(test_vtk_sample_rate SOURCES test_vtk_sample_rate.cpp
  LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::ImagingCore VTK::IOImage VTK::FiltersCore)
fleet_add_test(test_vtk_filter2d SOURCES test_vtk_filter2d.cpp
  LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::IOImage VTK::FiltersCore
       VTK::FiltersGeneral VTK::ImagingCore)
# fleet::vtk::to_polydata: a core mesh shown through vtkPolyData without a copy, against
# vtkFlyingEdges3D, and its arrays' hold on the mesh.
fleet_add_test(test_mesh_polydata SOURCES test_mesh_polydata.cpp
  LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::FiltersCore)
# What a pipeline relies on besides the geometry: re-executed arrays marked modified (ranges,
# written .vtp files) and unnamed scalars left unnamed, as VTK's filters do.
fleet_add_test(test_vtk_drop_in SOURCES test_vtk_drop_in.cpp
  LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::FiltersCore VTK::IOXML)
# vtkFleetDiscreteFlyingEdges3D against vtkDiscreteFlyingEdges3D (label maps).
fleet_add_test(test_vtk_discrete SOURCES test_vtk_discrete.cpp
  LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::FiltersCore VTK::FiltersGeneral)
# VTK's own Flying Edges regression tests (their pipelines), Fleet's classes against VTK's.
find_package(VTK 9.1 QUIET COMPONENTS ImagingHybrid)
if(TARGET VTK::ImagingHybrid)
  fleet_add_test(test_vtk_regressions SOURCES test_vtk_regressions.cpp
    LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::FiltersCore VTK::FiltersGeneral
         VTK::ImagingCore VTK::ImagingHybrid VTK::IOImage)
endif()
# In a time-aware pipeline (TIME_STEPS, UPDATE_TIME_STEP), each step against vtkFlyingEdges3D.
fleet_add_test(test_vtk_time_steps SOURCES test_vtk_time_steps.cpp
  LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::FiltersCore)
