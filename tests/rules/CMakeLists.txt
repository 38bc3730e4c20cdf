# The dependency rules of DESIGN.md (cmake/check_includes.cmake): on this tree, where they
# must hold, and on a small tree that breaks each rule once beside includes that are allowed,
# where the check must find exactly those 15 violations.
add_test(NAME dependency_rules
  COMMAND ${CMAKE_COMMAND} -DROOT=${APPRENTICE_ROOT} -P ${APPRENTICE_ROOT}/cmake/check_includes.cmake)

set(bad ${CMAKE_CURRENT_BINARY_DIR}/violations)
file(REMOVE_RECURSE ${bad})
function(violation path text)
  file(WRITE ${bad}/${path} "${text}\n")
endfunction()
violation(hal/a.h "#include \"firmware/core/firmware.h\"")
violation(hal/b.h "#include <vector>")
violation(wire/c.cc "#include \"common/error.h\"")
violation(firmware/d.cc "#include \"sim/robot/sim_world.h\"")
violation(firmware/e.cc "#include <iostream>")
violation(common/f.cc "#include \"host/link/link_client.h\"")
violation(sim/g.cc "#include \"host/vision/camera.h\"")
violation(sim/robot/h.cc "#include \"firmware/core/firmware.h\"")
violation(host/grasp/i.h "#include \"hal/glove.h\"")
violation(host/task/j.cc "#include \"sim/human_hand/human_hand.h\"")
violation(host/cli/k.cc "#include \"sim/robot/sim_world.h\"")
violation(host/vision/l.cc "#if __has_include(\"host/link/link_client.h\")\n#endif")
violation(CMakeLists.txt "set_property(GLOBAL APPEND PROPERTY LIBS x)")
violation(host/fixture/CMakeLists.txt "add_library(x STATIC \${APPRENTICE_ROOT}/host/learning/hmm.cc)")
violation(host/mapping/m.cc "#include \"sim/home/floor_plan.h\"")
# Allowed: none of these may be reported.
violation(sim/board/ok.cc "#include \"firmware/core/firmware.h\"\n#include \"sim/robot/sim_world.h\"")
violation(host/cli/ok.cc "#include \"sim/human_hand/human_hand.h\"\n#include \"host/link/link_client.h\"\n#include \"sim/home/floor_plan.h\"")
violation(firmware/ok.cc "#include <Eigen/Core>\n#include <stdint.h>\n#include \"hal/hal.h\"\n#include \"wire/frame.h\"\n#include \"proto/link.npb.h\"")
violation(host/robot/ok.cc "#include <thread>\n#include \"common/error.h\"\n#include \"wire/crc32.h\"\n#include \"proto/sim.pb.h\"")
add_test(NAME dependency_rules_find_violations
  COMMAND ${CMAKE_COMMAND} -DROOT=${bad} -P ${APPRENTICE_ROOT}/cmake/check_includes.cmake)
set_tests_properties(dependency_rules_find_violations PROPERTIES
  PASS_REGULAR_EXPRESSION "dependency rules: 15 violation\\(s\\)")
