# Fixed-point analysis, generation and SIL of the generated code.
set(FIXEDPOINT_TEST_DEFS
  UPRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" UPRIGHT_BINARY_DIR="${PROJECT_BINARY_DIR}"
  UPRIGHT_VERSION_STRING="${PROJECT_VERSION}" UPRIGHT_AVR_GXX="${UPRIGHT_avr_g___PROGRAM}")

add_executable(fixedpoint_tests test_fixed_point_plan.cpp test_generate.cpp)
target_link_libraries(fixedpoint_tests PRIVATE upright_fixedpoint GTest::gtest_main)
target_compile_definitions(fixedpoint_tests PRIVATE ${FIXEDPOINT_TEST_DEFS})
gtest_discover_tests(fixedpoint_tests PROPERTIES LABELS unit)

add_executable(fixedpoint_sil_tests test_sil_open_loop.cpp test_sil_build.cpp)
target_link_libraries(fixedpoint_sil_tests PRIVATE upright_fixedpoint GTest::gtest_main)
target_compile_definitions(fixedpoint_sil_tests PRIVATE ${FIXEDPOINT_TEST_DEFS})
gtest_discover_tests(fixedpoint_sil_tests PROPERTIES LABELS sil)

# The static arithmetic alone on the host, against its exact models.
add_executable(fixedpoint_arith_tests test_fixed_arith.cpp)
target_include_directories(fixedpoint_arith_tests PRIVATE ${PROJECT_SOURCE_DIR}/codegen/fixedpoint/src)
target_link_libraries(fixedpoint_arith_tests PRIVATE upright_fixedpoint upright_fixed_arith GTest::gtest_main)
gtest_discover_tests(fixedpoint_arith_tests PROPERTIES LABELS unit)

# A generated controller's atan2 on the host against the proved model (the committed seed robot here).
function(upright_atan_test target generated_dir spec design octant_shift namespace)
  add_executable(${target} test_generated_atan.cpp)
  target_include_directories(${target} PRIVATE ${generated_dir} ${PROJECT_SOURCE_DIR}/codegen/fixedpoint/src)
  target_link_libraries(${target} PRIVATE upright_fixedpoint upright_fixed_arith GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE ${FIXEDPOINT_TEST_DEFS} UPRIGHT_GENERATED_NAMESPACE=${namespace}
    UPRIGHT_ATAN_SPEC="${spec}" UPRIGHT_ATAN_DESIGN="${design}" UPRIGHT_ATAN_OCTANT_SHIFT=${octant_shift})
endfunction()
upright_atan_test(fixedpoint_generated_atan_tests ${PROJECT_SOURCE_DIR}/generated/seed-robot
  ${PROJECT_SOURCE_DIR}/models/seed-robot.yaml ${PROJECT_SOURCE_DIR}/generated/seed-robot/design.yaml 8 seed_robot)
gtest_discover_tests(fixedpoint_generated_atan_tests PROPERTIES LABELS unit)

# The slow-filter fixture: the seed robot with a 16 s filter time constant,
# generated at build time (no committed design reaches its code). Its tilt
# range needs Q16, so the atan2 takes the template's other octant shift, and
# budgets loosened to what that format allows (0.5 deg, 200 Hz) let the
# generator narrow products to the half form. Spec and design
# are the committed seed's with those four values replaced.
set(_fixture slow-filter-robot)
set(_fixture_dir ${CMAKE_CURRENT_BINARY_DIR}/${_fixture})
# Replaces regex in the variable's text, or stops the configure if it finds nothing.
function(upright_fixture_edit var regex replacement)
  string(REGEX REPLACE "${regex}" "${replacement}" _edited "${${var}}")
  if(_edited STREQUAL "${${var}}")
    message(FATAL_ERROR "tests/fixedpoint: the slow-filter fixture found no '${regex}' to replace")
  endif()
  set(${var} "${_edited}" PARENT_SCOPE)
endfunction()
file(READ ${PROJECT_SOURCE_DIR}/models/seed-robot.yaml _spec)
upright_fixture_edit(_spec "\n  name: seed-robot\n" "\n  name: ${_fixture}\n")
upright_fixture_edit(_spec "tilt_error_budget_deg: [0-9.]+" "tilt_error_budget_deg: 0.5")
upright_fixture_edit(_spec "step_rate_error_budget_hz: [0-9.]+" "step_rate_error_budget_hz: 200")
file(READ ${PROJECT_SOURCE_DIR}/generated/seed-robot/design.yaml _design)
upright_fixture_edit(_design "filter_time_constant_s: [-0-9.eE+]+" "filter_time_constant_s: 16")
set(_fixture_spec ${_fixture_dir}/${_fixture}.yaml)
set(_fixture_design ${_fixture_dir}/design.yaml)
file(CONFIGURE OUTPUT ${_fixture_spec} CONTENT "${_spec}" @ONLY)
file(CONFIGURE OUTPUT ${_fixture_design} CONTENT "${_design}" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/seed-robot.yaml
             ${PROJECT_SOURCE_DIR}/generated/seed-robot/design.yaml)
