# Interfaces only, plus the fake backend for tests. Depends on nothing.
add_library(apprentice_hal INTERFACE)
target_include_directories(apprentice_hal INTERFACE ${APPRENTICE_ROOT})
add_library(apprentice_hal_fake INTERFACE)
target_link_libraries(apprentice_hal_fake INTERFACE apprentice_hal)
