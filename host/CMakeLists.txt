# Host side: allocates freely, throws Error on bad input. Each area is a library in its own
# folder, built from its own sources only; the apprentice executable (cli/) links the areas
# it serves explicitly.
add_library(apprentice_host_common STATIC common/report_values.cc)
target_include_directories(apprentice_host_common PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_host_common PUBLIC apprentice_common apprentice_proto_host)
apprentice_warnings(apprentice_host_common)

foreach(area learning link task vision grasp fixture robot fixture_robot task_robot teaching teleop mapping cli)
  add_subdirectory(${area})
endforeach()
