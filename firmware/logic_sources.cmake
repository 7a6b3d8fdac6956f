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
  protocol/msp_parser.cpp protocol/msp_encoder.cpp protocol/msp_messages.cpp protocol/msp_service.cpp
  safety/health_monitor.cpp safety/supervisor.cpp safety/link_watchdog.cpp safety/battery_monitor.cpp
  safety/led_pattern.cpp
  storage/crc16.cpp storage/tuned_params.cpp storage/blackbox.cpp
  motion/step_rate.cpp
)
list(TRANSFORM UPRIGHT_FIRMWARE_LOGIC_SOURCES PREPEND ${CMAKE_CURRENT_LIST_DIR}/)
# The flags every firmware translation unit is held to (the AVR build adds
# -mmcu and -Os through the toolchain file).
set(UPRIGHT_FIRMWARE_WARNINGS -Wall -Wextra -Werror)
