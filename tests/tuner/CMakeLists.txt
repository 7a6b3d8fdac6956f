add_executable(tuner_tests test_loop_model.cpp test_tuner.cpp)
target_link_libraries(tuner_tests PRIVATE upright_tuner upright_plant GTest::gtest_main)
target_compile_definitions(tuner_tests PRIVATE UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
gtest_discover_tests(tuner_tests PROPERTIES LABELS unit)
