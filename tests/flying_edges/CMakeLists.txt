fleet_add_test(test_fe3d_core SOURCES test_fe3d_core.cpp LIBS fleet_test_support)
# The core's internal instruction-set switch (src/flying_edges/isa.h) is tested directly.
target_include_directories(test_fe3d_core PRIVATE ${PROJECT_SOURCE_DIR}/src)
fleet_add_test(test_fe2d_core SOURCES test_fe2d_core.cpp LIBS fleet_test_support)
target_include_directories(test_fe2d_core PRIVATE ${PROJECT_SOURCE_DIR}/src)
