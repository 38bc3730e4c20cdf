# Grasp recognition from the data glove (thesis 4.1.1, 4.3, 4.4.2), grasp quality (4.4.4.1), and
# the neural grasp mapping with the robot hands' kinematic models (4.1.2-4.1.4).
# The human-to-robot mapping table is data: grasp_mapping.json is compiled in as a string.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/grasp_mapping.json GRASP_MAPPING_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS grasp_mapping.json)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/gen/host/grasp/grasp_mapping_data.h.tmp
  "// Generated from host/grasp/grasp_mapping.json by CMake; do not edit.\n#pragma once\nnamespace apprentice::grasp {\ninline constexpr const char* kGraspMappingJson = R\"json(${GRASP_MAPPING_JSON})json\";\n}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/gen/host/grasp/grasp_mapping_data.h.tmp
  ${CMAKE_CURRENT_BINARY_DIR}/gen/host/grasp/grasp_mapping_data.h COPYONLY)

add_library(apprentice_grasp STATIC
  grasp_type.cc recording.cc features.cc recognizer.cc hmm_recognizer.cc grasp_eval.cc
  trajectory_recognizer.cc final_posture_recognizer.cc grasp_mapping.cc evaluation.cc plot.cc
  segmentation.cc handling_segmentation.cc intention_recognizer.cc convex_hull.cc grasp_quality.cc
  robot_hand_kinematics.cc neural_grasp_map.cc)
target_include_directories(apprentice_grasp PUBLIC ${APPRENTICE_ROOT}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(apprentice_grasp PUBLIC apprentice_learning apprentice_common apprentice_host_common
  apprentice_proto_host Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs opencv_ml
  PRIVATE Qhull::qhull_r)
apprentice_warnings(apprentice_grasp)
