# A downstream project that uses an installed Fleet through its config package, as a user would.
# It is a C++17 project: what Fleet's package asks of a consumer is C++17, however Fleet itself
# is built.
cmake_minimum_required(VERSION 3.25)
project(fleet_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
find_package(fleet REQUIRED)
add_executable(consumer_core consumer_core.cpp)
target_link_libraries(consumer_core PRIVATE fleet::core)
add_executable(consumer_interactive consumer_interactive.cpp)
target_link_libraries(consumer_interactive PRIVATE fleet::interactive)
if(TARGET fleet::vtk)
  # The consumer's own VTK needs (a source) come from VTK itself; fleet::vtk brings the rest.
  find_package(VTK REQUIRED COMPONENTS CommonCore ImagingCore)
  add_executable(consumer_vtk consumer_vtk.cpp)
  target_link_libraries(consumer_vtk PRIVATE fleet::vtk VTK::ImagingCore)
  # A VTK filter author's file with vtkSMPTools.h, both filters and the core (static_assert on
  # __cplusplus: a C++20 requirement in Fleet's interface would fail it).
  add_executable(consumer_cxx17 consumer_cxx17.cpp)
  target_link_libraries(consumer_cxx17 PRIVATE fleet::vtk VTK::CommonCore VTK::ImagingCore)
endif()
