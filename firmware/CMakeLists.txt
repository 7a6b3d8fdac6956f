# The AVR firmware of one robot: firmware/ plus that robot's generated
# controller and its build-time config header. A standalone project for
# cmake/avr-toolchain.cmake; `upright build SPEC` configures it as
#   cmake -S firmware -B build/avr/<robot> -DCMAKE_TOOLCHAIN_FILE=cmake/avr-toolchain.cmake
#         -DUPRIGHT_GENERATED_DIR=generated/<robot> -DUPRIGHT_CONFIG_DIR=<folder of
#         upright_firmware_config.hpp> -DUPRIGHT_ACTUATOR=stepper|dc_motor
#         -DUPRIGHT_FIRMWARE_VERSION=MAJOR.MINOR.PATCH -DUPRIGHT_SPEC_SHA32=0x<8 hex digits>
# and builds upright_firmware.elf, .hex and .map, with -fstack-usage files
# and the link relocations kept (-Wl,-q) for the stack-depth analysis.
cmake_minimum_required(VERSION 3.25)
project(upright_firmware LANGUAGES CXX ASM)

include(${CMAKE_CURRENT_SOURCE_DIR}/avr_project.cmake)
foreach(var UPRIGHT_GENERATED_DIR UPRIGHT_CONFIG_DIR UPRIGHT_ACTUATOR UPRIGHT_FIRMWARE_VERSION UPRIGHT_SPEC_SHA32)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "${var} is not set (run `upright build SPEC`)")
  endif()
endforeach()
if(NOT EXISTS ${UPRIGHT_GENERATED_DIR}/controller.cpp)
  message(FATAL_ERROR "${UPRIGHT_GENERATED_DIR}/controller.cpp missing: run `upright generate SPEC`")
endif()

set(app_sources
  app/main.cpp
  app/robot.cpp
  app/calibration.cpp
  app/controller_port.cpp
  app/actuators.cpp
  drivers/twi.cpp
  drivers/twi_burst.S
  drivers/mpu6050.cpp
  drivers/uart.cpp
  drivers/control_timer.cpp
  drivers/battery_adc.cpp
  drivers/eeprom_store.cpp)
if(UPRIGHT_ACTUATOR STREQUAL "stepper")
  list(APPEND app_sources drivers/stepper.cpp drivers/step_pulse.S)
elseif(UPRIGHT_ACTUATOR STREQUAL "dc_motor")
  list(APPEND app_sources drivers/dc_motor.cpp)
else()
  message(FATAL_ERROR "UPRIGHT_ACTUATOR must be stepper or dc_motor, not ${UPRIGHT_ACTUATOR}")
endif()

# The generated controller keeps its own warning set (it is checked by the
# generator's tests); the hand-written firmware is held to -Werror. It is
# compiled with the fixed-point arithmetic every robot shares
# (templates/static/, beside this folder unless UPRIGHT_STATIC_DIR says).
if(NOT DEFINED UPRIGHT_STATIC_DIR)
  set(UPRIGHT_STATIC_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../templates/static)
endif()
add_library(upright_generated_controller STATIC ${UPRIGHT_GENERATED_DIR}/controller.cpp
                                                ${UPRIGHT_STATIC_DIR}/fixed_arith.cpp)
target_include_directories(upright_generated_controller PUBLIC ${UPRIGHT_GENERATED_DIR} ${UPRIGHT_STATIC_DIR})
target_compile_options(upright_generated_controller PRIVATE -fstack-usage)

add_executable(upright_firmware ${app_sources} ${UPRIGHT_FIRMWARE_LOGIC_SOURCES})
target_include_directories(upright_firmware PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${UPRIGHT_CONFIG_DIR})
target_compile_options(upright_firmware PRIVATE ${UPRIGHT_FIRMWARE_WARNINGS} -fstack-usage)
target_link_libraries(upright_firmware PRIVATE upright_generated_controller)
# What MSP UPRIGHT_VERSION reports: the upright version that built it
# (MAJOR.MINOR.PATCH) and the first 32 bits of the spec's sha256 (0x...).
if(NOT UPRIGHT_FIRMWARE_VERSION MATCHES "^([0-9]+)\\.([0-9]+)\\.([0-9]+)$")
  message(FATAL_ERROR "UPRIGHT_FIRMWARE_VERSION must be MAJOR.MINOR.PATCH, not ${UPRIGHT_FIRMWARE_VERSION}")
endif()
target_compile_definitions(upright_firmware PRIVATE
  UPRIGHT_FIRMWARE_VERSION_MAJOR=${CMAKE_MATCH_1} UPRIGHT_FIRMWARE_VERSION_MINOR=${CMAKE_MATCH_2}
  UPRIGHT_FIRMWARE_VERSION_PATCH=${CMAKE_MATCH_3} UPRIGHT_SPEC_SHA32=${UPRIGHT_SPEC_SHA32}ul)
target_link_options(upright_firmware PRIVATE
  -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/upright_firmware.map -Wl,-q)
set_target_properties(upright_firmware PROPERTIES LINK_DEPENDS ${UPRIGHT_CONFIG_DIR}/upright_firmware_config.hpp)

# The generated controller alone, fed through a RAM mailbox: PIL's
# bit-exact check against the host build (pil_harness/controller_harness.cpp).
add_executable(upright_controller_harness pil_harness/controller_harness.cpp)
target_include_directories(upright_controller_harness PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${UPRIGHT_CONFIG_DIR})
target_compile_options(upright_controller_harness PRIVATE ${UPRIGHT_FIRMWARE_WARNINGS})
target_link_libraries(upright_controller_harness PRIVATE upright_generated_controller)

add_custom_command(TARGET upright_firmware POST_BUILD
  COMMAND ${CMAKE_OBJCOPY} -O ihex -R .eeprom $<TARGET_FILE:upright_firmware>
          ${CMAKE_CURRENT_BINARY_DIR}/upright_firmware.hex
  COMMAND ${CMAKE_OBJCOPY} -O ihex -j .eeprom --change-section-lma .eeprom=0
          --set-section-flags=.eeprom=alloc,load $<TARGET_FILE:upright_firmware>
          ${CMAKE_CURRENT_BINARY_DIR}/upright_firmware.eep
  VERBATIM)
