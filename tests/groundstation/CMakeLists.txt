# The blackbox's host side (label unit): the firmware's writer (the logic
# library, as on the AVR) into an EEPROM image, decoded by the ground
# station's parser; corrupt and cut-short images, in the library and through
# `upright blackbox --image` (exit 2, nothing written).
add_executable(upright_groundstation_tests test_blackbox_record.cpp test_monitor.cpp)
target_link_libraries(upright_groundstation_tests PRIVATE upright_groundstation upright_firmware_logic upright_spec
                      GTest::gtest_main)
target_compile_definitions(upright_groundstation_tests PRIVATE
  UPRIGHT_EXE="$<TARGET_FILE:upright>"
  UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/seed-robot.yaml"
  UPRIGHT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")
add_dependencies(upright_groundstation_tests upright)
gtest_discover_tests(upright_groundstation_tests PROPERTIES LABELS "unit" TIMEOUT 60)
