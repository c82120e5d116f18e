fleet_add_test(test_fe3d_core SOURCES test_fe3d_core.cpp LIBS fleet_test_support)
# The core's internal instruction-set switch (src/flying_edges/isa.h) is tested directly.
target_include_directories(test_fe3d_core PRIVATE ${PROJECT_SOURCE_DIR}/src)
fleet_add_test(test_fe2d_core SOURCES test_fe2d_core.cpp LIBS fleet_test_support)
target_include_directories(test_fe2d_core PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The passes run alone (src/flying_edges/fe_pass_bench.h, for bench_flying_edges).
fleet_add_test(test_fe_pass_bench SOURCES test_fe_pass_bench.cpp)
target_include_directories(test_fe_pass_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
# prepare_first_extraction: memory stocked on a thread of its own for the first extraction.
fleet_add_test(test_first_call SOURCES test_first_call.cpp)
if(FLEET_HAVE_VTK)
  # The core's triangles are VTK's: its case table against vtkMarchingCubesTriangleCases, its
  # output against vtkMarchingCubes and vtkFlyingEdges3D.
  fleet_add_test(test_fe3d_vtk_triangles SOURCES test_fe3d_vtk_triangles.cpp
    LIBS fleet::data_gen fleet_test_support VTK::CommonDataModel VTK::FiltersCore VTK::IOImage)
  target_include_directories(test_fe3d_vtk_triangles PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # The generator of src/flying_edges/vtk_triangle_cases.inc (scripts/gen_case_tables), and a
  # check that the committed file is what it writes from this VTK.
  add_executable(fleet_gen_case_tables ${PROJECT_SOURCE_DIR}/scripts/gen_case_tables/gen_case_tables.cpp)
  target_link_libraries(fleet_gen_case_tables PRIVATE VTK::CommonDataModel fleet_build_flags)
  add_test(NAME flying_edges.vtk_triangle_cases_current
    COMMAND fleet_gen_case_tables --check ${PROJECT_SOURCE_DIR}/src/flying_edges/vtk_triangle_cases.inc)
endif()
# The changed-rows path against full extractions (and the instruction-set copies through isa.h).
fleet_add_test(test_changed_rows SOURCES test_changed_rows.cpp)
target_include_directories(test_changed_rows PRIVATE ${PROJECT_SOURCE_DIR}/src)
