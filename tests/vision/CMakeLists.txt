apprentice_test(vision_histogram_tests
  SOURCES descriptors_test.cc cluster_scheme_test.cc cooccurrence_histogram_test.cc detector_test.cc
  LIBS apprentice_vision)
apprentice_test(vision_verification_tests
  SOURCES sift_verifier_test.cc
  LIBS apprentice_vision)
