pointing_add_test(common_test SOURCES atomic_file_test.cpp stats_test.cpp cli_test.cpp
  yaml_reader_test.cpp yaml_fields_test.cpp
  LIBS pointing::common Boost::program_options)
