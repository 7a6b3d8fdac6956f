# The register-free firmware logic: plain C++14 that avr-g++ 5.4 and the
# host g++ both compile. This file only lists it; it defines no targets, so
# that the two builds that need it can each include it:
#   - tests/firmware/CMakeLists.txt (host build): the library
#     upright_firmware_logic for the unit tests and the sanitizer fuzz run,
#     and an AVR compile check of the same list;
#   - the AVR firmware build (cmake/avr-toolchain.cmake), which adds the
#     drivers and main loop that touch registers.
# The host's top-level CMakeLists.txt never add_subdirectory()s firmware/.
set(UPRIGHT_FIRMWARE_DIR ${CMAKE_CURRENT_LIST_DIR})
set(UPRIGHT_FIRMWARE_LOGIC_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/protocol/msp_parser.cpp
  ${CMAKE_CURRENT_LIST_DIR}/protocol/msp_encoder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/protocol/msp_messages.cpp
  ${CMAKE_CURRENT_LIST_DIR}/protocol/msp_service.cpp
  ${CMAKE_CURRENT_LIST_DIR}/safety/health_monitor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/safety/supervisor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/safety/link_watchdog.cpp
  ${CMAKE_CURRENT_LIST_DIR}/safety/battery_monitor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/safety/led_pattern.cpp
  ${CMAKE_CURRENT_LIST_DIR}/storage/crc16.cpp
  ${CMAKE_CURRENT_LIST_DIR}/storage/tuned_params.cpp
  ${CMAKE_CURRENT_LIST_DIR}/motion/step_rate.cpp
)
# The flags every firmware translation unit is held to (the AVR build adds
# -mmcu and -Os through the toolchain file).
set(UPRIGHT_FIRMWARE_WARNINGS -Wall -Wextra -Werror)
