# Interactive mode (fleet/interactive.h): strided and averaged levels against explicitly built
# volumes, row min/max skipping, cancellation, ordering, backends and the frame budget.
fleet_add_test(test_interactive SOURCES test_interactive.cpp LIBS fleet::data_gen)
