# The live simulation in Simbody's visualizer (apprentice-firmware --viewer).
add_library(apprentice_sim_viewer STATIC sim_viewer.cc)
target_include_directories(apprentice_sim_viewer PUBLIC ${APPRENTICE_ROOT})
target_include_directories(apprentice_sim_viewer SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(apprentice_sim_viewer PUBLIC apprentice_sim_robot apprentice_common PRIVATE ${Simbody_LIBRARIES})
apprentice_warnings(apprentice_sim_viewer)
# Includes Simbody: built like sim/robot (see there).
target_compile_options(apprentice_sim_viewer PRIVATE -UNDEBUG)
