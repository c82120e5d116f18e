# Interactive mode (fleet/interactive.h): strided and averaged levels against explicitly built
# volumes, row min/max skipping, cancellation, ordering, backends and the frame budget.
fleet_add_test(test_interactive SOURCES test_interactive.cpp LIBS fleet::data_gen)
# The frame budget's choice among levels from their costs (src/interactive/budget_choice.h).
fleet_add_test(test_budget_choice SOURCES test_budget_choice.cpp)
target_include_directories(test_budget_choice PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The session's parts alone: its mesh pool and its cost model (src/interactive/).
fleet_add_test(test_mesh_pool SOURCES test_mesh_pool.cpp)
target_include_directories(test_mesh_pool PRIVATE ${PROJECT_SOURCE_DIR}/src)
fleet_add_test(test_cost_model SOURCES test_cost_model.cpp)
target_include_directories(test_cost_model PRIVATE ${PROJECT_SOURCE_DIR}/src)
# Interactive slices (fleet/slice_session.h) against direct fleet::cut_plane calls.
fleet_add_test(test_slice_session SOURCES test_slice_session.cpp LIBS fleet::data_gen)
# Series playback (fleet/playback.h): each result against a single extraction of its step, the
# prefetch and its budget, loader failures, the frame budget, every backend.
fleet_add_test(test_playback SOURCES test_playback.cpp)
