pointing_add_test(dataset_test SOURCES format_test.cpp LIBS pointing::dataset)
