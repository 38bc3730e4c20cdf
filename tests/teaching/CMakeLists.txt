# Teaching by demonstration: scripts and the teaching experiment's moves (fast); a recorded
# demonstration on apprentice-firmware with ground truth refused, observed by glove and camera.
apprentice_test(teaching_tests SOURCES teaching_script_test.cc LIBS apprentice_teaching)
