# bench/pil: exact cycle counts from simavr. Two tiny AVR programs fed the
# same inputs (bench_inputs.hpp): the seed robot's generated fixed-point
# controller, and the same blocks in float with atan2f (float_controller.cpp);
# plus the real firmware's loop and step interrupt on the PIL board.
set(_robot seed-robot)
set(_generated ${PROJECT_SOURCE_DIR}/generated/${_robot})
file(GLOB _static_sources CONFIGURE_DEPENDS ${UPRIGHT_STATIC_DIR}/*)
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
  COMMAND ${UPRIGHT_avr_g___PROGRAM} ${_avr_flags} -I${_generated} -I${UPRIGHT_STATIC_DIR}
          -DUPRIGHT_GENERATED_NAMESPACE=seed_robot -o ${_fixed_elf} ${CMAKE_CURRENT_SOURCE_DIR}/fixed_bench_avr.cpp
          ${_generated}/controller.cpp ${UPRIGHT_STATIC_DIR}/fixed_arith.cpp
  DEPENDS fixed_bench_avr.cpp bench_inputs.hpp ${_generated}/controller.cpp ${_generated}/controller.hpp
          ${_generated}/params.hpp ${_static_sources}
  COMMENT "avr-g++: fixed-point controller bench" VERBATIM)
add_custom_command(OUTPUT ${_float_elf}
  COMMAND ${UPRIGHT_avr_g___PROGRAM} ${_avr_flags} ${_float_defs} -o ${_float_elf}
          -I${PROJECT_SOURCE_DIR}/codegen/controller/include ${CMAKE_CURRENT_SOURCE_DIR}/float_controller.cpp -lm
  DEPENDS float_controller.cpp bench_inputs.hpp ${PROJECT_SOURCE_DIR}/codegen/controller/include/upright/cascade.hpp
          ${_generated}/design.yaml
  COMMENT "avr-g++: float controller bench" VERBATIM)
add_custom_target(bench_pil_avr DEPENDS ${_fixed_elf} ${_float_elf})

# The same fixed-point program with its blocks out of line, for bench_blocks.
# The blocks' anonymous namespace is an inline one named `blocks` in copies of
# the shared blocks and the motor stage, found first on the include path (the
# profiler finds functions by their demangled names).
set(_blocks_elf ${CMAKE_CURRENT_BINARY_DIR}/fixed_blocks_bench.elf)
set(_blocks_dir ${CMAKE_CURRENT_BINARY_DIR}/named_blocks)
set(_named_blocks)
foreach(_inc cascade_blocks.inc stepper_stage.inc)
  add_custom_command(OUTPUT ${_blocks_dir}/${_inc}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_blocks_dir}
    COMMAND sed "s/^namespace {$/inline namespace blocks {/" ${UPRIGHT_STATIC_DIR}/${_inc} > ${_blocks_dir}/${_inc}
    DEPENDS ${UPRIGHT_STATIC_DIR}/${_inc} VERBATIM)
  list(APPEND _named_blocks ${_blocks_dir}/${_inc})
endforeach()
add_custom_command(OUTPUT ${_blocks_elf}
  COMMAND ${UPRIGHT_avr_g___PROGRAM} ${_avr_flags} -fno-inline-functions-called-once -fno-inline-small-functions
          -iquote ${_blocks_dir} -I${_generated} -I${UPRIGHT_STATIC_DIR} -DUPRIGHT_GENERATED_NAMESPACE=seed_robot
          -o ${_blocks_elf} ${CMAKE_CURRENT_SOURCE_DIR}/fixed_bench_avr.cpp ${_generated}/controller.cpp
          ${UPRIGHT_STATIC_DIR}/fixed_arith.cpp
  DEPENDS fixed_bench_avr.cpp bench_inputs.hpp ${_generated}/controller.cpp ${_generated}/controller.hpp
          ${_generated}/params.hpp ${_static_sources} ${_named_blocks}
  COMMENT "avr-g++: fixed-point controller bench, blocks out of line" VERBATIM)
add_custom_target(bench_blocks_avr DEPENDS ${_blocks_elf})
add_executable(bench_blocks bench_blocks.cpp)
add_dependencies(bench_blocks bench_blocks_avr)
target_link_libraries(bench_blocks PRIVATE upright_board upright_spec)
target_compile_definitions(bench_blocks PRIVATE
  UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/${_robot}.yaml" UPRIGHT_BLOCKS_BENCH_ELF="${_blocks_elf}")

# The 1 kHz loop: the same firmware and tuned design built from a copy of
# the spec with control_rate_hz 1000 (the generator discretises the design's
# gains at the spec's rate; the firmware derives its timer, deadlines and
# detection counts from it).
file(READ ${PROJECT_SOURCE_DIR}/models/${_robot}.yaml _spec)
string(REGEX REPLACE "control_rate_hz: *500( |\n)" "control_rate_hz: 1000\\1" _spec_1khz "${_spec}")
if(_spec_1khz STREQUAL _spec)
  message(FATAL_ERROR "bench/pil: models/${_robot}.yaml has no 'control_rate_hz: 500' to copy at 1 kHz")
endif()
set(_khz_dir ${CMAKE_CURRENT_BINARY_DIR}/seed-1khz)
set(_khz_spec ${_khz_dir}/models/${_robot}-1khz.yaml)
file(CONFIGURE OUTPUT ${_khz_spec} CONTENT "${_spec_1khz}" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/${_robot}.yaml)
set(_khz_elf ${_khz_dir}/avr/cmake/upright_firmware.elf)
add_custom_target(bench_pil_1khz_firmware
  COMMAND $<TARGET_FILE:upright> generate ${_khz_spec} --design ${_generated}/design.yaml
          --out ${_khz_dir}/generated
  COMMAND $<TARGET_FILE:upright> build ${_khz_spec} --generated ${_khz_dir}/generated --build-dir ${_khz_dir}/avr
  BYPRODUCTS ${_khz_elf}
  COMMENT "upright generate + build: seed-robot firmware at 1 kHz for bench/pil"
  VERBATIM)
add_dependencies(bench_pil_1khz_firmware upright)

add_executable(bench_pil bench_pil.cpp)
add_dependencies(bench_pil bench_pil_avr upright_pil_seed_firmware bench_pil_1khz_firmware)
get_property(_firmware_elf GLOBAL PROPERTY upright_pil_seed_elf)
target_link_libraries(bench_pil PRIVATE upright_board upright_spec fmt::fmt)
target_compile_definitions(bench_pil PRIVATE
  UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/${_robot}.yaml" UPRIGHT_SEED_1KHZ_SPEC="${_khz_spec}"
  UPRIGHT_SEED_1KHZ_FIRMWARE="${_khz_elf}"
  UPRIGHT_FIXED_BENCH_ELF="${_fixed_elf}" UPRIGHT_FLOAT_BENCH_ELF="${_float_elf}"
  UPRIGHT_SEED_FIRMWARE="${_firmware_elf}")
