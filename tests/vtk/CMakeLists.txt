# The VTK filters against VTK's own filters.
fleet_add_test(test_vtk_filter SOURCES test_vtk_filter.cpp
  LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::IOImage VTK::FiltersCore)
fleet_add_test(test_vtk_filter2d SOURCES test_vtk_filter2d.cpp
  LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::IOImage VTK::FiltersCore
       VTK::FiltersGeneral VTK::ImagingCore)
