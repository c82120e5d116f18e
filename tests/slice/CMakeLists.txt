# The plane cut (fleet/plane_cut.h): the core alone (analytic cuts, determinism, bad input), and
# against vtkFlyingEdgesPlaneCutter and vtkCutter.
fleet_add_test(test_plane_cut_core SOURCES test_plane_cut_core.cpp LIBS fleet::data_gen fleet_test_support)
if(FLEET_HAVE_VTK)
  fleet_add_test(test_plane_cut_vtk SOURCES test_plane_cut_vtk.cpp
    LIBS fleet::data_gen fleet_test_support VTK::CommonDataModel VTK::FiltersCore VTK::IOImage)
endif()
if(FLEET_HAVE_VTK)
  # vtkFleetFlyingEdgesPlaneCutter in a pipeline against vtkFlyingEdgesPlaneCutter.
  fleet_add_test(test_plane_cut_filter SOURCES test_plane_cut_filter.cpp
    LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::FiltersCore VTK::ImagingCore VTK::IOImage)
endif()
