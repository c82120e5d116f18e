# Interactive mode (fleet/interactive.h): strided and averaged levels against explicitly built
# volumes, row min/max skipping, cancellation, ordering, backends and the frame budget.
fleet_add_test(test_interactive SOURCES test_interactive.cpp LIBS fleet::data_gen)
fleet_add_test(test_value_index SOURCES test_value_index.cpp LIBS fleet::data_gen)
