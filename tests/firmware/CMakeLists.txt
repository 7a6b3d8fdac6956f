# Host tests of the register-free firmware logic (label unit).
#
# The sources are listed once in firmware/logic_sources.cmake; this folder
# builds them for the host (upright_firmware_logic, C++14 with GNU extensions
# like the AVR build, -Werror), a second time with AddressSanitizer and
# UBSan for the fuzz run, and a third time with avr-g++ through
# cmake/avr-toolchain.cmake as a test, so the AVR build cannot silently rot.
include(${PROJECT_SOURCE_DIR}/firmware/logic_sources.cmake)

add_library(upright_firmware_logic STATIC ${UPRIGHT_FIRMWARE_LOGIC_SOURCES})
target_include_directories(upright_firmware_logic PUBLIC ${UPRIGHT_FIRMWARE_DIR})
set_target_properties(upright_firmware_logic PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS ON)
target_compile_options(upright_firmware_logic PRIVATE ${UPRIGHT_FIRMWARE_WARNINGS})

add_executable(upright_firmware_tests
  msp_protocol_test.cpp
  safety_test.cpp
  storage_test.cpp
  blackbox_test.cpp
  step_rate_test.cpp
  wiring_check_test.cpp
)
target_link_libraries(upright_firmware_tests PRIVATE upright_firmware_logic GTest::gtest_main)
gtest_discover_tests(upright_firmware_tests PROPERTIES LABELS "unit")

# The fuzz run compiles the logic itself so that the parser is instrumented too.
set(UPRIGHT_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_executable(upright_firmware_fuzz msp_fuzz_test.cpp ${UPRIGHT_FIRMWARE_LOGIC_SOURCES})
target_include_directories(upright_firmware_fuzz PRIVATE ${UPRIGHT_FIRMWARE_DIR})
target_compile_options(upright_firmware_fuzz PRIVATE ${UPRIGHT_SANITIZE} -O1 -g)
target_link_options(upright_firmware_fuzz PRIVATE ${UPRIGHT_SANITIZE})
target_link_libraries(upright_firmware_fuzz PRIVATE GTest::gtest_main)
gtest_discover_tests(upright_firmware_fuzz PROPERTIES LABELS "unit")

# AVR compile and link of every logic source (avr-g++ 5.4, -Werror).
set(_avr_check_dir ${CMAKE_CURRENT_BINARY_DIR}/avr-check)
add_test(NAME firmware.avr.configure
  COMMAND ${CMAKE_COMMAND} --fresh -G ${CMAKE_GENERATOR} -S ${CMAKE_CURRENT_SOURCE_DIR}/avr -B ${_avr_check_dir}
          -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/avr-toolchain.cmake
          -DUPRIGHT_FIRMWARE_DIR=${UPRIGHT_FIRMWARE_DIR} -DAVR_MCU=atmega328p)
add_test(NAME firmware.avr.build COMMAND ${CMAKE_COMMAND} --build ${_avr_check_dir} --clean-first)
set_tests_properties(firmware.avr.configure PROPERTIES LABELS "unit" FIXTURES_SETUP firmware_avr)
set_tests_properties(firmware.avr.build PROPERTIES LABELS "unit" FIXTURES_REQUIRED firmware_avr)
