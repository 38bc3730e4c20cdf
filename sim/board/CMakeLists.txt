# The simulated board: its devices on one SimWorld, its flash store in a file, and the pacer
# that runs the lockstep loop at a multiple of wall time.
add_library(apprentice_sim_board STATIC sim_board.cc sim_nv_store.cc pacer.cc)
target_include_directories(apprentice_sim_board PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_sim_board PUBLIC apprentice_sim_robot apprentice_sim_glove
  apprentice_hal apprentice_common)
apprentice_warnings(apprentice_sim_board)
