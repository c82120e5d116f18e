# Tests of fleet::data_gen. Self-contained: needs only the fleet::data_gen target and GoogleTest.
# The wavelet is checked against vtkRTAnalyticSource when VTK is enabled.
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

add_executable(test_data_gen test_data_gen.cpp)
target_link_libraries(test_data_gen PRIVATE fleet::data_gen GTest::gtest_main)
if(TARGET fleet_build_flags)
  target_link_libraries(test_data_gen PRIVATE fleet_build_flags)
endif()

if(FLEET_HAVE_VTK)
  target_sources(test_data_gen PRIVATE test_data_gen_vtk.cpp)
  target_link_libraries(test_data_gen PRIVATE
    VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::ImagingCore)
  vtk_module_autoinit(TARGETS test_data_gen
    MODULES VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::ImagingCore)
endif()

gtest_discover_tests(test_data_gen
  DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "${FLEET_TEST_ENVIRONMENT}")
