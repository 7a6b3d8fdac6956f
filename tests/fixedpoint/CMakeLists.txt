# Fixed-point analysis, generation and SIL of the generated code.
set(FIXEDPOINT_TEST_DEFS
  UPRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" UPRIGHT_BINARY_DIR="${PROJECT_BINARY_DIR}"
  UPRIGHT_VERSION_STRING="${PROJECT_VERSION}" UPRIGHT_AVR_GXX="${UPRIGHT_avr_g___PROGRAM}")

add_executable(fixedpoint_tests test_fixed_point_plan.cpp test_generate.cpp)
target_link_libraries(fixedpoint_tests PRIVATE upright_fixedpoint GTest::gtest_main)
target_compile_definitions(fixedpoint_tests PRIVATE ${FIXEDPOINT_TEST_DEFS})
gtest_discover_tests(fixedpoint_tests PROPERTIES LABELS unit)

add_executable(fixedpoint_sil_tests test_sil_open_loop.cpp)
target_link_libraries(fixedpoint_sil_tests PRIVATE upright_sil_generated upright_fixedpoint GTest::gtest_main)
target_compile_definitions(fixedpoint_sil_tests PRIVATE ${FIXEDPOINT_TEST_DEFS})
gtest_discover_tests(fixedpoint_sil_tests PROPERTIES LABELS sil)

# The committed seed controller's atan2 on the host against the proved model.
add_executable(fixedpoint_generated_atan_tests test_generated_atan.cpp)
target_include_directories(fixedpoint_generated_atan_tests PRIVATE ${PROJECT_SOURCE_DIR}/generated/seed-robot
                           ${PROJECT_SOURCE_DIR}/codegen/fixedpoint/src)
target_link_libraries(fixedpoint_generated_atan_tests PRIVATE upright_fixedpoint GTest::gtest_main)
target_compile_definitions(fixedpoint_generated_atan_tests PRIVATE ${FIXEDPOINT_TEST_DEFS})
gtest_discover_tests(fixedpoint_generated_atan_tests PROPERTIES LABELS unit)

# `upright generate --check` on every spec in models/.
file(GLOB FIXEDPOINT_SPECS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/*.yaml)
foreach(spec IN LISTS FIXEDPOINT_SPECS)
  get_filename_component(robot ${spec} NAME_WE)
  add_test(NAME generate_check_${robot} COMMAND upright generate ${spec} --check)
  set_tests_properties(generate_check_${robot} PROPERTIES LABELS unit)
endforeach()

get_property(UPRIGHT_GENERATED_ROBOTS GLOBAL PROPERTY UPRIGHT_GENERATED_ROBOTS)
# UBSan build of each robot's generated controller (label sil: 10^6 steps).
foreach(robot IN LISTS UPRIGHT_GENERATED_ROBOTS)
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
  target_link_libraries(fixedpoint_overflow_${id} PRIVATE upright_fixedpoint GTest::gtest_main)
  gtest_discover_tests(fixedpoint_overflow_${id} TEST_PREFIX "${id}." PROPERTIES LABELS sil)
endforeach()

# The generated controller's inline-assembly helpers on the simulated AVR
# against their exact C model (every input or a dense set).
set(_arith_generated ${PROJECT_SOURCE_DIR}/generated/seed-robot)
set(_arith_elf ${CMAKE_CURRENT_BINARY_DIR}/avr_arithmetic.elf)
add_custom_command(OUTPUT ${_arith_elf}
  COMMAND ${UPRIGHT_avr_g___PROGRAM} -mmcu=atmega328p -DF_CPU=16000000UL -Os -std=gnu++14 -fno-exceptions
          -I${_arith_generated} -o ${_arith_elf} ${CMAKE_CURRENT_SOURCE_DIR}/avr_arithmetic.cpp
  DEPENDS avr_arithmetic.cpp ${_arith_generated}/controller.cpp ${_arith_generated}/controller.hpp
          ${_arith_generated}/params.hpp
  COMMENT "avr-g++: the generated controller's arithmetic helpers" VERBATIM)
add_custom_target(fixedpoint_avr_arithmetic_elf DEPENDS ${_arith_elf})
add_executable(fixedpoint_avr_arithmetic_tests test_avr_arithmetic.cpp)
add_dependencies(fixedpoint_avr_arithmetic_tests fixedpoint_avr_arithmetic_elf)
target_link_libraries(fixedpoint_avr_arithmetic_tests PRIVATE upright_board upright_spec GTest::gtest_main)
target_compile_definitions(fixedpoint_avr_arithmetic_tests PRIVATE
  UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/seed-robot.yaml" UPRIGHT_AVR_ARITHMETIC_ELF="${_arith_elf}")
gtest_discover_tests(fixedpoint_avr_arithmetic_tests PROPERTIES LABELS unit)
