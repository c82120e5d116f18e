# Fleet's benchmarks (Google Benchmark). Each takes the thread count as a named argument and
# reports items and bytes processed; comparisons with VTK run in the same process on the same
# data at the same thread count. What the programs share is in bench_util.h (their command
# lines on CLI11 through fleet_cli_options, statistics, timing, tables) and bench_vtk.h.

# fleet_add_benchmark(<name> SOURCES <file>... [LIBS <target>...])
# Builds executable <name> linked with benchmark::benchmark, fleet::core, fleet_build_flags and
# LIBS; with VTK available it also gets FLEET_HAVE_VTK=1, VTK::CommonCore and the vtkSMPTools
# shim (vtk_smp_shim.h).
function(fleet_add_benchmark name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBS")
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark fleet::core fleet_build_flags
    ${arg_LIBS})
  target_compile_definitions(${name} PRIVATE FLEET_HAVE_VTK=${FLEET_HAVE_VTK})
  if(FLEET_HAVE_VTK)
    target_link_libraries(${name} PRIVATE fleet_bench_vtk_smp VTK::CommonCore)
  endif()
endfunction()

# vtkSMPTools behind a type-erased function, compiled as C++17 because VTK 9.1's vtkSMPTools.h
# does not compile as C++20 (see vtk_smp_shim.h). It needs nothing of Fleet's.
if(FLEET_HAVE_VTK)
  add_library(fleet_bench_vtk_smp STATIC vtk_smp_shim.cpp)
  set_target_properties(fleet_bench_vtk_smp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_include_directories(fleet_bench_vtk_smp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fleet_bench_vtk_smp PRIVATE VTK::CommonCore fleet_build_flags)
endif()

# The SMP layer: per-call overhead, and scaling of parallel_for and exclusive_scan, on every Fleet
# backend beside vtkSMPTools (TBB and STDThread).
fleet_add_benchmark(bench_smp SOURCES bench_smp.cpp)

# The contouring benchmarks go here, each guarded so the tree builds before they exist:
#   bench_flying_edges.cpp  per-pass and whole-filter microbenchmarks of the core
#   bench_compare.cpp       Fleet vs vtkFlyingEdges3D / OpenVDB on the same volumes
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_flying_edges.cpp)
  fleet_add_benchmark(bench_flying_edges SOURCES bench_flying_edges.cpp
    LIBS fleet::data_gen fleet_cli_options)
  # Each pass alone goes through the core's internal entry point for it
  # (src/flying_edges/fe_pass_bench.h), which fleet::core builds but does not install.
  target_include_directories(bench_flying_edges PRIVATE ${PROJECT_SOURCE_DIR}/src)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_compare.cpp)
  fleet_add_benchmark(bench_compare SOURCES bench_compare.cpp)
endif()

# vtkFleetFlyingEdges3D against vtkFlyingEdges3D on the issue's volumes (a driver, not Google
# Benchmark: the two filters' runs are interleaved and reported as medians and ratios).
if(FLEET_HAVE_VTK)
  add_executable(bench_fe3d_vs_vtk fe3d_vs_vtk.cpp)
  target_link_libraries(bench_fe3d_vs_vtk PRIVATE fleet_cli_options fleet::vtk fleet::data_gen fleet_bench_vtk_smp
    VTK::IOImage VTK::FiltersCore fleet_build_flags)
endif()

