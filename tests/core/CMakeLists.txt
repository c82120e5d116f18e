# The core's output buffers (fleet/mesh.h, src/core/mesh.cpp): growth, huge pages, and the cache
# of freed large blocks whose pages serve later blocks.
fleet_add_test(test_buffers SOURCES test_buffers.cpp)
