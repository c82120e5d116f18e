fleet_add_test(test_pieces SOURCES test_pieces.cpp LIBS fleet::data_gen)
