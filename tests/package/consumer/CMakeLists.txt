# A downstream project that uses an installed Fleet through its config package, as a user would.
cmake_minimum_required(VERSION 3.25)
project(fleet_consumer LANGUAGES CXX)
find_package(fleet REQUIRED)
add_executable(consumer_core consumer_core.cpp)
target_link_libraries(consumer_core PRIVATE fleet::core)
add_executable(consumer_interactive consumer_interactive.cpp)
target_link_libraries(consumer_interactive PRIVATE fleet::interactive)
if(TARGET fleet::vtk)
  # The consumer's own VTK needs (a source) come from VTK itself; fleet::vtk brings the rest.
  find_package(VTK REQUIRED COMPONENTS ImagingCore)
  add_executable(consumer_vtk consumer_vtk.cpp)
  target_link_libraries(consumer_vtk PRIVATE fleet::vtk VTK::ImagingCore)
endif()
