# fleet::core: the SMP layer and the contouring core, on raw arrays. Its public headers include
# no VTK, TBB or OpenMP; those are private link dependencies.
add_library(fleet_core
  smp/dispatch.cpp
  smp/sequential.cpp
  core/value_range.cpp
  core/version.cpp
  core/volume.cpp
  core/mesh.cpp
  core/memory_limit.cpp
  flying_edges/case_tables.cpp
  flying_edges/flying_edges_2d.cpp
  flying_edges/flying_edges_3d.cpp
  flying_edges/fe_isa_generic.cpp
  distributed/pieces.cpp
)
# The AVX2 and AVX-512 copies rely on GCC's target pragma; other compilers (clang, for the fuzz
# build) get the baseline copy only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_sources(fleet_core PRIVATE flying_edges/fe_isa_avx2.cpp flying_edges/fe_isa_avx512.cpp)
  set(FLEET_AVX2_PATH 1)
else()
  set(FLEET_AVX2_PATH 0)
endif()
# The contouring core is compiled for baseline x86-64 and, in fe_isa_avx2.cpp and
# fe_isa_avx512.cpp, for AVX2 and AVX-512 (by a target pragma inside each), and picks at run
# time. No -march flag: the library runs anywhere.
# std::sqrt sets errno on a negative argument: without -fno-math-errno every square root of a
# normal carries a test and a call that cannot be taken (lengths are never negative); the results
# are the same IEEE square roots either way.
set_source_files_properties(flying_edges/fe_isa_generic.cpp flying_edges/fe_isa_avx2.cpp
                            flying_edges/fe_isa_avx512.cpp
                            PROPERTIES COMPILE_OPTIONS -fno-math-errno)
if(NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  message(FATAL_ERROR "Fleet's core is written for x86-64 (SSE2 baseline, AVX2 and AVX-512 at run time)")
endif()
if(FLEET_HAVE_OPENMP)
  target_sources(fleet_core PRIVATE smp/openmp.cpp)
  target_link_libraries(fleet_core PRIVATE OpenMP::OpenMP_CXX)
endif()
if(FLEET_HAVE_TBB)
  target_sources(fleet_core PRIVATE smp/tbb.cpp)
  target_link_libraries(fleet_core PRIVATE TBB::tbb)
endif()
if(FLEET_SANITIZER STREQUAL "thread")
  # The backend glue is built like the runtimes it drives (libgomp, libtbb): without TSan. The
  # dispatcher annotates the fork and join edges for it (src/smp/dispatch.cpp).
  set_source_files_properties(smp/openmp.cpp smp/tbb.cpp PROPERTIES
    COMPILE_OPTIONS -fno-sanitize=thread)
endif()
add_library(fleet::core ALIAS fleet_core)
set_target_properties(fleet_core PROPERTIES EXPORT_NAME core OUTPUT_NAME fleet)
target_compile_features(fleet_core PUBLIC cxx_std_20)
target_include_directories(fleet_core
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fleet_core PRIVATE
  FLEET_HAVE_OPENMP=${FLEET_HAVE_OPENMP} FLEET_HAVE_TBB=${FLEET_HAVE_TBB} FLEET_HAVE_AVX2_PATH=${FLEET_AVX2_PATH}
  FLEET_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(fleet_core PRIVATE $<BUILD_INTERFACE:fleet_build_flags>)
add_subdirectory(interactive)

if(FLEET_HAVE_VTK AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vtk/CMakeLists.txt)
  add_subdirectory(vtk)
endif()
if(FLEET_HAVE_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
add_subdirectory(io)
add_subdirectory(cli)
if(FLEET_HAVE_MPI)
  add_subdirectory(mpi)
endif()
