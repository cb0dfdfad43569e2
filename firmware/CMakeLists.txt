# The board's C sources in the host build: the wire codec (COBS, CRC-32, framing) that the io
# layer wraps, so host and firmware share one codec, and the board's protocol logic for the
# native tests. The cross-compiled firmware is the `firmware` target (not in `all`): it runs
# firmware/Makefile when arm-none-eabi-gcc is installed, and is absent otherwise.
add_library(softgrip_board_codec STATIC core/sg_cobs.c core/sg_crc32.c core/sg_codec.c)
target_include_directories(softgrip_board_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
set_target_properties(softgrip_board_codec PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(softgrip_board_codec PRIVATE -Wall -Wextra -Wpedantic)

add_library(softgrip_board_logic STATIC core/sg_board.c)
target_link_libraries(softgrip_board_logic PUBLIC softgrip_board_codec)
set_target_properties(softgrip_board_logic PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(softgrip_board_logic PRIVATE -Wall -Wextra -Wpedantic)

find_program(SOFTGRIP_ARM_GCC arm-none-eabi-gcc)
find_program(SOFTGRIP_MAKE make)
if(SOFTGRIP_ARM_GCC AND SOFTGRIP_MAKE)
  add_custom_target(firmware
    COMMAND ${SOFTGRIP_MAKE} -C ${CMAKE_CURRENT_SOURCE_DIR} BUILD=${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "Cross-compiling the board firmware (firmware/Makefile) into ${CMAKE_CURRENT_BINARY_DIR}"
    VERBATIM)
endif()
