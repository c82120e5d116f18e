fleet_add_test(test_fe3d_core SOURCES test_fe3d_core.cpp LIBS fleet_test_support)
# The core's internal instruction-set switch (src/flying_edges/isa.h) is tested directly.
target_include_directories(test_fe3d_core PRIVATE ${PROJECT_SOURCE_DIR}/src)
fleet_add_test(test_fe2d_core SOURCES test_fe2d_core.cpp LIBS fleet_test_support)
target_include_directories(test_fe2d_core PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The passes run alone (src/flying_edges/fe_pass_bench.h, for bench_flying_edges).
fleet_add_test(test_fe_pass_bench SOURCES test_fe_pass_bench.cpp)
target_include_directories(test_fe_pass_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
