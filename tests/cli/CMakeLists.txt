apprentice_test(cli_tests SOURCES cli_test.cc LIBS apprentice_common)
add_dependencies(cli_tests apprentice apprentice-firmware)