file(GLOB _templates CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/templates/*.mustache ${UPRIGHT_STATIC_DIR}/*)
set(_fixture_generated ${_fixture_dir}/generated)
add_custom_command(OUTPUT ${_fixture_generated}/controller.cpp ${_fixture_generated}/controller.hpp
                          ${_fixture_generated}/params.hpp
  COMMAND upright generate ${_fixture_spec} --design ${_fixture_design} --out ${_fixture_generated}
  DEPENDS upright ${_fixture_spec} ${_fixture_design} ${_templates}
  COMMENT "upright generate: the slow-filter fixture" VERBATIM)
add_custom_target(fixedpoint_slow_filter_generated DEPENDS ${_fixture_generated}/controller.cpp)

upright_atan_test(fixedpoint_slow_filter_atan_tests ${_fixture_generated} ${_fixture_spec} ${_fixture_design} 16
  slow_filter_robot)
add_dependencies(fixedpoint_slow_filter_atan_tests fixedpoint_slow_filter_generated)
gtest_discover_tests(fixedpoint_slow_filter_atan_tests TEST_PREFIX "slow_filter." PROPERTIES LABELS unit)

add_executable(fixedpoint_slow_filter_sil_tests test_sil_fixture.cpp)
add_dependencies(fixedpoint_slow_filter_sil_tests fixedpoint_slow_filter_generated)
target_link_libraries(fixedpoint_slow_filter_sil_tests PRIVATE upright_fixedpoint GTest::gtest_main)
target_compile_definitions(fixedpoint_slow_filter_sil_tests PRIVATE ${FIXEDPOINT_TEST_DEFS}
  UPRIGHT_FIXTURE_ROBOT="${_fixture}" UPRIGHT_FIXTURE_SPEC="${_fixture_spec}" UPRIGHT_FIXTURE_DESIGN="${_fixture_design}"
  UPRIGHT_FIXTURE_GENERATED="${_fixture_generated}")
gtest_discover_tests(fixedpoint_slow_filter_sil_tests PROPERTIES LABELS sil)

# `upright generate --check` on every spec in models/.
file(GLOB FIXEDPOINT_SPECS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/*.yaml)
foreach(spec IN LISTS FIXEDPOINT_SPECS)
  get_filename_component(robot ${spec} NAME_WE)
  add_test(NAME generate_check_${robot} COMMAND upright generate ${spec} --check)
  set_tests_properties(generate_check_${robot} PROPERTIES LABELS unit)
endforeach()

# UBSan build of each committed robot's generated controller (label sil: 10^6 steps).
file(GLOB _generated_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*)
foreach(_dir IN LISTS _generated_dirs)
  if(NOT EXISTS ${_dir}/controller.cpp)
    continue()
  endif()
  get_filename_component(robot ${_dir} NAME)
  string(MAKE_C_IDENTIFIER ${robot} id)
  set(dir ${PROJECT_SOURCE_DIR}/generated/${robot})
  add_executable(fixedpoint_overflow_${id} overflow_test.cpp ${dir}/controller.cpp)
  target_include_directories(fixedpoint_overflow_${id} PRIVATE ${dir})
  target_compile_definitions(fixedpoint_overflow_${id} PRIVATE ${FIXEDPOINT_TEST_DEFS}
    UPRIGHT_GENERATED_NAMESPACE=${id} UPRIGHT_GENERATED_ROBOT="${robot}")
  set_source_files_properties(${dir}/controller.cpp TARGET_DIRECTORY fixedpoint_overflow_${id} PROPERTIES
    COMPILE_OPTIONS "-include;${CMAKE_CURRENT_SOURCE_DIR}/overflow_hooks.hpp")
  target_compile_options(fixedpoint_overflow_${id} PRIVATE -fsanitize=undefined -fno-sanitize-recover=all -O1)
  target_link_options(fixedpoint_overflow_${id} PRIVATE -fsanitize=undefined)
  target_link_libraries(fixedpoint_overflow_${id} PRIVATE upright_fixedpoint upright_fixed_arith GTest::gtest_main)
  gtest_discover_tests(fixedpoint_overflow_${id} TEST_PREFIX "${id}." PROPERTIES LABELS sil)
endforeach()

# The static arithmetic's inline-assembly helpers, built for the AVR and run
# on the simulated one against their exact C model (every input or a dense set).
set(_arith_elf ${CMAKE_CURRENT_BINARY_DIR}/avr_arithmetic.elf)
add_custom_command(OUTPUT ${_arith_elf}
  COMMAND ${UPRIGHT_avr_g___PROGRAM} -mmcu=atmega328p -DF_CPU=16000000UL -Os -std=gnu++14 -fno-exceptions
          -Wall -Wextra -Werror -I${UPRIGHT_STATIC_DIR} -o ${_arith_elf} ${CMAKE_CURRENT_SOURCE_DIR}/avr_arithmetic.cpp
          ${UPRIGHT_STATIC_DIR}/fixed_arith.cpp
  DEPENDS avr_arithmetic.cpp ${UPRIGHT_STATIC_DIR}/fixed_arith.hpp ${UPRIGHT_STATIC_DIR}/fixed_arith.cpp
  COMMENT "avr-g++: the static arithmetic's helpers" VERBATIM)
add_custom_target(fixedpoint_avr_arithmetic_elf DEPENDS ${_arith_elf})
add_executable(fixedpoint_avr_arithmetic_tests test_avr_arithmetic.cpp)
add_dependencies(fixedpoint_avr_arithmetic_tests fixedpoint_avr_arithmetic_elf)
target_link_libraries(fixedpoint_avr_arithmetic_tests PRIVATE upright_board upright_spec GTest::gtest_main)
target_compile_definitions(fixedpoint_avr_arithmetic_tests PRIVATE
  UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/seed-robot.yaml" UPRIGHT_AVR_ARITHMETIC_ELF="${_arith_elf}")
gtest_discover_tests(fixedpoint_avr_arithmetic_tests PROPERTIES LABELS unit)
