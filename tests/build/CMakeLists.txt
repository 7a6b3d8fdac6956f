# `upright build` for both specs with their memory budgets, `upright flash`'s
# command line and error paths, and the firmware config renderer and stack
# analysis (label unit). The builds share a lock with the simulated flash
# test, which writes the seed robot's HEX from the same build folder.
add_executable(upright_build_tests test_firmware_build.cpp test_flash_command.cpp test_firmware_config.cpp
  test_verification_stamp.cpp)
target_link_libraries(upright_build_tests PRIVATE upright_avr_build upright_spec GTest::gtest_main)
target_compile_definitions(upright_build_tests PRIVATE
  UPRIGHT_EXE="$<TARGET_FILE:upright>"
  UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  UPRIGHT_TEMPLATES_DIR="${PROJECT_SOURCE_DIR}/templates"
  UPRIGHT_TEST_BUILD_DIR="${PROJECT_BINARY_DIR}/avr-test")
add_dependencies(upright_build_tests upright)
gtest_discover_tests(upright_build_tests PROPERTIES LABELS "unit" RESOURCE_LOCK upright_avr_test_build TIMEOUT 300)
