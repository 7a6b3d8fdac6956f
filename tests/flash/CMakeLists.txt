# The simulated flash test (label unit): sim_bootloader runs Debian's
# ATmegaBOOT bootloader on simavr with its UART on a pty; the test flashes
# the seed robot's HEX through it with `upright flash` and checks avrdude's
# verify, then reads the firmware's identity back (MSP UPRIGHT_VERSION). It shares the seed build folder (and its lock) with tests/build.
add_executable(sim_bootloader sim_bootloader.cpp)
target_link_libraries(sim_bootloader PRIVATE upright_simavr ${SIMAVR_PARTS_LIBRARY} pthread util)

add_executable(upright_flash_tests test_sim_flash.cpp)
target_link_libraries(upright_flash_tests PRIVATE upright_avr_build upright_spec GTest::gtest_main)
target_compile_definitions(upright_flash_tests PRIVATE
  UPRIGHT_EXE="$<TARGET_FILE:upright>"
  UPRIGHT_SIM_BOOTLOADER="$<TARGET_FILE:sim_bootloader>"
  UPRIGHT_BOOTLOADER_HEX="/usr/share/arduino/hardware/arduino/avr/bootloaders/atmega/ATmegaBOOT_168_atmega328.hex"
  UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  UPRIGHT_GENERATED_DIR="${PROJECT_SOURCE_DIR}/generated"
  UPRIGHT_TEST_BUILD_DIR="${PROJECT_BINARY_DIR}/avr-test"
  UPRIGHT_TOOL_VERSION="${PROJECT_VERSION}")
add_dependencies(upright_flash_tests upright sim_bootloader)
gtest_discover_tests(upright_flash_tests PROPERTIES LABELS "unit" RESOURCE_LOCK upright_avr_test_build TIMEOUT 200)
