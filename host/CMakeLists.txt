# Host side: allocates freely, throws Error on bad input. Each area is a library in its own
# folder; an area that adds CLI commands appends its library to APPRENTICE_CLI_LIBS and puts
# its commands in host/cli/<area>_commands.cc.
set_property(GLOBAL PROPERTY APPRENTICE_CLI_LIBS "")

add_library(apprentice_host_common STATIC common/files.cc common/json_out.cc)
target_include_directories(apprentice_host_common PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_host_common PUBLIC apprentice_proto_host)
apprentice_warnings(apprentice_host_common)

# Areas, each in its own folder with its own CMakeLists.txt.
foreach(area learning link task vision grasp fixture robot fixture_robot task_robot)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt AND NOT area IN_LIST APPRENTICE_SKIP_AREAS)
    add_subdirectory(${area})
  endif()
endforeach()

add_subdirectory(cli)
