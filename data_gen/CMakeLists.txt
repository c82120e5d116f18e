# fleet::data_gen: synthetic volumes (analytic fields, noise, a CT phantom, the 256 cube cases)
# for the tests, the benchmarks and the command line. Depends on fleet::core only (the volume
# types and the SMP layer); no VTK.
add_library(fleet_data_gen STATIC
  src/field_kind.cpp
  src/make_field.cpp
  src/volume.cpp
  src/mri.cpp
  src/sphere.cpp
  src/gyroid.cpp
  src/tangle.cpp
  src/wavelet.cpp
  src/marschner_lobb.cpp
  src/noise.cpp
  src/shepp_logan.cpp
  src/voronoi.cpp
)
add_library(fleet::data_gen ALIAS fleet_data_gen)
set_target_properties(fleet_data_gen PROPERTIES EXPORT_NAME data_gen)
target_compile_features(fleet_data_gen PUBLIC cxx_std_20)
target_include_directories(fleet_data_gen
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fleet_data_gen PUBLIC fleet::core)
if(TARGET fleet_build_flags)
  target_link_libraries(fleet_data_gen PRIVATE $<BUILD_INTERFACE:fleet_build_flags>)
endif()
