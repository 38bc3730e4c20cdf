apprentice_test(learning_tests SOURCES hmm_test.cc codebook_test.cc LIBS apprentice_learning)
