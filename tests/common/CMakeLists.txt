shoal_add_test(shoal_common_tests
  SOURCES random_test.cc atomic_file_test.cc error_test.cc number_format_test.cc atomic_file_writer_test.cc
  LIBS shoal_common)
