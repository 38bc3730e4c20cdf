apprentice_test(grasp_tests
  SOURCES features_test.cc recording_test.cc mapping_test.cc human_hand_test.cc
          recognizer_test.cc evaluation_test.cc
  LIBS apprentice_grasp apprentice_sim_human_hand)
