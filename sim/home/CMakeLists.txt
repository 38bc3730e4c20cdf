# The simulated home of the service robot (thesis ch. 6): the floor plan from a scene file, the
# differential-drive base with encoders and bump stop, the 2-D laser scanner, and the person who
# walks a route and names rooms. Kinematic, 2-D: no Simbody. Includes nothing of host/.
add_library(apprentice_sim_home STATIC floor_plan.cc diff_drive_base.cc laser_scanner.cc
  walking_person.cc)
target_include_directories(apprentice_sim_home PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_sim_home PUBLIC apprentice_proto_host apprentice_common
  Eigen3::Eigen)
apprentice_warnings(apprentice_sim_home)
