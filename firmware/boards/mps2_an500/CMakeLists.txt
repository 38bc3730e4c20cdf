# The MPS2-AN500 board (Cortex-M7) in the Cortex-M7 configuration: its startup code and HAL,
# and the firmware image linked to the memory budget of mps2_an500.ld (512 KiB flash,
# 128 KiB RAM). The board's objects go into every image for it (the test image too).
add_library(apprentice_board_mps2 OBJECT startup.cc board.cc)
target_link_libraries(apprentice_board_mps2 PUBLIC apprentice_hal)
apprentice_warnings(apprentice_board_mps2)
apprentice_firmware_flags(apprentice_board_mps2)

add_executable(apprentice-m7 main.cc)
target_link_libraries(apprentice-m7 PRIVATE apprentice_board_mps2 apprentice_firmware)
apprentice_warnings(apprentice-m7)
apprentice_firmware_flags(apprentice-m7)
apprentice_m7_image(apprentice-m7 ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld nosys)
