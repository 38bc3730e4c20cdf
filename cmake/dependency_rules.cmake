# The dependency rules of DESIGN.md on the targets' links, checked when CMake configures (the
# include lines are checked by check_includes.cmake, run by ctest). A target that links across
# a rule stops the configuration with a message naming both targets.
set(APPRENTICE_FIRMWARE_TARGETS apprentice_firmware apprentice_fw_link apprentice_wire)
set(APPRENTICE_FIRMWARE_MAY_LINK apprentice_firmware apprentice_fw_link apprentice_wire apprentice_hal
  apprentice_proto_nanopb apprentice_schema Eigen3::Eigen nanopb::protobuf-nanopb-static)
set(APPRENTICE_HOST_LIBRARIES apprentice_host_common apprentice_learning apprentice_link_host
  apprentice_task apprentice_vision apprentice_grasp apprentice_fixture apprentice_robot
  apprentice_fixture_robot apprentice_task_robot apprentice_teaching apprentice_teleop
  apprentice_mapping)

function(apprentice_check_dependency_rules)
  set(broken "")
  foreach(t ${APPRENTICE_FIRMWARE_TARGETS})
    get_target_property(links ${t} LINK_LIBRARIES)
    foreach(l ${links})
      if(NOT l IN_LIST APPRENTICE_FIRMWARE_MAY_LINK)
        list(APPEND broken "${t} (firmware) links ${l}")
      endif()
    endforeach()
  endforeach()
  # The Cortex-M7 configuration has the firmware's targets only.
  if(NOT APPRENTICE_TARGET_M7)
    foreach(t ${APPRENTICE_HOST_LIBRARIES})
      get_target_property(links ${t} LINK_LIBRARIES)
      foreach(l ${links})
        if(l MATCHES "^apprentice_(sim_|hal|firmware|fw_link)")
          list(APPEND broken "${t} (host library) links ${l}")
        endif()
      endforeach()
    endforeach()
    get_property(sim_dirs DIRECTORY ${APPRENTICE_ROOT}/sim PROPERTY SUBDIRECTORIES)
    foreach(d ${sim_dirs})
      get_property(targets DIRECTORY ${d} PROPERTY BUILDSYSTEM_TARGETS)
      foreach(t ${targets})
        get_target_property(links ${t} LINK_LIBRARIES)
        foreach(l ${links})
          if(l IN_LIST APPRENTICE_HOST_LIBRARIES)
            list(APPEND broken "${t} (simulator) links ${l}")
          endif()
        endforeach()
      endforeach()
    endforeach()
  endif()
  if(broken)
    string(REPLACE ";" "\n  " text "${broken}")
    message(FATAL_ERROR "dependency rules broken by target links:\n  ${text}")
  endif()
endfunction()
