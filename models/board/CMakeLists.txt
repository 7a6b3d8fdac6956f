# The PIL board: simavr's ATmega328P running a firmware ELF, wired to the
# plant through a virtual MPU6050 (TWI), A4988 / TB6612 pins, HC-05 (UART)
# and the battery ADC, in lock-step with the Simbody plant.
add_library(upright_board
  src/avr_machine.cpp
  src/twi_mpu6050.cpp
  src/motor_pins.cpp
  src/uart_link.cpp
  src/msp_frames.cpp
  src/function_profiler.cpp
  src/controller_tracer.cpp
  src/pil_board.cpp
  src/controller_harness.cpp
  # The wiring self-test's pass marker is the firmware's record (storage/).
  ${PROJECT_SOURCE_DIR}/firmware/storage/crc16.cpp)
target_include_directories(upright_board PUBLIC include PRIVATE src ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(upright_board PUBLIC upright_plant upright_sensors upright_spec PRIVATE upright_simavr)
# simavr's headers use zero-length arrays and C designators.
target_compile_options(upright_board PRIVATE -Wno-pedantic)
