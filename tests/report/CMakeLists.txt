# The report page (labels report and closed_loop: it runs a short MIL run).
find_package(PNG REQUIRED)
add_executable(upright_report_tests test_report.cpp)
target_link_libraries(upright_report_tests PRIVATE upright_report_collect upright_spec PNG::PNG GTest::gtest_main)
target_compile_definitions(upright_report_tests PRIVATE
  UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/seed-robot.yaml"
  UPRIGHT_SEED_DESIGN="${PROJECT_SOURCE_DIR}/generated/seed-robot/design.yaml"
  UPRIGHT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
  UPRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" UPRIGHT_BINARY="$<TARGET_FILE:upright>")
add_dependencies(upright_report_tests upright)
gtest_discover_tests(upright_report_tests PROPERTIES LABELS report TIMEOUT 120)
# CMake 3.25's gtest_discover_tests flattens a list of labels; this file,
# included by CTest after the discovered tests, gives them both labels.
configure_file(report_labels.cmake.in report_labels.cmake @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/report_labels.cmake)
