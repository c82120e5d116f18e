# fleet_layer_check: runs cmake/check_layers.cmake over the layered sources whenever one of them
# changes, before any layer library compiles (fleet_layer_library adds the dependency), so an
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
