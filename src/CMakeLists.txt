# Fleet's layers, one target each, linked in one direction only:
#
#   fleet::smp  <-  fleet::core  <-  fleet::interactive, fleet::distributed  <-  adapters
#
# fleet::smp is the SMP layer (src/smp); fleet::core the contouring core on raw arrays (volumes,
# meshes and buffers in src/core; Flying Edges 2D/3D and row_minmax in src/flying_edges);
# fleet::interactive the interactive mode (src/interactive); fleet::distributed the pieces of a
# volume (src/distributed). Their public headers include no VTK, TBB, OpenMP or MPI. The
# adapters (VTK, I/O, rendering, the command lines, MPI) sit on top. The build checks every
# include of every layer against this order before it compiles anything (cmake/FleetLayers.cmake).
include(FleetLayers)

if(NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  message(FATAL_ERROR "Fleet's core is written for x86-64 (SSE2 baseline, AVX2 and AVX-512 at run time)")
endif()


# --- fleet::smp: parallel_for, reduce and scan over the backends compiled in ------------------
fleet_library(fleet_smp EXPORT smp OUTPUT fleet_smp SOURCES smp/dispatch.cpp smp/sequential.cpp)
if(FLEET_HAVE_OPENMP)
  target_sources(fleet_smp PRIVATE smp/openmp.cpp)
  target_link_libraries(fleet_smp PRIVATE OpenMP::OpenMP_CXX)
endif()
if(FLEET_HAVE_TBB)
  target_sources(fleet_smp PRIVATE smp/tbb.cpp)
  target_link_libraries(fleet_smp PRIVATE TBB::tbb)
endif()
target_compile_definitions(fleet_smp PRIVATE
  FLEET_HAVE_OPENMP=${FLEET_HAVE_OPENMP} FLEET_HAVE_TBB=${FLEET_HAVE_TBB})
if(FLEET_SANITIZER STREQUAL "thread")
  # The backend glue is built like the runtimes it drives (libgomp, libtbb): without TSan. The
  # dispatcher annotates the fork and join edges for it (src/smp/dispatch.cpp).
  set_source_files_properties(smp/openmp.cpp smp/tbb.cpp PROPERTIES
    COMPILE_OPTIONS -fno-sanitize=thread)
endif()

# --- fleet::core: volume views, meshes, Flying Edges 2D/3D, row_minmax -------------------------
fleet_library(fleet_core EXPORT core OUTPUT fleet SOURCES
  core/value_range.cpp
  core/version.cpp
  core/volume.cpp
  core/memory_blocks.cpp
  core/mesh.cpp
  core/memory_limit.cpp
  core/point_arrays.cpp
  flying_edges/case_tables.cpp
  flying_edges/isa.cpp
  flying_edges/flying_edges_2d.cpp
  flying_edges/first_call.cpp
  flying_edges/flying_edges_3d.cpp
  flying_edges/changed_rows.cpp
  flying_edges/row_minmax.cpp
  flying_edges/grid_geometry.cpp
  labels/label_surfaces.cpp
  flying_edges/fe_isa_generic.cpp
  slice/plane_cut.cpp
  slice/cut_cases.cpp
  slice/cut_pass0_bands.cpp
  slice/cut_pass1_classify.cpp
  slice/cut_pass2_count.cpp
  slice/cut_pass4_triangles.cpp
  pick/pick_surface.cpp
  pick/pick_plane.cpp
  pick/pick_labels.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(fleet_core PUBLIC fleet_smp PRIVATE Threads::Threads)
# The AVX2 and AVX-512 copies rely on GCC's target pragma; other compilers (clang, for the fuzz
# build) get the baseline copy only. No -march flag: the library runs on any x86-64.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_sources(fleet_core PRIVATE flying_edges/fe_isa_avx2.cpp flying_edges/fe_isa_avx512.cpp)
  set(FLEET_AVX2_PATH 1)
else()
  set(FLEET_AVX2_PATH 0)
endif()
# std::sqrt sets errno on a negative argument: without -fno-math-errno every normal's square root
# carries a test and a call that cannot be taken (lengths are never negative).
set_source_files_properties(flying_edges/fe_isa_generic.cpp flying_edges/fe_isa_avx2.cpp
                            flying_edges/fe_isa_avx512.cpp
                            PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_compile_definitions(fleet_core PRIVATE
  FLEET_HAVE_AVX2_PATH=${FLEET_AVX2_PATH} FLEET_VERSION_STRING="${PROJECT_VERSION}")

# --- fleet::interactive: low-resolution views, the pyramid, progressive sessions, the budget ----
fleet_library(fleet_interactive EXPORT interactive OUTPUT fleet_interactive SOURCES
  interactive/lowres.cpp
  interactive/mesh_pool.cpp
  interactive/budget_choice.cpp
  interactive/cost_model.cpp
  interactive/progressive.cpp
  interactive/slice_session.cpp
  interactive/playback.cpp
)
target_link_libraries(fleet_interactive PUBLIC fleet_core PRIVATE Threads::Threads)

# --- fleet::distributed: decomposition, per-piece contouring with ownership, welding (no MPI) ---
fleet_library(fleet_distributed EXPORT distributed OUTPUT fleet_distributed SOURCES
  distributed/pieces.cpp)
target_link_libraries(fleet_distributed PUBLIC fleet_core)

# --- adapters ---------------------------------------------------------------------------------
if(FLEET_HAVE_VTK)
  add_subdirectory(vtk)
endif()
if(FLEET_HAVE_RENDER)
  add_subdirectory(render)
endif()
# The fleet command's modules (its commands, OpenVDB's I/O), loaded on demand: beside the fleet
# executable in the build tree, in <libdir>/fleet once installed.
set(FLEET_COMMAND_MODULE_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR}/cli)
set(FLEET_COMMAND_MODULE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/fleet CACHE INTERNAL "")
add_subdirectory(io)
add_subdirectory(cli)
if(FLEET_HAVE_MPI)
  add_subdirectory(mpi)
endif()
