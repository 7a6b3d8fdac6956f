# PIL board tests (label pil): a tiny firmware of our own, built here with
# avr-gcc, runs on the board and answers over the UART.
set(_fw_elf ${CMAKE_CURRENT_BINARY_DIR}/pil_test_fw.elf)
add_custom_command(
  OUTPUT ${_fw_elf}
  COMMAND ${UPRIGHT_avr_gcc_PROGRAM} -mmcu=atmega328p -DF_CPU=16000000UL -Os -std=gnu99
          -Wall -Wextra -Werror -o ${_fw_elf} ${CMAKE_CURRENT_SOURCE_DIR}/fw/pil_test_fw.c
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fw/pil_test_fw.c
  COMMENT "avr-gcc: PIL test firmware"
  VERBATIM)
add_custom_target(upright_pil_test_fw DEPENDS ${_fw_elf})

add_executable(upright_board_tests
  test_board_sensor.cpp
  test_board_pins.cpp
  test_board_link.cpp
  test_board_lockstep.cpp
  test_board_eeprom.cpp)
add_dependencies(upright_board_tests upright_pil_test_fw)
target_link_libraries(upright_board_tests PRIVATE upright_board upright_spec GTest::gtest_main)
target_compile_definitions(upright_board_tests PRIVATE
  UPRIGHT_PIL_TEST_FW="${_fw_elf}"
  UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/seed-robot.yaml"
  UPRIGHT_DC_SPEC="${PROJECT_SOURCE_DIR}/models/dc-encoder-robot.yaml")
gtest_discover_tests(upright_board_tests PROPERTIES LABELS "pil")
