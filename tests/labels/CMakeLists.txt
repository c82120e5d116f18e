# label_surfaces (src/labels): per label, the triangles of vtkDiscreteFlyingEdges3D and
# vtkDiscreteMarchingCubes; closed, oriented surfaces; determinism; hostile label maps.
if(FLEET_HAVE_VTK)
  fleet_add_test(test_label_surfaces SOURCES test_label_surfaces.cpp
    LIBS fleet::data_gen fleet_test_support VTK::CommonDataModel VTK::FiltersCore
         VTK::FiltersGeneral VTK::IOImage)
endif()
