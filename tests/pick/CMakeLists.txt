# Ray picking on the isosurface, a label map's surfaces and a plane (include/fleet/pick.h, src/pick/): against a
# brute-force intersection of the ray with every triangle flying_edges_3d extracts.
fleet_add_test(test_pick_surface SOURCES test_pick_surface.cpp LIBS fleet::data_gen fleet_test_support)
# On a label map's surfaces: against every triangle label_surfaces extracts.
fleet_add_test(test_pick_labels SOURCES test_pick_labels.cpp LIBS fleet::data_gen fleet_test_support)
# Against vtkCellPicker (a renderer is needed for it, never rendered): with VTK's OpenGL classes.
if(FLEET_HAVE_VTK AND FLEET_HAVE_RENDER)
  fleet_add_test(test_pick_vtk SOURCES test_pick_vtk.cpp
    LIBS fleet::vtk fleet::data_gen fleet_test_support VTK::IOImage VTK::FiltersGeneral VTK::RenderingCore
         VTK::RenderingOpenGL2)
  vtk_module_autoinit(TARGETS test_pick_vtk MODULES VTK::RenderingOpenGL2)
endif()
