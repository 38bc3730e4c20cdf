apprentice_test(common_tests SOURCES files_test.cc LIBS apprentice_common)