# label_surfaces against VTK's discrete filters on Voronoi label maps (a driver, medians).
if(FLEET_HAVE_VTK)
  add_executable(bench_labels_vs_vtk labels_vs_vtk.cpp)
  target_link_libraries(bench_labels_vs_vtk PRIVATE fleet_cli_options fleet::data_gen fleet_bench_vtk_smp
    VTK::FiltersGeneral VTK::CommonDataModel VTK::IOImage fleet_build_flags)
  # tests/support/vtk_image.h: a volume as a vtkImageData and back, as the tests make them.
  target_include_directories(bench_labels_vs_vtk PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endif()

# Every method on one volume (issue 5's comparison driver): Fleet, VTK's contouring filters and
# OpenVDB, with the memory floors.
if(FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  add_executable(bench_compare_methods compare_methods.cpp)
  target_link_libraries(bench_compare_methods PRIVATE fleet_cli_options fleet::vtk fleet::data_gen fleet_io fleet_io_vdb_objects fleet_bench_vtk_smp
    VTK::FiltersCore OpenVDB::openvdb fleet_build_flags)
  # The conversion of a file's samples to float32 uses the core's type dispatch
  # (src/core/scalar_dispatch.h), an internal header.
  target_include_directories(bench_compare_methods PRIVATE ${PROJECT_SOURCE_DIR}/src)
endif()

# Interactive mode (issue 6): low-resolution latency, scrubbing and the frame budget, beside
# vtkExtractVOI + vtkFlyingEdges3D (a driver with medians, like bench_fe3d_vs_vtk).
if(FLEET_HAVE_VTK AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_interactive.cpp)
  add_executable(bench_interactive bench_interactive.cpp)
  target_link_libraries(bench_interactive PRIVATE fleet_cli_options fleet::vtk fleet::data_gen fleet_bench_vtk_smp
    VTK::ImagingCore VTK::IOImage VTK::FiltersCore fleet_build_flags)
endif()

# The machine itself: how long compute-only threads go without running (a host's CPU cap, other
# processes), to read the interactive benchmark's worst steps against (docs/perf/machine.md).
find_package(Threads REQUIRED)
add_executable(bench_machine_stalls machine_stalls.cpp)
target_link_libraries(bench_machine_stalls PRIVATE fleet_cli_options Threads::Threads
  fleet_build_flags)

# vtkFleetFlyingEdges2D against vtkFlyingEdges2D and vtkMarchingSquares (issue 4's table).
if(FLEET_HAVE_VTK)
  add_executable(bench_fe2d_vs_vtk fe2d_vs_vtk.cpp)
  target_link_libraries(bench_fe2d_vs_vtk PRIVATE fleet_cli_options fleet::vtk fleet::data_gen fleet_bench_vtk_smp
    VTK::FiltersCore fleet_build_flags)
endif()

# Pieces of a volume too big for one machine (fleet/distributed.h), generated and contoured one
# at a time: what one rank of a distributed run does (docs/distributed.md).
add_executable(bench_pieces bench_pieces.cpp)
target_link_libraries(bench_pieces PRIVATE fleet_cli_options fleet::distributed fleet::data_gen
  fleet_build_flags)

# fleet::cut_plane against vtkFlyingEdgesPlaneCutter and vtkCutter (issue 32's table; a driver).
if(FLEET_HAVE_VTK)
  add_executable(bench_plane_cut_vs_vtk plane_cut_vs_vtk.cpp)
  target_link_libraries(bench_plane_cut_vs_vtk PRIVATE fleet_cli_options fleet::data_gen fleet_bench_vtk_smp
    VTK::FiltersCore VTK::CommonDataModel fleet_build_flags)
endif()

# fleet::pick_surface against vtkCellPicker with a static cell locator (a driver, medians);
# vtkCellPicker needs a renderer (never rendered): VTK's OpenGL classes.
if(FLEET_HAVE_VTK AND FLEET_HAVE_RENDER)
  add_executable(bench_pick_vs_vtk pick_vs_vtk.cpp)
  target_link_libraries(bench_pick_vs_vtk PRIVATE fleet_cli_options fleet::vtk fleet::data_gen
    fleet_bench_vtk_smp VTK::RenderingCore VTK::RenderingOpenGL2 fleet_build_flags)
  vtk_module_autoinit(TARGETS bench_pick_vs_vtk MODULES VTK::RenderingOpenGL2)
  # fleet::pick_labels against vtkCellPicker on vtkDiscreteFlyingEdges3D's surfaces.
  add_executable(bench_pick_labels_vs_vtk pick_labels_vs_vtk.cpp)
  target_link_libraries(bench_pick_labels_vs_vtk PRIVATE fleet_cli_options fleet::vtk
    fleet::data_gen fleet_bench_vtk_smp VTK::FiltersGeneral VTK::RenderingCore
    VTK::RenderingOpenGL2 fleet_build_flags)
  vtk_module_autoinit(TARGETS bench_pick_labels_vs_vtk MODULES VTK::RenderingOpenGL2)
endif()

# Interactive slices (fleet/slice_session.h): a plane swept one request a frame under the frame
# budget, beside direct fleet::cut_plane calls (a driver, medians and worst steps).
add_executable(bench_slice_session bench_slice_session.cpp)
target_link_libraries(bench_slice_session PRIVATE fleet_cli_options fleet::interactive
  fleet::data_gen fleet_build_flags)

# A series of volumes (issue 33): Fleet from memory, from .vti files (the series reader, the
# playback session's prefetch) against vtkXMLImageDataReader + vtkFlyingEdges3D per step.
if(FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB AND TARGET fleet_io)
  add_executable(bench_series series.cpp)
  target_link_libraries(bench_series PRIVATE fleet_cli_options fleet::interactive fleet_io
    fleet_io_vdb_objects
    fleet_bench_vtk_smp VTK::IOXML VTK::FiltersCore fleet_build_flags)
endif()

# The changed-rows path against full extractions, and in a playback session (issue 33).
add_executable(bench_changed_rows changed_rows.cpp)
target_link_libraries(bench_changed_rows PRIVATE fleet_cli_options fleet::interactive fleet_build_flags)

# The first extraction in a fresh process against the warm one (a driver that runs itself once
# per sample; cold_call.cpp).
if(TARGET fleet_io AND FLEET_HAVE_VTK AND FLEET_HAVE_OPENVDB)
  add_executable(bench_cold_call cold_call.cpp)
  target_link_libraries(bench_cold_call PRIVATE fleet_cli_options fleet::data_gen fleet_io
    fleet_build_flags)
endif()
