# The apprentice executable: main.cc plus every <area>_commands.cc (compiled in directly so
# their static registrars are kept).
file(GLOB CLI_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(area ${APPRENTICE_SKIP_AREAS})
  list(FILTER CLI_SRCS EXCLUDE REGEX "/${area}_commands\\.cc$")
endforeach()
add_executable(apprentice ${CLI_SRCS})
get_property(cli_libs GLOBAL PROPERTY APPRENTICE_CLI_LIBS)
target_link_libraries(apprentice PRIVATE apprentice_host_common CLI11::CLI11 ${cli_libs})
apprentice_warnings(apprentice)
set_target_properties(apprentice PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
