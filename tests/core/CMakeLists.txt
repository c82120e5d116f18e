# The core's output buffers (fleet/mesh.h, src/core/mesh.cpp): growth, huge pages, and the cache
# of freed large blocks whose pages serve later blocks.
fleet_add_test(test_buffers SOURCES test_buffers.cpp)
# The value range of a view (src/core/value_range.h), parallel, against a serial scan.
fleet_add_test(test_value_range SOURCES test_value_range.cpp LIBS fleet_test_support)
target_include_directories(test_value_range PRIVATE ${PROJECT_SOURCE_DIR}/src)
