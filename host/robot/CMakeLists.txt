# Host-side robot operations over the link: the simulator process, motions with completion,
# table-top pick and place, the demo, and the simulator's cameras as vision::Camera.
add_library(apprentice_robot STATIC sim_process.cc robot.cc arm_kinematics.cc pick_place.cc demo.cc model_upload.cc
  sim_camera.cc camera_setup.cc object_teaching.cc vision_pick_place.cc vision_setup.cc wrist_look.cc)
target_include_directories(apprentice_robot PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_robot PUBLIC apprentice_link_host apprentice_wire apprentice_proto_host
  apprentice_common apprentice_vision Eigen3::Eigen)
apprentice_warnings(apprentice_robot)
