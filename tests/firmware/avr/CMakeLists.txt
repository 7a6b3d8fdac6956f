# Standalone AVR project, configured by the unit test firmware.avr.configure
# with cmake/avr-toolchain.cmake: compiles every firmware logic source with
# avr-g++ 5.4 under -Werror, then links them with avr_link_check.cpp (which
# instantiates the header templates against a real EEPROM store) into an ELF,
# so that AVR compatibility is tested rather than assumed.
cmake_minimum_required(VERSION 3.25)
project(upright_firmware_avr_check LANGUAGES CXX)

include(${UPRIGHT_FIRMWARE_DIR}/avr_project.cmake)

add_library(upright_firmware_logic_avr STATIC ${UPRIGHT_FIRMWARE_LOGIC_SOURCES})
target_include_directories(upright_firmware_logic_avr PUBLIC ${UPRIGHT_FIRMWARE_DIR})
target_compile_options(upright_firmware_logic_avr PUBLIC ${UPRIGHT_FIRMWARE_WARNINGS})

add_executable(avr_link_check avr_link_check.cpp)
target_link_libraries(avr_link_check PRIVATE upright_firmware_logic_avr)
target_link_options(avr_link_check PRIVATE -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/avr_link_check.map)
add_custom_command(TARGET avr_link_check POST_BUILD
  COMMAND ${CMAKE_SIZE} -A $<TARGET_FILE:avr_link_check>
  COMMAND ${CMAKE_SIZE} --format=avr --mcu=${AVR_MCU} $<TARGET_FILE:avr_link_check>
  VERBATIM)
