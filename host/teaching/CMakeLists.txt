# Teaching by demonstration: the person's script, recording and observing a demonstration
# (glove and scene camera), and the teaching experiment of section 5.5.4.2.
add_library(apprentice_teaching STATIC teaching_script.cc demonstration_recording.cc teaching_experiment.cc)
target_include_directories(apprentice_teaching PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_teaching PUBLIC apprentice_robot apprentice_grasp apprentice_task_robot
  apprentice_task apprentice_vision apprentice_link_host apprentice_common apprentice_proto_host
  opencv_core opencv_imgcodecs Eigen3::Eigen)
apprentice_warnings(apprentice_teaching)
