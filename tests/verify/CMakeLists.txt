# MIL runner plumbing and physics (closed_loop), SIL closed loop against MIL (sil).
add_executable(verify_mil_tests test_mil.cpp test_step_pulses.cpp)
target_link_libraries(verify_mil_tests PRIVATE upright_verify upright_spec GTest::gtest_main)
target_compile_definitions(verify_mil_tests PRIVATE UPRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(verify_mil_tests PROPERTIES LABELS closed_loop)

add_executable(verify_sil_tests test_sil_closed_loop.cpp)
target_link_libraries(verify_sil_tests PRIVATE upright_verify upright_spec GTest::gtest_main)
target_compile_definitions(verify_sil_tests PRIVATE UPRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(verify_sil_tests PROPERTIES LABELS sil)

# The plant check of a tuned design (MIL at every corner, then SIL).
add_executable(verify_plant_measurement_tests test_plant_measurement.cpp)
target_link_libraries(verify_plant_measurement_tests PRIVATE upright_verify upright_spec GTest::gtest_main)
target_compile_definitions(verify_plant_measurement_tests PRIVATE UPRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(verify_plant_measurement_tests PROPERTIES LABELS sil TIMEOUT 300)

# `upright tune` on the seed robot: plant check, design byte for byte.
add_executable(verify_tune_command_tests test_tune_command.cpp)
target_link_libraries(verify_tune_command_tests PRIVATE upright_spec GTest::gtest_main)
target_compile_definitions(verify_tune_command_tests PRIVATE UPRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  UPRIGHT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch" UPRIGHT_BINARY="$<TARGET_FILE:upright>")
add_dependencies(verify_tune_command_tests upright)
gtest_discover_tests(verify_tune_command_tests PROPERTIES LABELS closed_loop TIMEOUT 300)
