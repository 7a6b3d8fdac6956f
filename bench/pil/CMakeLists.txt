# bench/pil: exact cycle counts from simavr. Two tiny AVR programs fed the
# same inputs (bench_inputs.hpp): the seed robot's generated fixed-point
# controller, and the same blocks in float with atan2f (float_controller.cpp);
# plus the real firmware's loop and step interrupt on the PIL board.
set(_robot seed-robot)
set(_generated ${PROJECT_SOURCE_DIR}/generated/${_robot})
set(_avr_flags -mmcu=atmega328p -DF_CPU=16000000UL -Os -std=gnu++14 -fno-exceptions -ffunction-sections
               -fdata-sections -Wl,--gc-sections -I${CMAKE_CURRENT_SOURCE_DIR})

# The float build's design numbers: the gains from design.yaml, the rest from the spec.
file(READ ${_generated}/design.yaml _design)
set(_float_defs -DUPRIGHT_FLOAT_RATE_HZ=500.0f -DUPRIGHT_FLOAT_WHEEL_RADIUS_M=0.030f
                -DUPRIGHT_FLOAT_COUNTS_PER_REV=3200.0f -DUPRIGHT_FLOAT_HALF_TRACK_M=0.0635f)
foreach(_gain filter_time_constant_s rate_lowpass_hz speed_kp speed_ki angle_kp angle_ki angle_kd)
  string(REGEX MATCH "  ${_gain}: ([-0-9.eE+]+)" _m "${_design}")
  if(NOT _m)
    message(FATAL_ERROR "bench/pil: no ${_gain} in ${_generated}/design.yaml")
  endif()
  string(TOUPPER ${_gain} _name)
  string(REPLACE "FILTER_TIME_CONSTANT_S" "FILTER_TAU_S" _name ${_name})
  list(APPEND _float_defs -DUPRIGHT_FLOAT_${_name}=${CMAKE_MATCH_1})
endforeach()

set(_fixed_elf ${CMAKE_CURRENT_BINARY_DIR}/fixed_bench.elf)
set(_float_elf ${CMAKE_CURRENT_BINARY_DIR}/float_bench.elf)
add_custom_command(OUTPUT ${_fixed_elf}
  COMMAND ${UPRIGHT_avr_g___PROGRAM} ${_avr_flags} -I${_generated} -DUPRIGHT_GENERATED_NAMESPACE=seed_robot
          -o ${_fixed_elf} ${CMAKE_CURRENT_SOURCE_DIR}/fixed_bench_avr.cpp ${_generated}/controller.cpp
  DEPENDS fixed_bench_avr.cpp bench_inputs.hpp ${_generated}/controller.cpp ${_generated}/controller.hpp
          ${_generated}/params.hpp
  COMMENT "avr-g++: fixed-point controller bench" VERBATIM)
add_custom_command(OUTPUT ${_float_elf}
  COMMAND ${UPRIGHT_avr_g___PROGRAM} ${_avr_flags} ${_float_defs} -o ${_float_elf}
          ${CMAKE_CURRENT_SOURCE_DIR}/float_controller.cpp -lm
  DEPENDS float_controller.cpp bench_inputs.hpp ${_generated}/design.yaml
  COMMENT "avr-g++: float controller bench" VERBATIM)
add_custom_target(bench_pil_avr DEPENDS ${_fixed_elf} ${_float_elf})

add_executable(bench_pil bench_pil.cpp)
add_dependencies(bench_pil bench_pil_avr upright_pil_seed_firmware)
get_property(_firmware_elf GLOBAL PROPERTY upright_pil_seed_elf)
target_link_libraries(bench_pil PRIVATE upright_board upright_spec fmt::fmt)
target_compile_definitions(bench_pil PRIVATE
  UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/${_robot}.yaml"
  UPRIGHT_FIXED_BENCH_ELF="${_fixed_elf}" UPRIGHT_FLOAT_BENCH_ELF="${_float_elf}"
  UPRIGHT_SEED_FIRMWARE="${_firmware_elf}")
