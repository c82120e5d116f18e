# fleet_layer_check: runs cmake/check_layers.cmake over the layered sources whenever one of them
# changes, before any of Fleet's libraries compiles (fleet_library adds the dependency), so an
# include against the layer order fails the build.
file(GLOB_RECURSE _fleet_layered_files CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/*.h ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.cxx
  ${PROJECT_SOURCE_DIR}/include/fleet/*.h
  ${PROJECT_SOURCE_DIR}/data_gen/*.h ${PROJECT_SOURCE_DIR}/data_gen/*.cpp)
set(_fleet_layer_stamp ${PROJECT_BINARY_DIR}/fleet_layer_check.stamp)
add_custom_command(OUTPUT ${_fleet_layer_stamp}
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DSTAMP=${_fleet_layer_stamp}
          -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  DEPENDS ${_fleet_layered_files} ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "Checking the includes against Fleet's layer order"
  VERBATIM)
add_custom_target(fleet_layer_check DEPENDS ${_fleet_layer_stamp})

# fleet_library(<name> EXPORT <export name> OUTPUT <file name> SOURCES <file>...)
# One of Fleet's libraries (a layer or an adapter), target fleet::<export name>: public headers
# in include/, private ones found from src/, the house's warnings, and the layer check before it
# compiles. Fleet's own sources are C++20; its public headers are C++17, and that is all a
# consumer is asked for (a VTK 9.1 filter that includes vtkSMPTools.h cannot build as C++20).
function(fleet_library name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "EXPORT;OUTPUT" "SOURCES")
  add_library(${name} ${arg_SOURCES})
  add_library(fleet::${arg_EXPORT} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${arg_EXPORT} OUTPUT_NAME ${arg_OUTPUT})
  target_compile_features(${name} PRIVATE cxx_std_20 INTERFACE cxx_std_17)
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:fleet_build_flags>)
  add_dependencies(${name} fleet_layer_check)
endfunction()
