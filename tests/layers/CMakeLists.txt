# The layer check (cmake/check_layers.cmake): the real tree passes it, and a fixture whose
# includes run against the layer order fails it, naming each offending include.
add_test(NAME layers.tree_follows_the_order
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
add_test(NAME layers.check_refuses_includes_against_the_order
  COMMAND ${CMAKE_COMMAND} -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/fixture
          -DCHECK=${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
