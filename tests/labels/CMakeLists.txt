# Every backend and thread count against the sequential backend, bitwise, without VTK (so that
# the thread-sanitizer build runs the label core's parallel passes).
fleet_add_test(test_label_threads SOURCES test_label_threads.cpp LIBS fleet::data_gen)
# label_surfaces (src/labels): per label, the triangles of vtkDiscreteFlyingEdges3D and
# vtkDiscreteMarchingCubes; closed, oriented surfaces; determinism; hostile label maps.
if(FLEET_HAVE_VTK)
  fleet_add_test(test_label_surfaces SOURCES test_label_surfaces.cpp
    LIBS fleet::data_gen fleet_test_support VTK::CommonDataModel VTK::FiltersCore
         VTK::FiltersGeneral VTK::IOImage)
endif()
# The shared-boundary form: brute force over the voxels, vtkDiscreteFlyingEdges3D per label, the
# VTK filter's BoundaryLabels.
if(FLEET_HAVE_VTK)
  fleet_add_test(test_label_shared SOURCES test_label_shared.cpp
    LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::CommonDataModel VTK::FiltersCore
         VTK::FiltersGeneral)
endif()
# label_contours_2d and vtkFleetDiscreteFlyingEdges2D against vtkDiscreteFlyingEdges2D.
if(FLEET_HAVE_VTK)
  fleet_add_test(test_label_contours_2d SOURCES test_label_contours_2d.cpp
    LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::CommonDataModel VTK::FiltersCore
         VTK::FiltersGeneral)
endif()
