# apprentice_warnings(target): the warning set every project target compiles with.
function(apprentice_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
endfunction()

# apprentice_firmware_flags(target): the embedded rules of DESIGN.md, enforced by the compiler.
function(apprentice_firmware_flags target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>)
  target_compile_definitions(${target} PRIVATE EIGEN_NO_MALLOC EIGEN_NO_IO EIGEN_DONT_PARALLELIZE
    PB_NO_ERRMSG_OFF)
endfunction()
