# The Simbody world (arm, gripper, table, objects) and the arm's and gripper's HAL devices on it.
add_library(apprentice_sim_robot STATIC
  contact_geometry.cc
  sim_world.cc
  sim_arm.cc)
target_include_directories(apprentice_sim_robot PUBLIC ${APPRENTICE_ROOT})
target_include_directories(apprentice_sim_robot SYSTEM PUBLIC ${Simbody_INCLUDE_DIR})
target_link_libraries(apprentice_sim_robot
  PUBLIC apprentice_hal apprentice_proto_host apprentice_common
  PRIVATE ${Simbody_LIBRARIES})
apprentice_warnings(apprentice_sim_robot)
# Debian's Simbody 3.7 is built without NDEBUG and its inline StateImpl classes have
# debug-only members: a TU that includes Simbody with NDEBUG gets a different layout and
# crashes inside realizeTopology(). Every file that includes Simbody must be built like this.
target_compile_options(apprentice_sim_robot PRIVATE -UNDEBUG)
