add_executable(tuner_tests test_loop_model.cpp test_tuner.cpp)
target_link_libraries(tuner_tests PRIVATE upright_tuner upright_plant GTest::gtest_main)
target_compile_definitions(tuner_tests PRIVATE UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
gtest_discover_tests(tuner_tests PROPERTIES LABELS unit)

# The loop model against MIL, and the committed DC design on the nonlinear plant.
add_executable(tuner_closed_loop_tests test_loop_vs_mil.cpp)
target_link_libraries(tuner_closed_loop_tests PRIVATE upright_tuner upright_verify upright_spec GTest::gtest_main)
target_compile_definitions(tuner_closed_loop_tests PRIVATE UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  UPRIGHT_GENERATED_DIR="${PROJECT_SOURCE_DIR}/generated")
gtest_discover_tests(tuner_closed_loop_tests PROPERTIES LABELS closed_loop)

# The achievable-values analysis and the retunes after a plant check (a few tunes: closed_loop).
add_executable(tuner_achievable_tests test_achievable.cpp test_plant_check.cpp)
target_link_libraries(tuner_achievable_tests PRIVATE upright_tuner upright_spec GTest::gtest_main)
target_compile_definitions(tuner_achievable_tests PRIVATE UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
gtest_discover_tests(tuner_achievable_tests PROPERTIES LABELS closed_loop TIMEOUT 300)
